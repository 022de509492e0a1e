#include "renderer/geometry/triangle.h"

#include <cmath>

namespace ptcr {

namespace {
int max_dimension(const Vec3& v) { return (v.x > v.y) ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2); }
Vec3 permute(const Vec3& v, int x, int y, int z) { return {v[x], v[y], v[z]}; }
}  // namespace

std::optional<TriangleHit> intersect_triangle(const Ray& ray, float t_max, const Vec3& p0,
                                              const Vec3& p1, const Vec3& p2, bool conservative_t) {
    // Degenerate triangles have no surface.
    Vec3 c = glm::cross(p2 - p0, p1 - p0);
    if (glm::dot(c, c) == 0.0f) return std::nullopt;

    // Ray-centred coordinates: ray along +z, shear so the ray direction becomes (0, 0, 1).
    Vec3 p0t = p0 - ray.o, p1t = p1 - ray.o, p2t = p2 - ray.o;
    int kz = max_dimension(glm::abs(ray.d));
    int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
    Vec3 d = permute(ray.d, kx, ky, kz);
    p0t = permute(p0t, kx, ky, kz);
    p1t = permute(p1t, kx, ky, kz);
    p2t = permute(p2t, kx, ky, kz);
    float sx = -d.x / d.z, sy = -d.y / d.z, sz = 1.0f / d.z;
    p0t.x += sx * p0t.z; p0t.y += sy * p0t.z;
    p1t.x += sx * p1t.z; p1t.y += sy * p1t.z;
    p2t.x += sx * p2t.z; p2t.y += sy * p2t.z;

    // Edge functions. Shared edges are evaluated identically (up to sign) by both triangles.
    float e0 = p1t.x * p2t.y - p1t.y * p2t.x;
    float e1 = p2t.x * p0t.y - p2t.y * p0t.x;
    float e2 = p0t.x * p1t.y - p0t.y * p1t.x;
    if (e0 == 0.0f || e1 == 0.0f || e2 == 0.0f) {
        // On an edge in float: decide in double so that hits on edges are not lost.
        e0 = static_cast<float>(double(p1t.x) * double(p2t.y) - double(p1t.y) * double(p2t.x));
        e1 = static_cast<float>(double(p2t.x) * double(p0t.y) - double(p2t.y) * double(p0t.x));
        e2 = static_cast<float>(double(p0t.x) * double(p1t.y) - double(p0t.y) * double(p1t.x));
    }
    if ((e0 < 0 || e1 < 0 || e2 < 0) && (e0 > 0 || e1 > 0 || e2 > 0)) return std::nullopt;
    float det = e0 + e1 + e2;
    if (det == 0.0f || !std::isfinite(det)) return std::nullopt;

    // Scaled distance, compared against t_max without dividing.
    p0t.z *= sz; p1t.z *= sz; p2t.z *= sz;
    float t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
    if (det < 0 && (t_scaled >= 0 || t_scaled < t_max * det)) return std::nullopt;
    if (det > 0 && (t_scaled <= 0 || t_scaled > t_max * det)) return std::nullopt;

    float inv_det = 1.0f / det;
    float b0 = e0 * inv_det, b1 = e1 * inv_det, b2 = e2 * inv_det;
    float t = t_scaled * inv_det;

    // Make sure t is conservatively greater than zero (bound on its rounding error), unless the
    // caller relaxes this for a ray spawned with an error-bounded offset from a triangle it
    // skips (see ray.h): the bound would otherwise discard true hits on a neighbouring surface
    // within it, such as the adjacent wall at the inside corner of a box.
    float max_zt = max_component(glm::abs(Vec3(p0t.z, p1t.z, p2t.z)));
    float delta_z = gamma_bound(3) * max_zt;
    float max_xt = max_component(glm::abs(Vec3(p0t.x, p1t.x, p2t.x)));
    float max_yt = max_component(glm::abs(Vec3(p0t.y, p1t.y, p2t.y)));
    float delta_x = gamma_bound(5) * (max_xt + max_zt);
    float delta_y = gamma_bound(5) * (max_yt + max_zt);
    float delta_e = 2.0f * (gamma_bound(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    float max_e = max_component(glm::abs(Vec3(e0, e1, e2)));
    float delta_t = 3.0f * (gamma_bound(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) *
                    std::fabs(inv_det);
    if (t <= (conservative_t ? delta_t : 0.0f)) return std::nullopt;
    return TriangleHit{t, b0, b1, b2};
}

}  // namespace ptcr
