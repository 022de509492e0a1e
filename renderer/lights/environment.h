#pragma once
// Distant lighting from a table of radiance over the sphere of directions: environment maps
// (HDR images) and the baked analytic sky share this one representation and sampler.
//
// Convention (docs/lights.md): an equirectangular (lat-long) table, +Y up, row 0 at the
// zenith. A direction d in the table's frame has
//   u = 0.5 + atan2(d.z, d.x) / (2 pi),   v = acos(d.y) / pi,
// so the image centre (u = 0.5) faces +X and u = 0.25 faces -Z: the layout of Blender's and
// three.js's equirectangular environments (Blender's world converted to Y-up as glTF does).
// The table is rotated by `rotation_deg` about +Y (right-handed) into the world.
#include <functional>
#include <optional>
#include <vector>

#include "engine/image.h"
#include "engine/math.h"
#include "renderer/sampling/distribution2d.h"

namespace ptcr {

struct EnvironmentSample {
    Vec3 wi;    ///< unit world direction towards the environment
    Vec3 le;    ///< radiance arriving from wi
    float pdf;  ///< solid-angle density
};

class EnvironmentMap {
public:
    EnvironmentMap() = default;
    /// A table of linear RGB radiance (width x height, row 0 at the zenith), scaled by `scale`.
    EnvironmentMap(std::vector<Vec3> texels, int width, int height, Vec3 scale, float rotation_deg);
    /// From a decoded image: float images as they are, 8-bit ones decoded from sRGB.
    /// Negative and non-finite values become 0. Returns nothing for an empty image.
    static std::optional<EnvironmentMap> from_image(const Image& img, Vec3 scale, float rotation_deg);
    /// Tabulates `radiance(direction in the table's frame)` at texel centres.
    static EnvironmentMap from_function(int width, int height, Vec3 scale, float rotation_deg,
                                        const std::function<Vec3(const Vec3&)>& radiance);

    int width() const { return width_; }
    int height() const { return height_; }
    /// Bilinearly interpolated radiance arriving from world direction `w` (any length).
    Vec3 eval(const Vec3& w) const;
    /// A direction drawn with density proportional to luminance (x sin theta in (u, v)).
    std::optional<EnvironmentSample> sample(Vec2 u) const;
    /// Solid-angle density of sample() for world direction `w` (unit length).
    float pdf(const Vec3& w) const;
    /// eval() and pdf() of a unit direction together (one table coordinate computation).
    Vec3 eval_pdf(const Vec3& w, float* pdf) const;
    /// Integral of luminance over the sphere of directions (for light selection).
    double luminance_integral() const { return lum_integral_; }
    /// Radiance integrated over directions, per channel (mean times 4 pi).
    Vec3 mean_radiance() const { return mean_; }
    bool black() const { return !(lum_integral_ > 0.0); }

    /// Table (u, v) of a direction in the table's frame, and back.
    static Vec2 dir_to_uv(const Vec3& d);
    static Vec3 uv_to_dir(Vec2 uv);

private:
    Vec3 to_local(const Vec3& w) const;
    Vec3 to_world(const Vec3& d) const;
    Vec3 lookup(Vec2 uv) const;  ///< unscaled, bilinear

    int width_ = 0, height_ = 0;
    std::vector<Vec3> texels_;
    Vec3 scale_{1.0f};
    float cos_r_ = 1.0f, sin_r_ = 0.0f;
    Distribution2D dist_;
    double lum_integral_ = 0.0;
    Vec3 mean_{0.0f};
};

}  // namespace ptcr
