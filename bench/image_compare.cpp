// Compares a rendered image with a reference made by another renderer: per-channel means in
// linear RGB (both clamped to [0, 1], since 8-bit references clip), their differences, the
// RMSE, the unclamped relMSE and SSIM of `ptcr converge`, and a side-by-side PNG (reference
// left, ours right).
//   ptcr_image_compare REFERENCE.(jpg|png|exr) OURS.(exr|png) [--side-by-side OUT.png]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "renderer/session/error_metrics.h"
#include <optional>
#include <string>

#include "engine/image.h"
#include "renderer/image/image_io.h"
#include "renderer/image/tonemap.h"

using namespace ptcr;

namespace {

float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

// Any image as linear RGB floats (the one reader, engine/image.h): 8-bit files are decoded from
// sRGB, as a screenshot is compared by its radiance.
std::optional<Image> load_linear(const std::string& path) {
    ImageLoadResult r = load_image_file(path);
    if (!r.image) {
        std::fprintf(stderr, "error: %s: %s\n", path.c_str(), r.error.c_str());
        return std::nullopt;
    }
    const Image& im = *r.image;
    Image out = Image::rgb(im.width, im.height, std::vector<float>(static_cast<size_t>(im.width) * im.height * 3));
    for (size_t i = 0; i < out.f32.size() / 3; ++i)
        for (size_t c = 0; c < 3; ++c) {
            size_t src = i * static_cast<size_t>(im.channels) + std::min<size_t>(c, static_cast<size_t>(im.channels) - 1);
            out.f32[3 * i + c] = im.is_float() ? im.f32[src] : srgb_to_linear(im.u8[src] / 255.0f);
        }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: ptcr_image_compare REFERENCE OURS [--side-by-side OUT.png]\n");
        return 2;
    }
    std::string side;
    for (int i = 3; i + 1 < argc; ++i)
        if (!std::strcmp(argv[i], "--side-by-side")) side = argv[i + 1];
    auto ref = load_linear(argv[1]);
    auto ours = load_linear(argv[2]);
    if (!ref || !ours) return 1;
    if (ref->width != ours->width || ref->height != ours->height) {
        std::fprintf(stderr, "error: sizes differ: %dx%d and %dx%d\n", ref->width, ref->height, ours->width, ours->height);
        return 1;
    }
    double mr[3] = {0, 0, 0}, mo[3] = {0, 0, 0}, se = 0;
    const size_t n = ref->f32.size() / 3;
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) {
            double a = std::clamp(static_cast<double>(ref->f32[3 * i + c]), 0.0, 1.0);
            double b = std::clamp(static_cast<double>(ours->f32[3 * i + c]), 0.0, 1.0);
            mr[c] += a;
            mo[c] += b;
            se += (a - b) * (a - b);
        }
    std::printf("%-10s %10s %10s %10s %9s\n", "channel", "reference", "ours", "ours-ref", "relative");
    const char* names[3] = {"red", "green", "blue"};
    for (int c = 0; c < 3; ++c) {
        double a = mr[c] / static_cast<double>(n), b = mo[c] / static_cast<double>(n);
        std::printf("%-10s %10.4f %10.4f %+10.4f %+8.2f%%\n", names[c], a, b, b - a, 100.0 * (b - a) / a);
    }
    std::printf("RMSE (linear, clamped) %.4f over %zu pixels\n", std::sqrt(se / static_cast<double>(3 * n)), n);
    // Unclamped, as `ptcr converge` measures: for comparing a renderer with its own reference.
    const ErrorMetrics em = compare_images(ours->f32, ref->f32, ref->width, ref->height);
    std::printf("relMSE (linear, unclamped) %.6g  RMSE %.6g  SSIM %.4f\n", em.relmse, em.rmse, em.ssim);
    if (!side.empty()) {
        Image sbs = Image::rgb(2 * ref->width, ref->height, std::vector<float>(static_cast<size_t>(2 * ref->width) * ref->height * 3));
        for (int y = 0; y < ref->height; ++y)
            for (int x = 0; x < ref->width; ++x)
                for (int c = 0; c < 3; ++c) {
                    size_t src = 3 * (static_cast<size_t>(y) * ref->width + x) + c;
                    sbs.f32[3 * (static_cast<size_t>(y) * sbs.width + x) + c] = ref->f32[src];
                    sbs.f32[3 * (static_cast<size_t>(y) * sbs.width + x + ref->width) + c] = ours->f32[src];
                }
        DisplaySettings plain;
        plain.tonemap = ToneMap::None;
        if (auto err = write_image(side, sbs, plain)) {
            std::fprintf(stderr, "error: %s: %s\n", side.c_str(), err->c_str());
            return 1;
        }
        std::printf("wrote %s (reference left, PTCR right)\n", side.c_str());
    }
    return 0;
}
