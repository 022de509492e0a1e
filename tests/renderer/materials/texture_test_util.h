#pragma once
// Helpers shared by the texture tests (test_texture*.cpp): texture descriptions, one-texture
// stores and an RGBA comparison with a margin.
#include <catch2/catch.hpp>

#include <utility>

#include "engine/image.h"
#include "renderer/materials/texture.h"

namespace ptcr::texture_test {

inline TextureDesc image_texture(ImageId image, FilterMode filter = FilterMode::Linear,
                                 WrapMode ws = WrapMode::Repeat, WrapMode wt = WrapMode::Repeat) {
    TextureDesc t;
    t.name = "tex";
    t.kind = TextureDesc::Kind::Image;
    t.image = image;
    t.filter = filter;
    t.wrap_s = ws;
    t.wrap_t = wt;
    return t;
}

/// A store holding one texture over one image; `diag` must be empty afterwards.
inline TextureStore single(Image img, TextureDesc t) {
    Diagnostics diag;
    TextureStore store({std::move(img)}, {std::move(t)}, diag);
    REQUIRE(diag.all().empty());
    return store;
}

inline void check_rgba(Vec4 got, Vec4 want, double eps = 1e-5) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << ", " << got.w << "), want ("
                 << want.x << ", " << want.y << ", " << want.z << ", " << want.w << ")");
    CHECK(static_cast<double>(got.x) == Approx(static_cast<double>(want.x)).margin(eps));
    CHECK(static_cast<double>(got.y) == Approx(static_cast<double>(want.y)).margin(eps));
    CHECK(static_cast<double>(got.z) == Approx(static_cast<double>(want.z)).margin(eps));
    CHECK(static_cast<double>(got.w) == Approx(static_cast<double>(want.w)).margin(eps));
}

}  // namespace ptcr::texture_test
