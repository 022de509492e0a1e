#include "renderer/lights/sun.h"

#include <cmath>

namespace ptcr {

SunLight::SunLight(const Vec3& dir, const Vec3& irradiance, double angular_diameter_rad)
    : dir_(glm::normalize(dir)), frame_(Frame::from_z(glm::normalize(dir))), irradiance_(irradiance) {
    const double half = 0.5 * angular_diameter_rad;
    delta_ = !(half > 0.0);
    if (delta_) return;
    const double s = std::sin(half);
    omc_ = 2.0 * std::sin(0.5 * half) * std::sin(0.5 * half);
    chord2_ = static_cast<float>(2.0 * omc_);
    pdf_ = static_cast<float>(1.0 / (2.0 * M_PI * omc_));
    radiance_ = irradiance_ * static_cast<float>(1.0 / (M_PI * s * s));
}

DistantSample SunLight::sample(Vec2 u) const {
    if (delta_) return {dir_, irradiance_, 1.0f, true};
    // 1 - cos(theta) = u (1 - cos theta_max); sin from it directly keeps small cones precise.
    const double omc = double(u.x) * omc_;
    const double sin_t = std::sqrt(std::fmax(0.0, omc * (2.0 - omc)));
    const double phi = 2.0 * M_PI * double(u.y);
    Vec3 local(static_cast<float>(sin_t * std::cos(phi)), static_cast<float>(sin_t * std::sin(phi)),
               static_cast<float>(1.0 - omc));
    Vec3 w = glm::normalize(frame_.from_local(local));
    // The rim test of pdf()/eval() decides membership: a sample rounded just outside it is
    // pulled back onto the axis side so sampling and evaluation agree exactly.
    if (!inside(w)) w = dir_;
    return {w, radiance_, pdf_, false};
}

bool SunLight::inside(const Vec3& w) const {
    if (delta_) return false;
    Vec3 d = w - dir_;
    return glm::dot(d, d) <= chord2_;
}

float SunLight::pdf(const Vec3& w) const { return inside(w) ? pdf_ : 0.0f; }

Vec3 SunLight::eval(const Vec3& w) const { return inside(w) ? radiance_ : Vec3(0.0f); }

}  // namespace ptcr
