#pragma once
// The accumulation film. Each pixel keeps double-precision sums of its samples and of their
// squares, and its own sample count, so the mean stays exact over millions of samples and a
// per-pixel variance is available for noise estimates. It also sums the denoiser's guides
// (albedo, normal, position and depth of each sample's first non-specular hit) as the samples
// are traced, so denoising needs no pass of its own.
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/math.h"
#include "engine/scene_desc.h"
#include "renderer/geometry/huge_pages.h"
#include "renderer/integrator/aov.h"

namespace ptcr {

struct FilmPixel {
    double sum[3] = {0, 0, 0};
    double sum_sq[3] = {0, 0, 0};
    double sum_lum_sq = 0;  ///< squares of the samples' luminance (channels are correlated)
    uint64_t count = 0;
    // Guide sums (float: guides need no more precision than the filter that reads them).
    float albedo[3] = {0, 0, 0}, normal[3] = {0, 0, 0}, position[3] = {0, 0, 0};
    float depth = 0, hits = 0;
};

/// A copy of the film's state, safe to read while rendering goes on.
struct FilmSnapshot {
    int width = 0, height = 0;
    std::vector<float> rgb;       ///< mean radiance, 3 floats per pixel, top row first
    std::vector<float> variance;  ///< variance of the mean (luminance), 1 float per pixel
    uint64_t min_spp = 0;         ///< the smallest per-pixel sample count
    double mean_spp = 0.0;        ///< the mean per-pixel sample count (adaptive sampling varies it)
    std::vector<uint32_t> counts; ///< samples per pixel
    uint64_t passes = 0;
    /// The sampler the samples came from: with Sobol points `variance` overstates the error.
    SamplerKind sampler = SamplerKind::Independent;
    /// The denoiser's guides: per pixel the mean albedo and normal over the samples, position
    /// and depth over those that hit, coverage = the fraction that hit (AovImages' meaning).
    /// Shared and immutable: a session refreshes them when the sample count doubles (they
    /// converge long before the image does) and on its last pass, and passes the same ones on
    /// otherwise, so a pass does not copy 11 floats per pixel. Null: none.
    std::shared_ptr<const AovImages> guides;
    const AovImages& guide_images() const;
    Vec3 pixel(int x, int y) const {
        size_t i = 3 * (static_cast<size_t>(y) * width + x);
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

class Film {
public:
    Film() = default;
    Film(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    void clear();

    /// Adds one sample to pixel (x, y). Not thread-safe for the same pixel; different pixels
    /// may be written concurrently.
    void add_sample(int x, int y, const Vec3& radiance, const AovSample* guide = nullptr) {
        FilmPixel& p = pixels_[static_cast<size_t>(y) * width_ + x];
        if (guide && guide->hit) {
            for (int c = 0; c < 3; ++c) {
                p.albedo[c] += guide->albedo[c];
                p.normal[c] += guide->normal[c];
                p.position[c] += guide->position[c];
            }
            p.depth += guide->depth;
            p.hits += 1.0f;
        }
        for (int c = 0; c < 3; ++c) {
            double v = radiance[c];
            p.sum[c] += v;
            p.sum_sq[c] += v * v;
        }
        double lum = 0.2126 * double(radiance.x) + 0.7152 * double(radiance.y) + 0.0722 * double(radiance.z);
        p.sum_lum_sq += lum * lum;
        ++p.count;
    }

    const FilmPixel& pixel(int x, int y) const { return pixels_[static_cast<size_t>(y) * width_ + x]; }
    Vec3d mean(int x, int y) const;
    /// Unbiased sample variance of one channel's samples, divided by n: the variance of the mean.
    double variance_of_mean(int x, int y, int channel) const;

    /// Fills `out` (resized as needed) with the current means and variances; with
    /// `with_guides` also new guide images (else out.guides is left as it is).
    void snapshot(FilmSnapshot& out, bool with_guides = true) const;
    /// The guide images of the current samples.
    std::shared_ptr<const AovImages> guides() const;

private:
    int width_ = 0, height_ = 0;
    // On huge pages where Linux gives them: a 1280x720 film is ~100 MB, and 4 KiB pages cost
    // a page fault each on first touch (renderer/geometry/huge_pages.h).
    std::vector<FilmPixel, HugePageAllocator<FilmPixel>> pixels_;
};

}  // namespace ptcr
