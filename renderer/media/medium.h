#pragma once
// Homogeneous participating media: the global fog and the interiors of closed volumetric
// objects. Coefficients are per scene unit of length and per RGB channel.
//
// Free-flight distances are sampled in one channel chosen with probability proportional to
// the path throughput (spectral MIS as in Mitsuba and pbrt: the pdf of a distance is the
// average over channels of each channel's pdf, weighted by those probabilities), so chromatic
// media and channels with sigma_t = 0 (no absorption or scattering in that colour) need no
// special treatment and produce no NaN.
#include <cstdint>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/math.h"
#include "engine/scene_desc.h"
#include "renderer/scene/effects.h"

namespace ptcr {

struct Material;

/// exp(-sigma_t d) per channel; exactly 1 where sigma_t is 0 (also for d = infinity).
inline Vec3 transmittance(const Vec3& sigma_t, float d) {
    Vec3 t;
    for (int c = 0; c < 3; ++c) t[c] = sigma_t[c] > 0.0f ? std::exp(-sigma_t[c] * d) : 1.0f;
    return t;
}

/// The outcome of sampling a free flight along a segment of length `t_max`.
struct MediumSample {
    float t = 0.0f;           ///< distance of the scattering event (valid if `scattered`)
    bool scattered = false;   ///< a scattering event before t_max; else the segment's end is reached
    Vec3 weight{1.0f};        ///< multiplies the throughput: sigma_s Tr / pdf, or Tr / P(no event)
};

struct HomogeneousMedium {
    Vec3 sigma_a{0.0f}, sigma_s{0.0f}, sigma_t{0.0f};
    float g = 0.0f;
    bool scatters = false;  ///< sigma_s > 0 in some channel; otherwise only absorbs

    static HomogeneousMedium make(const Vec3& sigma_a, const Vec3& sigma_s, float g);
    Vec3 transmittance(float d) const { return ptcr::transmittance(sigma_t, d); }

    /// Samples a free flight over (0, t_max) (t_max may be infinite) with the channel chosen by
    /// `beta`, the current throughput, from two uniform numbers.
    MediumSample sample(float t_max, const Vec3& beta, float u_channel, float u_dist) const;
};

/// The media of a scene, built when baking. Material::interior_medium and the fog index into it.
struct MediaSet {
    std::vector<HomogeneousMedium> media;
    int32_t fog = -1;  ///< the medium outside closed objects, or -1 (vacuum)
    bool index_matched = false;  ///< some material is an index-matched medium boundary
};

/// Builds the fog and an interior medium for every closed volumetric material (transmission
/// and thickness > 0) that absorbs (attenuation_distance) or scatters (interior_scattering);
/// sets each material's interior_medium and index_matched. Out-of-range values are clamped
/// with a warning.
/// Adds Effect::Media when anything scatters or the fog is on.
MediaSet bake_media(const SceneDesc& desc, std::vector<Material>& materials, const FileLoc& loc,
                    Diagnostics& diag, EffectSet& effects);

/// The media a path is in, as a small stack: refracting into a closed object pushes its
/// interior, leaving it removes that entry (found by material, so overlapping objects of
/// different materials also unwind correctly). Empty = the fog (or vacuum without fog). Deeper
/// nesting than kCapacity replaces the innermost entry.
class MediumStack;
class RenderScene;
/// The media a point is in: the global fog and the interiors of the closed objects around it.
MediumStack media_at(const RenderScene& scene, const Vec3& p);

class MediumStack {
public:
    static constexpr int kCapacity = 6;
    explicit MediumStack(int32_t outer) : outer_(outer) {}
    int32_t current() const { return n_ > 0 ? entries_[n_ - 1].medium : outer_; }
    /// Crossing the boundary of a closed object of `material` whose interior is `medium`.
    void cross(int32_t material, int32_t medium, bool entering) {
        if (entering) {
            if (n_ < kCapacity) ++n_;
            entries_[n_ - 1] = {material, medium};
            return;
        }
        for (int i = n_ - 1; i >= 0; --i)
            if (entries_[i].material == material) {
                for (int j = i; j + 1 < n_; ++j) entries_[j] = entries_[j + 1];
                --n_;
                return;
            }
        // Leaving an object the path was never seen entering (e.g. the camera starts inside
        // it): the path stays in the current medium.
    }
    /// The current medium after such a crossing, without making it.
    int32_t after(int32_t material, int32_t medium, bool entering) const {
        MediumStack s = *this;
        s.cross(material, medium, entering);
        return s.current();
    }

private:
    struct Entry {
        int32_t material, medium;
    };
    Entry entries_[kCapacity] = {};
    int n_ = 0;
    int32_t outer_;
};

}  // namespace ptcr
