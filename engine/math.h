#pragma once
// Basic math types for the engine and renderer. GLM provides the vector and matrix types;
// scene transforms are kept in double precision and converted to float when baked.
#include <glm/glm.hpp>

#include <cmath>
#include <limits>

namespace ptcr {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Vec3d = glm::dvec3;
using Mat4d = glm::dmat4;
using Mat3d = glm::dmat3;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// Translation, rotation (XYZ Euler angles in degrees, applied X then Y then Z) and
/// non-uniform scale, composed as T * Rz * Ry * Rx * S.
Mat4d compose_trs(const Vec3d& translation, const Vec3d& rotation_deg, const Vec3d& scale);
Mat4d translation_matrix(const Vec3d& t);
Mat4d scale_matrix(const Vec3d& s);
/// Rotation about `axis` (need not be normalized) by `degrees`, right-handed.
Mat4d rotation_matrix(const Vec3d& axis, double degrees);

inline Vec3d transform_point(const Mat4d& m, const Vec3d& p) {
    return Vec3d(m * glm::dvec4(p, 1.0));
}
inline Vec3d transform_vector(const Mat4d& m, const Vec3d& v) {
    return Vec3d(m * glm::dvec4(v, 0.0));
}

inline float max_component(const Vec3& v) { return std::fmax(v.x, std::fmax(v.y, v.z)); }
inline float luminance(const Vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }
inline bool is_finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool is_finite(const Vec3d& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace ptcr
