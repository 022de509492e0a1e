#pragma once
// The sun: a distant disk of uniform radiance subtending a cone of half-angle theta_max.
// Irradiance on a surface facing it is E = L pi sin^2(theta_max), so L = E / (pi sin^2).
// Directions are sampled uniformly in the cone (pdf 1 / (2 pi (1 - cos theta_max))); a zero
// angular size makes it a delta directional light of irradiance E.
#include <optional>

#include "engine/math.h"
#include "renderer/sampling/sampling.h"

namespace ptcr {

struct DistantSample {
    Vec3 wi;     ///< unit direction towards the light
    Vec3 le;     ///< radiance (cone) or irradiance (delta) arriving along wi
    float pdf;   ///< solid-angle density; 1 for a delta light
    bool delta;
};

class SunLight {
public:
    SunLight() = default;
    /// `dir`: unit direction towards the sun; `irradiance`: RGB irradiance on a surface facing
    /// it; `angular_diameter_rad`: full apex angle of the disk (0 = delta).
    SunLight(const Vec3& dir, const Vec3& irradiance, double angular_diameter_rad);

    bool delta() const { return delta_; }
    const Vec3& direction() const { return dir_; }
    const Vec3& irradiance() const { return irradiance_; }
    const Vec3& radiance() const { return radiance_; }
    /// 1 - cos(theta_max), computed without cancellation.
    double one_minus_cos_max() const { return omc_; }

    DistantSample sample(Vec2 u) const;
    /// Solid-angle density of sample() for unit direction `w` (0 outside the cone or delta).
    float pdf(const Vec3& w) const;
    /// Radiance arriving along unit direction `w` (0 outside the disk or delta).
    Vec3 eval(const Vec3& w) const;
    bool inside(const Vec3& w) const;

private:
    Vec3 dir_{0.0f, 1.0f, 0.0f};
    Frame frame_ = Frame::from_z(Vec3(0.0f, 1.0f, 0.0f));
    Vec3 irradiance_{0.0f}, radiance_{0.0f};
    double omc_ = 0.0;
    float chord2_ = 0.0f;  ///< |w - dir|^2 at the rim: 2 (1 - cos theta_max)
    float pdf_ = 0.0f;
    bool delta_ = true;
};

}  // namespace ptcr
