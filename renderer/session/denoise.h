#pragma once
// Denoising of a rendered image, as pure functions (safe to run on any thread, e.g. off the
// viewer's UI thread): the edge-avoiding à-trous wavelet filter of Dammertz et al. 2010 with
// SVGF-style edge-stopping weights (luminance against the estimated noise, normals, depth),
// applied to the albedo-demodulated image; and the seed's 3x3 median filter for fireflies.
// The guides are the film's own (FilmSnapshot::guides, accumulated while rendering). The
// filter runs on planar float rows with a 3x3 kernel per level and one vectorized loop
// (tens of milliseconds at 1280x720: bench/denoise_bench.cpp); its output stays within each
// channel's range over the raw image's 5x5 neighbourhood, so it never adds a colour the raw
// image does not have.
#include <memory>
#include <vector>

#include "renderer/integrator/aov.h"
#include "renderer/session/film.h"

namespace ptcr {

struct DenoiseSettings {
    int iterations = 5;           ///< à-trous levels: the kernel spans 2 * 2^iterations pixels
    float sigma_color = 4.0f;     ///< luminance weight: differences of sigma_color standard errors
    float sigma_normal = 64.0f;   ///< normal weight: max(0, n_p·n_q)^sigma_normal
    float sigma_depth = 1.0f;     ///< depth weight: in units of the local depth gradient
    float strength = 1.0f;        ///< 0: input unchanged, 1: fully filtered (linear blend)
    float median = 0.0f;          ///< blend of the 3x3 median applied first (0: off, 1: full)
    bool demodulate = true;       ///< filter irradiance (colour / albedo), then multiply back
    bool operator==(const DenoiseSettings&) const = default;
};

/// The filter with its working memory (some 30 floats per pixel), kept between runs: a viewer
/// that denoises every few frames reuses it instead of allocating and zeroing it each time.
class Denoiser {
public:
    Denoiser();
    ~Denoiser();
    Denoiser(Denoiser&&) noexcept;
    Denoiser& operator=(Denoiser&&) noexcept;
    /// Guided by the snapshot's own guides. The guide planes made from them are kept while the
    /// same guide images come back (FilmSnapshot::guides is shared): re-running with other
    /// settings or on a newer snapshot with the same guides skips that work.
    std::vector<float> run(const FilmSnapshot& snap, const DenoiseSettings& s);
    /// Into `out` (resized): a caller that keeps `out` as well allocates nothing per run.
    void run(const FilmSnapshot& snap, const DenoiseSettings& s, std::vector<float>& out);
    /// With other guides (same size; rebuilt on every run).
    std::vector<float> run(const FilmSnapshot& snap, const AovImages& guides, const DenoiseSettings& s);
    void run(const FilmSnapshot& snap, const AovImages& guides, const DenoiseSettings& s, std::vector<float>& out);

private:
    void run_impl(const FilmSnapshot& snap, const AovImages& guides, const std::shared_ptr<const AovImages>& held,
                  const DenoiseSettings& s, std::vector<float>& out);
    struct Workspace;
    std::unique_ptr<Workspace> ws_;
};

/// The denoised image (RGB floats, rows top first) of a snapshot, guided by its own guides.
std::vector<float> denoise(const FilmSnapshot& snap, const DenoiseSettings& s);
/// The same with other guides (same size). With mismatched or empty guides (debug views), only
/// the median step and a luminance-guided filter run.
std::vector<float> denoise(const FilmSnapshot& snap, const AovImages& guides, const DenoiseSettings& s);

/// The seed's median filter: mix(pixel, component-wise median of its 3x3 neighbourhood,
/// strength). Borders use the clamped neighbourhood.
std::vector<float> median_3x3(const std::vector<float>& rgb, int width, int height, float strength = 1.0f);

}  // namespace ptcr
