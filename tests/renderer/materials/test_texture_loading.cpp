// Image loading (PNG/BMP/TGA/JPEG/HDR/EXR round trips, broken and hostile files) and the
// missing-texture image. Every expected value is computed by hand from the definitions.
#include <catch2/catch.hpp>
#include <stb_image_write.h>
#include <tinyexr.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "engine/image.h"
#include "renderer/materials/texture.h"
#include "texture_test_util.h"

using namespace ptcr;
using namespace ptcr::texture_test;
namespace fs = std::filesystem;

namespace {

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
