// Texture sampling (decoding, filtering, wrap modes, UV origin, transforms, the checker, the
// missing-image placeholder); image loading is in test_texture_loading.cpp. Every expected
// value is computed by hand from the definitions.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "engine/image.h"
#include "renderer/materials/texture.h"
#include "texture_test_util.h"

using namespace ptcr;
using namespace ptcr::texture_test;

namespace {

constexpr float kHalfPi = 1.57079632679f;

Image u8_image(int w, int h, int c, std::vector<uint8_t> bytes, std::string name = "test.png") {
    Image img;
    img.name = std::move(name);
    img.width = w;
    img.height = h;
    img.channels = c;
    img.u8 = std::move(bytes);
    return img;
}

Image f32_image(int w, int h, int c, std::vector<float> values, std::string name = "test.exr") {
    Image img;
    img.name = std::move(name);
    img.width = w;
    img.height = h;
    img.channels = c;
    img.f32 = std::move(values);
    return img;
}

double srgb_eotf(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

void check_uv(Vec2 got, Vec2 want) {
    INFO("got (" << got.x << ", " << got.y << "), want (" << want.x << ", " << want.y << ")");
    CHECK(static_cast<double>(got.x) == Approx(static_cast<double>(want.x)).margin(1e-6));
    CHECK(static_cast<double>(got.y) == Approx(static_cast<double>(want.y)).margin(1e-6));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Decoding

TEST_CASE("8-bit texels decode with the sRGB curve or linearly", "[texture]") {
    TextureStore store = single(u8_image(1, 1, 4, {188, 10, 255, 188}),
                                image_texture(0, FilterMode::Nearest));
    const Vec2 uv(0.5f);
    // 188/255 = 0.7373; sRGB EOTF: ((0.7373 + 0.055) / 1.055)^2.4 = 0.5029. 10 is in the linear
    // segment: 10/255/12.92 = 0.003035. Alpha never goes through the curve.
    check_rgba(store.eval(0, uv, true), {0.50289f, 0.0030353f, 1.0f, 0.737255f}, 1e-4);
    check_rgba(store.eval(0, uv, false), {0.737255f, 0.0392157f, 1.0f, 0.737255f}, 1e-5);
    // The table matches the curve for every byte.
    for (int v = 0; v < 256; v += 17) {
        TextureStore s = single(u8_image(1, 1, 1, {static_cast<uint8_t>(v)}), image_texture(0));
        double want = srgb_eotf(v / 255.0);
        CHECK(static_cast<double>(s.eval(0, uv, true).x) == Approx(want).margin(1e-6));
        CHECK(static_cast<double>(s.eval(0, uv, false).x) == Approx(v / 255.0).margin(1e-6));
    }
}

TEST_CASE("float images are linear whatever the sRGB flag", "[texture]") {
    TextureStore store = single(f32_image(1, 1, 3, {0.25f, 2.5f, 0.7f}), image_texture(0));
    check_rgba(store.eval(0, Vec2(0.5f), true), {0.25f, 2.5f, 0.7f, 1.0f});
    check_rgba(store.eval(0, Vec2(0.5f), false), {0.25f, 2.5f, 0.7f, 1.0f});
}

TEST_CASE("filtering happens after sRGB decoding", "[texture]") {
    // Texel centres at u = 0.25 and 0.75; u = 0.5 is midway.
    TextureStore store = single(u8_image(2, 1, 1, {0, 255}),
                                image_texture(0, FilterMode::Linear, WrapMode::ClampToEdge,
                                              WrapMode::ClampToEdge));
    // Decoded first: (0 + 1) / 2 = 0.5. Filtering the bytes first would give
    // srgb(127.5 / 255) = 0.2140.
    const Vec4 mid = store.eval(0, {0.5f, 0.5f}, true);
    CHECK(static_cast<double>(mid.x) == Approx(0.5).margin(1e-5));
    CHECK(static_cast<double>(mid.x) != Approx(0.2140).margin(1e-3));
    CHECK(static_cast<double>(store.eval(0, {0.375f, 0.5f}, true).x) ==
          Approx(0.25).margin(1e-5));
    CHECK(static_cast<double>(store.eval(0, {0.5f, 0.5f}, false).x) == Approx(0.5).margin(1e-5));
}

TEST_CASE("channel expansion: grey, grey + alpha, RGB, RGBA", "[texture]") {
    const double g = srgb_eotf(188 / 255.0);
    const float gf = static_cast<float>(g);
    const Vec2 uv(0.5f);
    SECTION("8-bit") {
        Image one = u8_image(1, 1, 1, {188});
        Image two = u8_image(1, 1, 2, {188, 64});
        Image three = u8_image(1, 1, 3, {188, 0, 255});
        Image four = u8_image(1, 1, 4, {188, 0, 255, 64});
        Diagnostics diag;
        TextureStore store({one, two, three, four},
                           {image_texture(0), image_texture(1), image_texture(2),
                            image_texture(3)},
                           diag);
        REQUIRE(diag.all().empty());
        check_rgba(store.eval(0, uv, true), {gf, gf, gf, 1.0f});
        check_rgba(store.eval(1, uv, true), {gf, gf, gf, 64.0f / 255.0f});
        check_rgba(store.eval(2, uv, true), {gf, 0.0f, 1.0f, 1.0f});
        check_rgba(store.eval(3, uv, true), {gf, 0.0f, 1.0f, 64.0f / 255.0f});
        check_rgba(store.eval(1, uv, false), {188.0f / 255.0f, 188.0f / 255.0f,
                                              188.0f / 255.0f, 64.0f / 255.0f});
    }
    SECTION("float") {
        Diagnostics diag;
        TextureStore store({f32_image(1, 1, 1, {0.3f}), f32_image(1, 1, 2, {0.3f, 0.6f}),
                            f32_image(1, 1, 3, {0.1f, 0.2f, 0.3f}),
                            f32_image(1, 1, 4, {0.1f, 0.2f, 0.3f, 0.4f})},
                           {image_texture(0), image_texture(1), image_texture(2),
                            image_texture(3)},
                           diag);
        REQUIRE(diag.all().empty());
        check_rgba(store.eval(0, uv, true), {0.3f, 0.3f, 0.3f, 1.0f});
        check_rgba(store.eval(1, uv, true), {0.3f, 0.3f, 0.3f, 0.6f});
        check_rgba(store.eval(2, uv, true), {0.1f, 0.2f, 0.3f, 1.0f});
        check_rgba(store.eval(3, uv, true), {0.1f, 0.2f, 0.3f, 0.4f});
    }
}

// ---------------------------------------------------------------------------------------------
// Addressing and filtering

TEST_CASE("UV origin is the top-left: v = 0 samples the first row", "[texture]") {
    // 2x2 RGB: row 0 = red, green; row 1 = blue, white.
    Image img = u8_image(2, 2, 3, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
    TextureStore store = single(img, image_texture(0, FilterMode::Nearest));
    check_rgba(store.eval(0, {0.25f, 0.25f}, false), {1, 0, 0, 1});
    check_rgba(store.eval(0, {0.75f, 0.25f}, false), {0, 1, 0, 1});
    check_rgba(store.eval(0, {0.25f, 0.75f}, false), {0, 0, 1, 1});
    check_rgba(store.eval(0, {0.75f, 0.75f}, false), {1, 1, 1, 1});
    check_rgba(store.eval(0, {0.1f, 0.0f}, false), {1, 0, 0, 1});
}

TEST_CASE("texel centres sit at (i + 0.5) / width", "[texture]") {
    TextureStore store = single(f32_image(4, 1, 1, {0.1f, 0.2f, 0.4f, 0.8f}),
                                image_texture(0, FilterMode::Linear));
    for (int i = 0; i < 4; ++i) {
        const float u = (static_cast<float>(i) + 0.5f) / 4.0f;
        const float want[4] = {0.1f, 0.2f, 0.4f, 0.8f};
        CHECK(static_cast<double>(store.eval(0, {u, 0.5f}, false).x) ==
              Approx(static_cast<double>(want[i])).margin(1e-6));
    }
}

TEST_CASE("nearest returns one texel, linear blends the two nearest centres", "[texture]") {
    Image img = f32_image(4, 1, 1, {0.1f, 0.2f, 0.4f, 0.8f});
    Diagnostics diag;
    TextureStore store({img}, {image_texture(0, FilterMode::Nearest),
                               image_texture(0, FilterMode::Linear)}, diag);
    // u = 0.3: x = 1.2 texels, inside texel 1. Linear: 0.7 of the way from centre 0 to 1.
    CHECK(static_cast<double>(store.eval(0, {0.3f, 0.5f}, false).x) == Approx(0.2).margin(1e-6));
    CHECK(static_cast<double>(store.eval(1, {0.3f, 0.5f}, false).x) ==
          Approx(0.3 * 0.1 + 0.7 * 0.2).margin(1e-6));
    // Bilinear in 2D: 2x2 at the centre of the image is the mean of the four texels.
    TextureStore quad = single(f32_image(2, 2, 1, {0.0f, 1.0f, 2.0f, 4.0f}),
                               image_texture(0, FilterMode::Linear, WrapMode::ClampToEdge,
                                             WrapMode::ClampToEdge));
    CHECK(static_cast<double>(quad.eval(0, {0.5f, 0.5f}, false).x) == Approx(1.75).margin(1e-6));
    // A quarter of the way down from the top row's centre: 0.75 * 0.5 + 0.25 * 3.
    CHECK(static_cast<double>(quad.eval(0, {0.5f, 0.375f}, false).x) ==
          Approx(0.75 * 0.5 + 0.25 * 3.0).margin(1e-6));
}

TEST_CASE("wrap modes at u = -0.25, 1.25, 1.6 and 2.6", "[texture]") {
    // Texels t0..t3 = 0.1, 0.2, 0.4, 0.8, centres at 0.125, 0.375, 0.625, 0.875.
    Image row = f32_image(4, 1, 1, {0.1f, 0.2f, 0.4f, 0.8f});
    Diagnostics diag;
    TextureStore store({row},
                       {image_texture(0, FilterMode::Linear, WrapMode::Repeat),
                        image_texture(0, FilterMode::Linear, WrapMode::ClampToEdge),
                        image_texture(0, FilterMode::Linear, WrapMode::MirroredRepeat)},
                       diag);
    auto at = [&](int tex, float u) {
        return static_cast<double>(store.eval(tex, {u, 0.5f}, false).x);
    };
    SECTION("Repeat: u mod 1") {
        CHECK(at(0, -0.25f) == Approx((0.4 + 0.8) / 2).margin(1e-5));  // 0.75: t2|t3
        CHECK(at(0, 1.25f) == Approx((0.1 + 0.2) / 2).margin(1e-5));   // 0.25: t0|t1
        CHECK(at(0, 1.6f) == Approx(0.1 * 0.2 + 0.9 * 0.4).margin(1e-5));  // 0.6
        CHECK(at(0, 2.6f) == Approx(0.1 * 0.2 + 0.9 * 0.4).margin(1e-5));  // 0.6
        // Repeat blends across the seam: u = 0 is midway between t3 and t0.
        CHECK(at(0, 0.0f) == Approx((0.8 + 0.1) / 2).margin(1e-5));
    }
    SECTION("ClampToEdge: the edge texels extend") {
        CHECK(at(1, -0.25f) == Approx(0.1).margin(1e-6));
        CHECK(at(1, 1.25f) == Approx(0.8).margin(1e-6));
        CHECK(at(1, 2.6f) == Approx(0.8).margin(1e-6));
        CHECK(at(1, 0.0f) == Approx(0.1).margin(1e-6));
    }
    SECTION("MirroredRepeat: period 2, reflected every other unit") {
        CHECK(at(2, -0.25f) == Approx((0.1 + 0.2) / 2).margin(1e-5));  // mirrors to 0.25
        CHECK(at(2, 1.25f) == Approx((0.4 + 0.8) / 2).margin(1e-5));   // mirrors to 0.75
        CHECK(at(2, 1.6f) == Approx(0.9 * 0.2 + 0.1 * 0.4).margin(1e-5));  // mirrors to 0.4
        CHECK(at(2, 2.6f) == Approx(0.1 * 0.2 + 0.9 * 0.4).margin(1e-5));  // 0.6, unmirrored
        CHECK(at(2, 0.0f) == Approx(0.1).margin(1e-6));  // the edge texel meets its mirror
    }
    SECTION("nearest, 3 texels") {
        Image three = f32_image(3, 1, 1, {0.1f, 0.2f, 0.4f});
        Diagnostics d;
        TextureStore n({three},
                       {image_texture(0, FilterMode::Nearest, WrapMode::Repeat),
                        image_texture(0, FilterMode::Nearest, WrapMode::ClampToEdge),
                        image_texture(0, FilterMode::Nearest, WrapMode::MirroredRepeat)},
                       d);
        auto nat = [&](int tex, float u) {
            return static_cast<double>(n.eval(tex, {u, 0.5f}, false).x);
        };
        CHECK(nat(0, -0.25f) == Approx(0.4));  // 0.75 * 3 = 2.25: texel 2
        CHECK(nat(1, -0.25f) == Approx(0.1));
        CHECK(nat(2, -0.25f) == Approx(0.1));  // 0.25 * 3 = 0.75: texel 0
        CHECK(nat(0, 1.25f) == Approx(0.1));   // 0.75 texels
        CHECK(nat(1, 1.25f) == Approx(0.4));
        CHECK(nat(2, 1.25f) == Approx(0.4));   // mirrors to 0.75: 2.25 texels
        CHECK(nat(0, 2.6f) == Approx(0.2));    // 0.6 * 3 = 1.8: texel 1
        CHECK(nat(1, 2.6f) == Approx(0.4));
        CHECK(nat(2, 2.6f) == Approx(0.2));
    }
}

TEST_CASE("wrap modes apply per axis", "[texture]") {
    Image column = f32_image(1, 4, 1, {0.1f, 0.2f, 0.4f, 0.8f});
    Image row = f32_image(4, 1, 1, {0.1f, 0.2f, 0.4f, 0.8f});
    Diagnostics diag;
    TextureStore store(
        {column, row},
        {image_texture(0, FilterMode::Linear, WrapMode::ClampToEdge, WrapMode::MirroredRepeat),
         image_texture(0, FilterMode::Linear, WrapMode::MirroredRepeat, WrapMode::Repeat),
         image_texture(1, FilterMode::Linear, WrapMode::Repeat, WrapMode::ClampToEdge)},
        diag);
    // t axis mirrored: v = 1.25 -> 0.75 (t2|t3); s clamped, any u.
    CHECK(static_cast<double>(store.eval(0, {5.0f, 1.25f}, false).x) ==
          Approx(0.6).margin(1e-5));
    // t axis repeated: v = 1.25 -> 0.25 (t0|t1).
    CHECK(static_cast<double>(store.eval(1, {5.0f, 1.25f}, false).x) ==
          Approx(0.15).margin(1e-5));
    // s repeated, t clamped far outside.
    CHECK(static_cast<double>(store.eval(2, {-0.25f, -3.0f}, false).x) ==
          Approx(0.6).margin(1e-5));
}

TEST_CASE("non-finite and huge UVs do not crash and give defined values", "[texture]") {
    Image img = f32_image(4, 2, 1, {0.1f, 0.2f, 0.4f, 0.8f, 1.0f, 2.0f, 3.0f, 4.0f});
    Diagnostics diag;
    std::vector<TextureDesc> texs;
    for (WrapMode w : {WrapMode::Repeat, WrapMode::ClampToEdge, WrapMode::MirroredRepeat})
        for (FilterMode f : {FilterMode::Nearest, FilterMode::Linear})
            texs.push_back(image_texture(0, f, w, w));
    TextureDesc checker;
    checker.kind = TextureDesc::Kind::Checker;
    texs.push_back(checker);
    TextureStore store({img}, texs, diag);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const float bad[] = {nan, inf, -inf, 1e30f, -1e30f, 3.0e38f, -1e-30f, 16777217.0f};
    for (int tex = 0; tex < static_cast<int>(texs.size()); ++tex)
        for (float u : bad)
            for (float v : {0.3f, nan, -inf, 1e20f}) {
                Vec4 c = store.eval(tex, {u, v}, true);
                INFO("texture " << tex << " uv " << u << ", " << v);
                CHECK(std::isfinite(c.x));
                CHECK(c.x >= 0.1f - 1e-6f);
                CHECK(c.x <= 4.0f + 1e-6f);
                CHECK(c.w == 1.0f);
            }
    // NaN samples as coordinate 0.
    for (int tex = 0; tex < static_cast<int>(texs.size()); ++tex) {
        check_rgba(store.eval(tex, {nan, nan}, false), store.eval(tex, {0.0f, 0.0f}, false));
        check_rgba(store.eval(tex, {inf, 0.3f}, false), store.eval(tex, {0.0f, 0.3f}, false));
    }
}

TEST_CASE("invalid texture ids return white", "[texture]") {
    TextureStore store = single(f32_image(1, 1, 1, {0.5f}), image_texture(0));
    check_rgba(store.eval(-1, Vec2(0.5f), true), Vec4(1.0f));
    check_rgba(store.eval(1, Vec2(0.5f), true), Vec4(1.0f));
    check_rgba(store.eval(0, Vec2(0.5f), true), {0.5f, 0.5f, 0.5f, 1.0f});
    TextureStore empty;
    CHECK(empty.size() == 0);
    check_rgba(empty.eval(0, Vec2(0.5f), false), Vec4(1.0f));
}

// ---------------------------------------------------------------------------------------------
// Texture transforms (KHR_texture_transform)

TEST_CASE("texture transform: offset, scale, rotation and their order", "[texture]") {
    TextureTransform id;
    check_uv(apply_texture_transform(id, {0.3f, 0.7f}), {0.3f, 0.7f});

    TextureTransform off;
    off.offset = {0.25f, -0.5f};
    check_uv(apply_texture_transform(off, {0.1f, 0.2f}), {0.35f, -0.3f});

    TextureTransform sc;
    sc.scale = {2.0f, 3.0f};
    check_uv(apply_texture_transform(sc, {0.1f, 0.2f}), {0.2f, 0.6f});

    // R = [cos sin; -sin cos]: u' = cos u + sin v, v' = -sin u + cos v. At 90 degrees the
    // u axis goes to -v and the v axis to +u.
    TextureTransform rot;
    rot.rotation = kHalfPi;
    check_uv(apply_texture_transform(rot, {1.0f, 0.0f}), {0.0f, -1.0f});
    check_uv(apply_texture_transform(rot, {0.0f, 1.0f}), {1.0f, 0.0f});
    check_uv(apply_texture_transform(rot, {0.3f, 0.2f}), {0.2f, -0.3f});

    // The spec's first example: offset [0, 1], rotation pi/2, scale [0.5, 0.5] uses only the
    // lower left quadrant of the image, rotated: the unit square's corners land on
    // (0,1), (0,0.5), (0.5,1), (0.5,0.5).
    TextureTransform spec;
    spec.offset = {0.0f, 1.0f};
    spec.rotation = kHalfPi;
    spec.scale = {0.5f, 0.5f};
    check_uv(apply_texture_transform(spec, {0.0f, 0.0f}), {0.0f, 1.0f});
    check_uv(apply_texture_transform(spec, {1.0f, 0.0f}), {0.0f, 0.5f});
    check_uv(apply_texture_transform(spec, {0.0f, 1.0f}), {0.5f, 1.0f});
    check_uv(apply_texture_transform(spec, {1.0f, 1.0f}), {0.5f, 0.5f});

    // The spec's second example: offset [0, 1], scale [1, -1] flips to a bottom-left origin.
    TextureTransform flip;
    flip.offset = {0.0f, 1.0f};
    flip.scale = {1.0f, -1.0f};
    check_uv(apply_texture_transform(flip, {0.2f, 0.3f}), {0.2f, 0.7f});

    // Order T * R * S: scale first, then rotate, then offset. (2,1) scale on (1,0) gives
    // (2,0), rotated to (0,-2), offset to (0.5,-1.5); rotating before scaling would give
    // (0.5,-0.5).
    TextureTransform all;
    all.offset = {0.5f, 0.5f};
    all.rotation = kHalfPi;
    all.scale = {2.0f, 1.0f};
    check_uv(apply_texture_transform(all, {1.0f, 0.0f}), {0.5f, -1.5f});

    // 30 degrees, by hand: cos = 0.8660254, sin = 0.5.
    TextureTransform r30;
    r30.rotation = 0.52359878f;
    check_uv(apply_texture_transform(r30, {1.0f, 2.0f}),
             {0.8660254f * 1.0f + 0.5f * 2.0f, -0.5f * 1.0f + 0.8660254f * 2.0f});
}

TEST_CASE("slot evaluation picks the UV set and applies the transform", "[texture]") {
    // 2x1: left texel red, right texel blue.
    TextureStore store = single(u8_image(2, 1, 3, {255, 0, 0, 0, 0, 255}),
                                image_texture(0, FilterMode::Nearest));
    const Vec2 uvs[2] = {{0.25f, 0.5f}, {0.75f, 0.5f}};
    TextureSlot slot;
    slot.texture = 0;
    slot.texcoord = 0;
    check_rgba(store.eval(slot, uvs, false), {1, 0, 0, 1});
    slot.texcoord = 1;
    check_rgba(store.eval(slot, uvs, false), {0, 0, 1, 1});
    slot.texcoord = 0;
    slot.transform.offset = {0.5f, 0.0f};  // 0.25 -> 0.75
    check_rgba(store.eval(slot, uvs, false), {0, 0, 1, 1});
    TextureSlot none;
    check_rgba(store.eval(none, uvs, false), Vec4(1.0f));
}

// ---------------------------------------------------------------------------------------------
// Checker and placeholder

TEST_CASE("checker: scale squares per unit, alternating, sRGB flag ignored", "[texture]") {
    TextureDesc t;
    t.kind = TextureDesc::Kind::Checker;
    t.checker_a = {0.9f, 0.5f, 0.1f};
    t.checker_b = {0.05f, 0.2f, 0.3f};
    t.checker_scale = 4.0f;  // squares 0.25 wide
    Diagnostics diag;
    TextureStore store({}, {t}, diag);
    REQUIRE(diag.all().empty());
    const Vec4 a(0.9f, 0.5f, 0.1f, 1.0f), b(0.05f, 0.2f, 0.3f, 1.0f);
    check_rgba(store.eval(0, {0.1f, 0.1f}, false), a);
    check_rgba(store.eval(0, {0.3f, 0.1f}, false), b);
    check_rgba(store.eval(0, {0.1f, 0.3f}, false), b);
    check_rgba(store.eval(0, {0.3f, 0.3f}, false), a);
    check_rgba(store.eval(0, {0.6f, 0.1f}, false), a);
    check_rgba(store.eval(0, {-0.1f, 0.1f}, false), b);  // square -1
    check_rgba(store.eval(0, {-0.1f, -0.1f}, false), a);
    check_rgba(store.eval(0, {1.1f, 0.1f}, false), a);   // square 4
    check_rgba(store.eval(0, {0.3f, 0.1f}, true), b);    // linear colours, no sRGB decode
    check_rgba(store.eval(0, {0.1f, 0.1f}, true), a);
}

TEST_CASE("missing or broken images sample a magenta placeholder with a warning", "[texture]") {
    Image good = u8_image(1, 1, 3, {10, 20, 30}, "good.png");
    Image empty;
    empty.name = "empty.png";
    Image short_data = u8_image(2, 2, 3, {1, 2, 3}, "short.png");
    Image bad_channels = u8_image(1, 1, 5, {1, 2, 3, 4, 5}, "five.png");

    TextureDesc no_image = image_texture(-1);
    no_image.name = "no_image";
    TextureDesc out_of_range = image_texture(7);
    out_of_range.name = "out_of_range";
    TextureDesc empty_tex = image_texture(1, FilterMode::Nearest);
    empty_tex.name = "";  // unnamed: the warning names the image
    TextureDesc short_tex = image_texture(2);
    short_tex.name = "short";
    TextureDesc five_tex = image_texture(3);
    five_tex.name = "five";
    TextureDesc good_tex = image_texture(0);
    good_tex.name = "good";

    Diagnostics diag;
    TextureStore store({good, empty, short_data, bad_channels},
                       {no_image, out_of_range, empty_tex, short_tex, five_tex, good_tex}, diag);
    REQUIRE(store.size() == 6);
    REQUIRE(diag.all().size() == 5);
    const std::string files[] = {"no_image", "out_of_range", "empty.png", "short", "five"};
    for (size_t i = 0; i < 5; ++i) {
        const Diagnostic& d = diag.all()[i];
        INFO(format_diagnostic(d));
        CHECK(d.severity == Severity::Warning);
        CHECK(d.loc.file == files[i]);
        CHECK(d.message.find("missing or unreadable image, using a magenta placeholder") !=
              std::string::npos);
    }
    CHECK(diag.all()[2].message.find("texture 2") != std::string::npos);
    CHECK_FALSE(diag.has_errors());

    // The placeholder: 8x8, 2x2-texel squares, magenta at the origin, then black.
    const Vec4 magenta(1, 0, 1, 1), black(0, 0, 0, 1);
    for (int tex = 0; tex < 5; ++tex) {
        INFO("texture " << tex);
        check_rgba(store.eval(tex, {0.5f / 8.0f, 0.5f / 8.0f}, true), magenta);
        check_rgba(store.eval(tex, {1.5f / 8.0f, 1.5f / 8.0f}, true), magenta);
        check_rgba(store.eval(tex, {2.5f / 8.0f, 0.5f / 8.0f}, true), black);
        check_rgba(store.eval(tex, {2.5f / 8.0f, 2.5f / 8.0f}, true), magenta);
    }
    // The valid texture is untouched.
    check_rgba(store.eval(5, Vec2(0.5f), false), {10 / 255.0f, 20 / 255.0f, 30 / 255.0f, 1.0f});
}

TEST_CASE("the store is a value: copies sample the same", "[texture]") {
    TextureStore a = single(u8_image(2, 1, 1, {0, 255}), image_texture(0));
    TextureStore b = a;
    TextureStore c;
    c = std::move(a);
    CHECK(static_cast<double>(b.eval(0, {0.5f, 0.5f}, true).x) == Approx(0.5).margin(1e-5));
    CHECK(static_cast<double>(c.eval(0, {0.5f, 0.5f}, true).x) == Approx(0.5).margin(1e-5));
}
