// Image files: PFM follows its spec (bottom row first), EXR keeps linear floats, PNG is
// exposed, tone mapped and sRGB encoded.
#include <catch2/catch.hpp>
#include <stb_image.h>

#include <cstdio>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "renderer/image/image_io.h"
#include "renderer/image/tonemap.h"

using namespace ptcr;

namespace {
std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("ptcr_test_" + name)).string();
}
Image gradient(int w, int h) {
    Image img = Image::rgb(w, h, std::vector<float>(static_cast<size_t>(w) * h * 3));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                img.f32[3 * (static_cast<size_t>(y) * w + x) + c] = 100.0f * y + 10.0f * x + c + 0.25f;
    return img;
}
}  // namespace

TEST_CASE("PFM is written bottom row first and reads back exactly", "[image]") {
    Image img = gradient(5, 3);
    std::string p = temp_path("a.pfm");
    REQUIRE_FALSE(write_image(p, img).has_value());
    // Raw check of the layout: after the header, the first pixel is the bottom-left one.
    std::ifstream f(p, std::ios::binary);
    std::string magic;
    int w, h;
    float scale;
    f >> magic >> w >> h >> scale;
    f.get();
    REQUIRE(magic == "PF");
    REQUIRE(w == 5);
    REQUIRE(h == 3);
    REQUIRE(scale < 0);  // little-endian
    float first[3];
    f.read(reinterpret_cast<char*>(first), sizeof first);
    REQUIRE(first[0] == 200.25f);  // row y = 2 (bottom), x = 0
    auto back = load_image_rgb(p).image;
    REQUIRE(back);
    REQUIRE(back->f32 == img.f32);
    std::filesystem::remove(p);
}

TEST_CASE("The one image reader takes grey and big-endian PFM, bottom row first, as RGB", "[image]") {
    // 2x2 grey "Pf", positive scale (big-endian): bottom row 1, 2; top row 3, 4.
    std::string p = temp_path("grey.pfm");
    {
        std::ofstream f(p, std::ios::binary);
        f << "Pf\n2 2\n1.0\n";
        for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) {
            uint32_t u = __builtin_bswap32(std::bit_cast<uint32_t>(v));
            f.write(reinterpret_cast<const char*>(&u), 4);
        }
    }
    ImageLoadResult grey = load_image_file(p);
    REQUIRE(grey.image);
    CHECK(grey.image->channels == 1);
    CHECK(grey.image->f32 == std::vector<float>{3.0f, 4.0f, 1.0f, 2.0f});  // top row first
    auto rgb = load_image_rgb(p).image;
    REQUIRE(rgb);
    CHECK(rgb->is_rgb_float());
    CHECK(rgb->f32 == std::vector<float>{3, 3, 3, 4, 4, 4, 1, 1, 1, 2, 2, 2});
    std::filesystem::remove(p);
}

TEST_CASE("EXR holds linear float radiance, untouched", "[image]") {
    Image img = gradient(7, 4);
    img.f32[0] = 12345.5f;  // no clamping, no tone mapping
    std::string p = temp_path("a.exr");
    REQUIRE_FALSE(write_image(p, img).has_value());
    auto back = load_image_rgb(p).image;
    REQUIRE(back);
    REQUIRE(back->width == 7);
    REQUIRE(back->f32 == img.f32);
    std::filesystem::remove(p);
}

TEST_CASE("PNG applies exposure, tone mapping and the sRGB curve", "[image]") {
    Image img = Image::rgb(4, 1, {0.0f, 0.0f, 0.0f, 0.5f, 0.5f, 0.5f, 1.0f, 1.0f, 1.0f, 0.25f, 0.25f, 0.25f});
    DisplaySettings d;
    d.tonemap = ToneMap::None;
    d.dither = false;
    std::string p = temp_path("a.png");
    REQUIRE_FALSE(write_image(p, img, d).has_value());
    int w, h, n;
    unsigned char* px = stbi_load(p.c_str(), &w, &h, &n, 3);
    REQUIRE(px);
    CHECK(int(px[0]) == 0);
    CHECK(int(px[3]) == 188);  // sRGB(0.5) = 0.7354
    CHECK(int(px[6]) == 255);
    CHECK(int(px[9]) == 137);  // sRGB(0.25) = 0.5371
    stbi_image_free(px);
    // +1 EV doubles the radiance: 0.25 -> 0.5.
    d.exposure_ev = 1.0f;
    auto bytes = to_srgb8(img, d);
    CHECK(int(bytes[9]) == 188);
    std::filesystem::remove(p);
}

TEST_CASE("Tone mapping operators are monotonic, bounded and keep black black", "[image]") {
    for (ToneMap t : {ToneMap::None, ToneMap::Reinhard, ToneMap::AcesFitted, ToneMap::PbrNeutral, ToneMap::Agx}) {
        REQUIRE(max_component(apply_tonemap(Vec3(0.0f), 0.0f, t)) < 1e-3f);
        float prev = -1.0f;
        for (float v = 0.0f; v < 100.0f; v = v * 1.3f + 0.01f) {
            Vec3 c = apply_tonemap(Vec3(v), 0.0f, t);
            REQUIRE(c.x <= 1.0f);
            REQUIRE(c.x >= prev - 1e-6f);
            prev = c.x;
        }
        REQUIRE(parse_tonemap(tonemap_name(t)) == t);
    }
    // PBR Neutral leaves low values alone (apart from its toe).
    CHECK(apply_tonemap(Vec3(0.5f), 0.0f, ToneMap::PbrNeutral).x == Approx(0.46f));
    CHECK(srgb_decode(srgb_encode(0.3f)) == Approx(0.3f));
}

TEST_CASE("Image writing reports errors instead of crashing", "[image]") {
    Image img = gradient(2, 2);
    REQUIRE(write_image("/nonexistent-dir/x.png", img).has_value());
    REQUIRE(write_image(temp_path("x.bmp"), img).has_value());
    Image empty;
    REQUIRE(write_image(temp_path("e.png"), empty).has_value());
    REQUIRE_FALSE(load_image_rgb("/nonexistent-file.pfm").image.has_value());
    std::string p = temp_path("bad.pfm");
    { std::ofstream f(p); f << "PF\n99999999 2\n-1\n"; }
    REQUIRE_FALSE(load_image_rgb(p).image.has_value());
    { std::ofstream f(p); f << "PF\n4 4\n-1\nshort"; }
    REQUIRE_FALSE(load_image_rgb(p).image.has_value());
    std::filesystem::remove(p);
}
