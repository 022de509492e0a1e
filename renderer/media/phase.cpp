#include "renderer/media/phase.h"

#include <algorithm>
#include <cmath>

#include "renderer/sampling/sampling.h"

namespace ptcr {

float hg_phase(float g, float cos_theta) {
    // (1 - g^2) / (4 pi (1 + g^2 - 2 g cos)^(3/2)), in double: near |g| = 1 the denominator
    // cancels badly in float.
    const double gd = g, c = cos_theta;
    const double denom = 1.0 + gd * gd - 2.0 * gd * c;
    if (!(denom > 0.0)) return 0.0f;
    return static_cast<float>((1.0 - gd * gd) / (4.0 * M_PI * denom * std::sqrt(denom)));
}

float sample_hg_cos(float g, float u) {
    const double gd = g, ud = u;
    double c;
    if (std::fabs(gd) < 1e-3) {
        c = 1.0 - 2.0 * ud;
    } else {
        // Inverse CDF of the cosine: (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g).
        const double s = (1.0 - gd * gd) / (1.0 - gd + 2.0 * gd * ud);
        c = (1.0 + gd * gd - s * s) / (2.0 * gd);
    }
    return static_cast<float>(std::clamp(c, -1.0, 1.0));
}

Vec3 sample_hg(float g, const Vec3& dir, Vec2 u) {
    const float cos_t = sample_hg_cos(g, u.x);
    const float sin_t = std::sqrt(std::fmax(0.0f, 1.0f - cos_t * cos_t));
    const float phi = 2.0f * kPi * u.y;
    const Frame f = Frame::from_z(dir);
    return glm::normalize(f.from_local(Vec3(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t)));
}

}  // namespace ptcr
