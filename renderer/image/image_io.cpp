#include "renderer/image/image_io.h"

#include <stb_image_write.h>
#include <tinyexr.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace ptcr {

std::optional<ImageFormat> image_format_for(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".exr") return ImageFormat::Exr;
    if (ext == ".pfm") return ImageFormat::Pfm;
    return std::nullopt;
}

std::vector<unsigned char> to_srgb8(const Image& img, const DisplaySettings& display) {
    std::vector<unsigned char> out(static_cast<size_t>(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            size_t i = 3 * (static_cast<size_t>(y) * img.width + x);
            Vec3 c(img.f32[i], img.f32[i + 1], img.f32[i + 2]);
            for (int k = 0; k < 3; ++k) if (!std::isfinite(c[k])) c[k] = 0.0f;
            c = apply_tonemap(c, display.exposure_ev, display.tonemap);
            // Triangular-free, deterministic dither of +-0.5 LSB from a pixel hash.
            uint32_t hsh = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u;
            hsh ^= hsh >> 13; hsh *= 0x9e3779b1u; hsh ^= hsh >> 16;
            float d = display.dither ? (static_cast<float>(hsh >> 8) * 0x1p-24f - 0.5f) : 0.0f;
            for (int k = 0; k < 3; ++k) {
                float v = srgb_encode(c[k]) * 255.0f + d + 0.5f;
                out[i + k] = static_cast<unsigned char>(std::clamp(v, 0.0f, 255.0f));
            }
        }
    return out;
}

namespace {

Failure write_pfm(const std::string& path, const Image& img) {
    std::ofstream f(path, std::ios::binary);
    if (!f) return "cannot open for writing";
    // Header; a negative scale means little-endian data. Rows go bottom to top.
    f << "PF\n" << img.width << " " << img.height << "\n-1.0\n";
    std::vector<float> row(static_cast<size_t>(img.width) * 3);
    for (int y = img.height - 1; y >= 0; --y) {
        std::memcpy(row.data(), &img.f32[3 * static_cast<size_t>(y) * img.width], row.size() * sizeof(float));
        if constexpr (std::endian::native == std::endian::big)
            for (float& v : row) v = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<uint32_t>(v)));
        f.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size() * sizeof(float)));
    }
    f.close();
    if (!f) return "write failed";
    return std::nullopt;
}

}  // namespace

Failure write_image(const std::string& path, const Image& img,
                                       const DisplaySettings& display) {
    auto fmt = image_format_for(path);
    if (!fmt) return "unknown image format (use .png, .exr or .pfm)";
    if (!img.is_rgb_float())
        return "empty image";
    namespace fs = std::filesystem;
    fs::path target(path);
    fs::path tmp = target;
    tmp += ".tmp-ptcr";
    std::optional<std::string> err;
    if (*fmt == ImageFormat::Png) {
        auto bytes = to_srgb8(img, display);
        if (!stbi_write_png(tmp.c_str(), img.width, img.height, 3, bytes.data(), img.width * 3))
            err = "cannot write PNG";
    } else if (*fmt == ImageFormat::Exr) {
        const char* msg = nullptr;
        int rc = SaveEXR(img.f32.data(), img.width, img.height, 3, 0, tmp.c_str(), &msg);
        if (rc < 0) {
            err = std::string("cannot write EXR") + (msg ? std::string(": ") + msg : "");
            if (msg) FreeEXRErrorMessage(msg);
        }
    } else {
        err = write_pfm(tmp.string(), img);
    }
    std::error_code ec;
    if (err) {
        fs::remove(tmp, ec);
        return err;
    }
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return "cannot move the image into place: " + ec.message();
    }
    return std::nullopt;
}

}  // namespace ptcr
