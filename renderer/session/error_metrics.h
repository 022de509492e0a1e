#pragma once
// Error of a rendered image against a reference, and the renderer's own noise estimate from the
// film's per-pixel variance: how far from converged an image is, and how long until it is.
// Plain functions on RGB float buffers (3 floats per pixel, rows top first), no UI.
#include <cstdint>
#include <vector>

#include "renderer/session/film.h"

namespace ptcr {

/// Epsilon of the relative MSE: (x - r)^2 / (r^2 + eps), per channel.
inline constexpr double kRelMseEpsilon = 1e-2;

struct ErrorMetrics {
    double rmse = 0;    ///< sqrt of the mean squared error over pixels and channels
    double relmse = 0;  ///< mean of (x - r)^2 / (r^2 + 1e-2)
    double mrae = 0;    ///< mean of |x - r| / (r + 1e-2)
    double ssim = 1;    ///< mean SSIM of the luminance (8x8 windows, Gaussian sigma 1.5)
};

/// Compares `image` with `reference` (same size, RGB). Non-finite pixels count as black.
ErrorMetrics compare_images(const std::vector<float>& image, const std::vector<float>& reference,
                            int width, int height);

/// SSIM of the luminance of two RGB images (Wang et al. 2004: 11x11 Gaussian window,
/// sigma 1.5, dynamic range taken as 1 after clamping to [0, 1]).
double ssim_luminance(const std::vector<float>& a, const std::vector<float>& b, int width, int height);

/// The renderer's estimate of its own error, from the per-pixel variance of the mean.
struct NoiseEstimate {
    double rel_std_error_mean = 0;  ///< standard error of the image's mean luminance / that mean
    double relmse = 0;              ///< predicted relMSE: mean of var / (lum^2 + 1e-2)
    double rel_noise = 0;           ///< sqrt(relmse): a typical per-pixel relative error
    uint64_t spp = 0;               ///< min_spp of the snapshot
};

/// Noise of a snapshot. The per-pixel luminance variance estimates the squared error of each
/// pixel's luminance; it is only meaningful with at least 2 samples per pixel.
NoiseEstimate estimate_noise(const FilmSnapshot& snap);

/// Per-pixel relative standard error sqrt(var) / (lum + 0.1), one float per pixel (a heat map
/// for the viewer).
std::vector<float> relative_error_image(const FilmSnapshot& snap);

/// Seconds until the noise `current` (a standard error, measured after `seconds`) falls to
/// `target`, assuming error ∝ 1/sqrt(samples) and a constant rate: seconds * ((current /
/// target)^2 - 1). 0 when already there; infinite when current is not positive-finite.
double predicted_seconds_to_noise(double current, double target, double seconds);

}  // namespace ptcr
