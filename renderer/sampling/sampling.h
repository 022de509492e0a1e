#pragma once
// Warps from the unit square to directions and shapes, with their densities.
#include <cmath>
#include <vector>

#include "engine/math.h"

namespace ptcr {

/// An orthonormal basis around a unit vector n (Duff et al. 2017).
struct Frame {
    Vec3 x, y, z;
    static Frame from_z(const Vec3& n) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        return {Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x),
                Vec3(b, sign + n.y * n.y * a, -n.y), n};
    }
    Vec3 to_local(const Vec3& v) const { return {glm::dot(v, x), glm::dot(v, y), glm::dot(v, z)}; }
    Vec3 from_local(const Vec3& v) const { return v.x * x + v.y * y + v.z * z; }
};

inline float safe_sqrt(float x) { return std::sqrt(std::fmax(0.0f, x)); }

/// Concentric map of the square to the unit disk (Shirley and Chiu).
inline Vec2 sample_uniform_disk_concentric(Vec2 u) {
    Vec2 o = 2.0f * u - Vec2(1.0f);
    if (o.x == 0 && o.y == 0) return {0, 0};
    float r, theta;
    if (std::fabs(o.x) > std::fabs(o.y)) {
        r = o.x;
        theta = 0.25f * kPi * (o.y / o.x);
    } else {
        r = o.y;
        theta = 0.5f * kPi - 0.25f * kPi * (o.x / o.y);
    }
    return r * Vec2(std::cos(theta), std::sin(theta));
}

/// Cosine-weighted hemisphere around +z; pdf = cos(theta) / pi.
inline Vec3 sample_cosine_hemisphere(Vec2 u) {
    Vec2 d = sample_uniform_disk_concentric(u);
    float z = safe_sqrt(1.0f - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}
inline float cosine_hemisphere_pdf(float cos_theta) { return std::fmax(0.0f, cos_theta) * kInvPi; }

/// Uniform point on the unit sphere; pdf = 1 / (4 pi).
inline Vec3 sample_uniform_sphere(Vec2 u) {
    float z = 1.0f - 2.0f * u.x;
    float r = safe_sqrt(1.0f - z * z);
    float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Uniform barycentrics over a triangle (the square-root-free low-distortion map of
/// Heitz 2019); returns (b0, b1), b2 = 1 - b0 - b1.
inline Vec2 sample_uniform_triangle(Vec2 u) {
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

/// The power heuristic with beta = 2 for two strategies with one sample each.
inline float power_heuristic(float pdf_a, float pdf_b) {
    if (std::isinf(pdf_a)) return 1.0f;
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    if (std::isinf(a + b)) {  // huge pdfs (a tiny light seen from far away): the ratio form
        float r = pdf_b / pdf_a;
        return 1.0f / (1.0f + r * r);
    }
    return (a + b) > 0.0f ? a / (a + b) : 0.0f;
}

/// A discrete distribution sampled by binary search over its CDF.
class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(const std::vector<double>& weights);
    size_t size() const { return pmf_.size(); }
    bool empty() const { return pmf_.empty(); }
    /// Index drawn with probability pmf(i); `u` in [0, 1).
    size_t sample(float u) const;
    float pmf(size_t i) const { return i < pmf_.size() ? pmf_[i] : 0.0f; }

private:
    std::vector<float> pmf_;
    std::vector<double> cdf_;  ///< size() + 1 entries, cdf_[0] = 0, cdf_.back() = 1
};

}  // namespace ptcr
