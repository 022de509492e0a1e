// Texture sampling (decoding, filtering, wrap modes, UV origin, transforms, the checker, the
// missing-image placeholder) and image loading (PNG/BMP/TGA/JPEG/HDR/EXR round trips, broken and
// hostile files). Every expected value is computed by hand from the definitions.
#include <catch2/catch.hpp>
#include <stb_image_write.h>
#include <tinyexr.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "engine/image.h"
#include "renderer/materials/texture.h"

using namespace ptcr;
namespace fs = std::filesystem;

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

TextureDesc image_texture(ImageId image, FilterMode filter = FilterMode::Linear,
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
TextureStore single(Image img, TextureDesc t) {
    Diagnostics diag;
    TextureStore store({std::move(img)}, {std::move(t)}, diag);
    REQUIRE(diag.all().empty());
    return store;
}

double srgb_eotf(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

void check_rgba(Vec4 got, Vec4 want, double eps = 1e-5) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << ", " << got.w << "), want ("
                 << want.x << ", " << want.y << ", " << want.z << ", " << want.w << ")");
    CHECK(static_cast<double>(got.x) == Approx(static_cast<double>(want.x)).margin(eps));
    CHECK(static_cast<double>(got.y) == Approx(static_cast<double>(want.y)).margin(eps));
    CHECK(static_cast<double>(got.z) == Approx(static_cast<double>(want.z)).margin(eps));
    CHECK(static_cast<double>(got.w) == Approx(static_cast<double>(want.w)).margin(eps));
}

void check_uv(Vec2 got, Vec2 want) {
    INFO("got (" << got.x << ", " << got.y << "), want (" << want.x << ", " << want.y << ")");
    CHECK(static_cast<double>(got.x) == Approx(static_cast<double>(want.x)).margin(1e-6));
    CHECK(static_cast<double>(got.y) == Approx(static_cast<double>(want.y)).margin(1e-6));
}

/// A scratch directory removed when the test ends.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& tag) {
        path = fs::temp_directory_path() /
               ("ptcr_texture_" + tag + "_" + std::to_string(static_cast<long>(getpid())));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

/// prefix + n + suffix, built by appending (GCC 12's -Wrestrict misfires on "lit" + string&&).
std::string numbered(const char* prefix, int n, const char* suffix) {
    std::string s = prefix;
    s += std::to_string(n);
    s += suffix;
    return s;
}

std::vector<uint8_t> read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

// PNG chunks by hand, for headers that claim absurd sizes.
uint32_t crc32(const uint8_t* p, size_t n) {
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
}

void put_be32(std::vector<uint8_t>& out, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
}

void put_chunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
    put_be32(out, static_cast<uint32_t>(data.size()));
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    put_be32(out, crc32(body.data(), body.size()));
}

std::vector<uint8_t> png_header_only(uint32_t w, uint32_t h, uint8_t color_type) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    std::vector<uint8_t> ihdr;
    put_be32(ihdr, w);
    put_be32(ihdr, h);
    ihdr.insert(ihdr.end(), {8, color_type, 0, 0, 0});
    put_chunk(png, "IHDR", ihdr);
    put_chunk(png, "IDAT", {0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
    put_chunk(png, "IEND", {});
    return png;
}

/// A complete PNG from raw scanlines (filter bytes included), in one stored deflate block.
std::vector<uint8_t> png_from_scanlines(uint32_t w, uint32_t h, uint8_t bit_depth,
                                        uint8_t color_type, const std::vector<uint8_t>& raw) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    std::vector<uint8_t> ihdr;
    put_be32(ihdr, w);
    put_be32(ihdr, h);
    ihdr.insert(ihdr.end(), {bit_depth, color_type, 0, 0, 0});
    put_chunk(png, "IHDR", ihdr);
    std::vector<uint8_t> z = {0x78, 0x01, 0x01};  // zlib header; final stored block
    const uint16_t len = static_cast<uint16_t>(raw.size());
    z.insert(z.end(), {static_cast<uint8_t>(len), static_cast<uint8_t>(len >> 8),
                       static_cast<uint8_t>(~len), static_cast<uint8_t>(~len >> 8)});
    z.insert(z.end(), raw.begin(), raw.end());
    uint32_t a = 1, b = 0;  // Adler-32
    for (uint8_t v : raw) {
        a = (a + v) % 65521u;
        b = (b + a) % 65521u;
    }
    put_be32(z, (b << 16) | a);
    put_chunk(png, "IDAT", z);
    put_chunk(png, "IEND", {});
    return png;
}

void append_to_vector(void* ctx, void* data, int size) {
    auto* v = static_cast<std::vector<uint8_t>*>(ctx);
    const auto* p = static_cast<const uint8_t*>(data);
    v->insert(v->end(), p, p + size);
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

// ---------------------------------------------------------------------------------------------
// Loading

TEST_CASE("PNG, BMP and TGA files round-trip exactly", "[texture][image]") {
    TempDir dir("lossless");
    // 3x2, every channel count, distinct bytes.
    for (int c = 1; c <= 4; ++c) {
        std::vector<uint8_t> px(static_cast<size_t>(3 * 2 * c));
        for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint8_t>(17 + 37 * i);
        const std::string png = dir.file(numbered("img", c, ".png"));
        REQUIRE(stbi_write_png(png.c_str(), 3, 2, c, px.data(), 3 * c));
        ImageLoadResult r = load_image_file(png);
        INFO(r.error);
        REQUIRE(r.image);
        CHECK(r.error.empty());
        CHECK(r.image->name == png);
        CHECK(r.image->width == 3);
        CHECK(r.image->height == 2);
        CHECK(r.image->channels == c);
        CHECK_FALSE(r.image->is_float());
        CHECK(r.image->u8 == px);

        if (c == 3 || c == 4) {
            const std::string tga = dir.file(numbered("img", c, ".tga"));
            const std::string bmp = dir.file(numbered("img", c, ".bmp"));
            REQUIRE(stbi_write_tga(tga.c_str(), 3, 2, c, px.data()));
            REQUIRE(stbi_write_bmp(bmp.c_str(), 3, 2, c, px.data()));
            ImageLoadResult t = load_image_file(tga);
            REQUIRE(t.image);
            CHECK(t.image->channels == c);
            CHECK(t.image->u8 == px);
            ImageLoadResult b = load_image_file(bmp);
            REQUIRE(b.image);
            CHECK(b.image->width == 3);
            CHECK(b.image->height == 2);
            // BMP drops alpha on write (stb writes 24-bit for 3 channels).
            if (c == 3) CHECK(b.image->u8 == px);
        }
    }
}

TEST_CASE("16-bit PNGs load reduced to 8 bits", "[texture][image]") {
    // 2x1 grey + alpha, 16 bits per sample, big endian: (0x1234, 0xffff), (0xabcd, 0x8000).
    const std::vector<uint8_t> raw = {0, 0x12, 0x34, 0xff, 0xff, 0xab, 0xcd, 0x80, 0x00};
    std::vector<uint8_t> png = png_from_scanlines(2, 1, 16, 4, raw);
    ImageLoadResult r = load_image_memory(png.data(), png.size(), "deep.png");
    INFO(r.error);
    REQUIRE(r.image);
    CHECK(r.image->width == 2);
    CHECK(r.image->height == 1);
    CHECK(r.image->channels == 2);
    CHECK_FALSE(r.image->is_float());
    CHECK(r.image->u8 == std::vector<uint8_t>{0x12, 0xff, 0xab, 0x80});
    // The same bytes as an 8-bit file decode to themselves (the writer above is sound).
    std::vector<uint8_t> png8 = png_from_scanlines(2, 1, 8, 0, {0, 7, 250});
    ImageLoadResult r8 = load_image_memory(png8.data(), png8.size(), "grey.png");
    REQUIRE(r8.image);
    CHECK(r8.image->u8 == std::vector<uint8_t>{7, 250});
}

TEST_CASE("a loaded PNG samples top row first", "[texture][image]") {
    TempDir dir("sample");
    // 1x2: top red, bottom blue.
    const uint8_t px[6] = {255, 0, 0, 0, 0, 255};
    const std::string path = dir.file("rb.png");
    REQUIRE(stbi_write_png(path.c_str(), 1, 2, 3, px, 3));
    ImageLoadResult r = load_image_file(path);
    REQUIRE(r.image);
    TextureStore store = single(*r.image, image_texture(0, FilterMode::Nearest));
    check_rgba(store.eval(0, {0.5f, 0.25f}, true), {1, 0, 0, 1});
    check_rgba(store.eval(0, {0.5f, 0.75f}, true), {0, 0, 1, 1});
}

TEST_CASE("JPEG decodes with its size and channels", "[texture][image]") {
    TempDir dir("jpeg");
    std::vector<uint8_t> px(16 * 8 * 3, 200);
    const std::string path = dir.file("a.jpg");
    REQUIRE(stbi_write_jpg(path.c_str(), 16, 8, 3, px.data(), 95));
    ImageLoadResult r = load_image_file(path);
    REQUIRE(r.image);
    CHECK(r.image->width == 16);
    CHECK(r.image->height == 8);
    CHECK(r.image->channels == 3);
    CHECK(std::abs(int(r.image->u8[0]) - 200) <= 3);
}

TEST_CASE("Radiance HDR loads as linear floats", "[texture][image]") {
    TempDir dir("hdr");
    // Values exactly representable in RGBE (shared exponent, 8-bit mantissas).
    const std::vector<float> px = {0.5f, 0.25f, 0.125f, 4.0f, 2.0f, 1.0f,
                                   1.0f, 1.0f, 1.0f, 64.0f, 32.0f, 0.0f};
    const std::string path = dir.file("a.hdr");
    REQUIRE(stbi_write_hdr(path.c_str(), 2, 2, 3, px.data()));
    ImageLoadResult r = load_image_file(path);
    INFO(r.error);
    REQUIRE(r.image);
    CHECK(r.image->width == 2);
    CHECK(r.image->height == 2);
    CHECK(r.image->channels == 3);
    REQUIRE(r.image->is_float());
    CHECK(r.image->u8.empty());
    REQUIRE(r.image->f32.size() == px.size());
    for (size_t i = 0; i < px.size(); ++i)
        CHECK(static_cast<double>(r.image->f32[i]) ==
              Approx(static_cast<double>(px[i])).epsilon(0.01));
    // Linear whatever the slot says.
    TextureStore store = single(*r.image, image_texture(0, FilterMode::Nearest));
    CHECK(static_cast<double>(store.eval(0, {0.75f, 0.75f}, true).x) ==
          Approx(64.0).epsilon(0.01));
}

TEST_CASE("EXR loads as linear floats with its channel count", "[texture][image]") {
    TempDir dir("exr");
    const int w = 3, h = 2;
    std::vector<float> rgba(static_cast<size_t>(w * h * 4));
    for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = 0.125f * static_cast<float>(i) - 1.0f;
    for (int comps : {4, 3, 1}) {
        std::vector<float> px;
        for (size_t p = 0; p < static_cast<size_t>(w * h); ++p)
            for (int c = 0; c < comps; ++c) px.push_back(rgba[4 * p + static_cast<size_t>(c)]);
        const std::string path = dir.file(numbered("a", comps, ".exr"));
        const char* err = nullptr;
        int rc = SaveEXR(px.data(), w, h, comps, 0, path.c_str(), &err);
        if (err) FreeEXRErrorMessage(err);
        REQUIRE(rc == TINYEXR_SUCCESS);
        ImageLoadResult r = load_image_file(path);
        INFO(comps << " channels: " << r.error);
        REQUIRE(r.image);
        CHECK(r.image->width == w);
        CHECK(r.image->height == h);
        CHECK(r.image->channels == comps);
        REQUIRE(r.image->is_float());
        CHECK(r.image->f32 == px);  // fp32 storage: exact
    }
    // Half floats round to 11 significant bits.
    std::vector<float> px = {0.1f, 0.2f, 0.3f, 10.0f, 20.0f, 30.0f};
    const std::string path = dir.file("half.exr");
    const char* err = nullptr;
    REQUIRE(SaveEXR(px.data(), 2, 1, 3, 1, path.c_str(), &err) == TINYEXR_SUCCESS);
    ImageLoadResult r = load_image_file(path);
    REQUIRE(r.image);
    REQUIRE(r.image->f32.size() == 6);
    for (size_t i = 0; i < 6; ++i)
        CHECK(static_cast<double>(r.image->f32[i]) ==
              Approx(static_cast<double>(px[i])).epsilon(1e-3));
}

TEST_CASE("loading from memory matches loading the file", "[texture][image]") {
    std::vector<uint8_t> png;
    const uint8_t px[8] = {1, 2, 3, 4, 250, 251, 252, 253};
    REQUIRE(stbi_write_png_to_func(append_to_vector, &png, 2, 1, 4, px, 8));
    ImageLoadResult r = load_image_memory(png.data(), png.size(), "model.glb: image 3");
    REQUIRE(r.image);
    CHECK(r.image->name == "model.glb: image 3");
    CHECK(r.image->u8 == std::vector<uint8_t>(px, px + 8));
}

TEST_CASE("a missing file is reported as cannot open", "[texture][image]") {
    const std::string path = "/nonexistent-ptcr-dir/textures/wood.png";
    ImageLoadResult r = load_image_file(path);
    CHECK_FALSE(r.image);
    CHECK(starts_with(r.error, path + ": cannot open"));
    TempDir dir("dir");
    ImageLoadResult d = load_image_file(dir.path.string());  // a directory: no crash
    CHECK_FALSE(d.image);
    CHECK(starts_with(d.error, dir.path.string() + ": "));
}

TEST_CASE("truncated, empty and garbage data give errors, not crashes", "[texture][image]") {
    TempDir dir("broken");
    std::vector<uint8_t> rgb(8 * 8 * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 7);
    std::vector<float> frgb(8 * 8 * 3, 0.5f);
    const std::string png = dir.file("ok.png"), hdr = dir.file("ok.hdr"), exr = dir.file("ok.exr");
    REQUIRE(stbi_write_png(png.c_str(), 8, 8, 3, rgb.data(), 24));
    REQUIRE(stbi_write_hdr(hdr.c_str(), 8, 8, 3, frgb.data()));
    const std::string bmp = dir.file("ok.bmp"), tga = dir.file("ok.tga"), jpg = dir.file("ok.jpg");
    REQUIRE(stbi_write_bmp(bmp.c_str(), 8, 8, 3, rgb.data()));
    REQUIRE(stbi_write_tga(tga.c_str(), 8, 8, 3, rgb.data()));
    REQUIRE(stbi_write_jpg(jpg.c_str(), 8, 8, 3, rgb.data(), 90));
    const char* err = nullptr;
    REQUIRE(SaveEXR(frgb.data(), 8, 8, 3, 0, exr.c_str(), &err) == TINYEXR_SUCCESS);

    SECTION("a truncated PNG file") {
        std::vector<uint8_t> bytes = read_bytes(png);
        bytes.resize(bytes.size() / 2);
        const std::string cut = dir.file("wood.png");
        write_bytes(cut, bytes);
        ImageLoadResult r = load_image_file(cut);
        CHECK_FALSE(r.image);
        CHECK(r.error == cut + ": cannot decode image (truncated PNG)");
    }
    SECTION("every truncation of PNG, HDR, EXR, BMP, TGA and JPEG") {
        for (const std::string& path : {png, hdr, exr, bmp, tga, jpg}) {
            const std::vector<uint8_t> bytes = read_bytes(path);
            REQUIRE(load_image_memory(bytes.data(), bytes.size(), "whole").image);
            for (size_t n = 0; n < bytes.size(); ++n) {
                ImageLoadResult r = load_image_memory(bytes.data(), n, "cut");
                if (r.image) continue;  // stb_image zero-fills some short final rows
                INFO(path << " cut at " << n << ": " << r.error);
                CHECK(starts_with(r.error, "cut: "));
            }
        }
    }
    SECTION("HDR: a truncated file and a zero-length run (stb_image would loop forever)") {
        std::vector<uint8_t> bytes = read_bytes(hdr);
        const uint8_t scanline[4] = {2, 2, 0, 8};  // run-length encoded, width 8
        auto it = std::search(bytes.begin(), bytes.end(), scanline, scanline + 4);
        REQUIRE(it != bytes.end());
        const size_t data = static_cast<size_t>(it - bytes.begin());
        ImageLoadResult cut = load_image_memory(bytes.data(), data + 6, "sky.hdr");
        CHECK_FALSE(cut.image);
        CHECK(cut.error == "sky.hdr: cannot decode image (truncated HDR pixel data)");
        bytes[data + 4] = 0;  // the first run of the first scanline: empty
        ImageLoadResult zero = load_image_memory(bytes.data(), bytes.size(), "sky.hdr");
        CHECK_FALSE(zero.image);
        CHECK(zero.error == "sky.hdr: cannot decode image (corrupt HDR run-length data (empty "
                            "run))");
    }
    SECTION("an empty file") {
        const std::string empty = dir.file("empty.png");
        write_bytes(empty, {});
        ImageLoadResult r = load_image_file(empty);
        CHECK_FALSE(r.image);
        CHECK(starts_with(r.error, empty + ": cannot decode image"));
        CHECK_FALSE(load_image_memory(nullptr, 0, "null").image);
    }
    SECTION("garbage") {
        std::vector<uint8_t> junk(4096);
        uint32_t s = 12345;
        for (uint8_t& b : junk) b = static_cast<uint8_t>((s = s * 1664525u + 1013904223u) >> 24);
        const std::string path = dir.file("junk.png");
        write_bytes(path, junk);
        ImageLoadResult r = load_image_file(path);
        CHECK_FALSE(r.image);
        CHECK(starts_with(r.error, path + ": cannot decode image (unrecognised format"));
        // The right magic numbers, then garbage.
        const std::vector<std::vector<uint8_t>> magics = {
            {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a}, {0xff, 0xd8, 0xff}, {'B', 'M'},
            {'#', '?', 'R', 'A', 'D', 'I', 'A', 'N', 'C', 'E', '\n'}, {0x76, 0x2f, 0x31, 0x01},
            {'G', 'I', 'F', '8', '9', 'a'}};
        for (const auto& magic : magics) {
            std::vector<uint8_t> bytes = magic;
            bytes.insert(bytes.end(), junk.begin(), junk.begin() + 200);
            ImageLoadResult m = load_image_memory(bytes.data(), bytes.size(), "junk");
            if (m.image) continue;  // some headers happen to parse; sizes are then bounded
            CHECK(starts_with(m.error, "junk: "));
        }
    }
}

TEST_CASE("absurd image sizes are refused from the header", "[texture][image]") {
    SECTION("PNG claiming 100000 x 100000") {
        std::vector<uint8_t> png = png_header_only(100000, 100000, 2);
        ImageLoadResult r = load_image_memory(png.data(), png.size(), "huge.png");
        CHECK_FALSE(r.image);
        CHECK(r.error == "huge.png: image is 100000 x 100000 pixels, more than the limit of " +
                             std::to_string(kMaxImagePixels) + " pixels");
    }
    SECTION("PNG claiming 20000 x 20000 grey: within stb_image's limits, not ours") {
        std::vector<uint8_t> png = png_header_only(20000, 20000, 0);
        ImageLoadResult r = load_image_memory(png.data(), png.size(), "big.png");
        CHECK_FALSE(r.image);
        CHECK(r.error == "big.png: image is 20000 x 20000 pixels, more than the limit of " +
                             std::to_string(kMaxImagePixels) + " pixels");
    }
    SECTION("PNG claiming a zero width") {
        std::vector<uint8_t> png = png_header_only(0, 16, 2);
        ImageLoadResult r = load_image_memory(png.data(), png.size(), "zero.png");
        CHECK_FALSE(r.image);
        CHECK(starts_with(r.error, "zero.png: "));
    }
    SECTION("EXR whose data window claims 100000 x 100000") {
        TempDir dir("hugeexr");
        std::vector<float> px(4 * 3, 1.0f);
        const std::string path = dir.file("small.exr");
        REQUIRE(SaveEXR(px.data(), 2, 2, 3, 0, path.c_str(), nullptr) == TINYEXR_SUCCESS);
        std::vector<uint8_t> bytes = read_bytes(path);
        // Patch the dataWindow attribute's box2i (min x, min y, max x, max y, little endian).
        const std::string key = "dataWindow";
        auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
        REQUIRE(it != bytes.end());
        size_t at = static_cast<size_t>(it - bytes.begin()) + key.size() + 1 + 6 + 4;
        REQUIRE(at + 16 <= bytes.size());
        for (size_t k : {at + 8, at + 12}) {
            const uint32_t v = 99999;
            for (int b = 0; b < 4; ++b) bytes[k + static_cast<size_t>(b)] = uint8_t(v >> (8 * b));
        }
        ImageLoadResult r = load_image_memory(bytes.data(), bytes.size(), "huge.exr");
        CHECK_FALSE(r.image);
        CHECK(starts_with(r.error, "huge.exr: "));
        CHECK(r.error == "huge.exr: image is 100000 x 100000 pixels, more than the limit of " +
                             std::to_string(kMaxImagePixels) + " pixels");
    }
}

TEST_CASE("the missing-texture image is an 8x8 magenta and black checker", "[texture][image]") {
    Image img = make_missing_texture_image("x.png");
    CHECK(img.name == "x.png");
    REQUIRE(img.width == 8);
    REQUIRE(img.height == 8);
    REQUIRE(img.channels == 4);
    REQUIRE(img.u8.size() == 256);
    CHECK(img.u8[0] == 255);
    CHECK(img.u8[1] == 0);
    CHECK(img.u8[2] == 255);
    CHECK(img.u8[4 * 2] == 0);  // texel (2, 0) is black
    CHECK(img.u8[4 * 2 + 3] == 255);
}
