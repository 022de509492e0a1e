#include "engine/editor/trs.h"

#include <cmath>

namespace ptcr {

bool decompose_trs(const Mat4d& m, Trs* out) {
    Trs t;
    t.translation = Vec3d(m[3]);
    Vec3d c[3] = {Vec3d(m[0]), Vec3d(m[1]), Vec3d(m[2])};
    bool exact = m[0][3] == 0.0 && m[1][3] == 0.0 && m[2][3] == 0.0 && m[3][3] == 1.0;
    for (int i = 0; i < 3; ++i) {
        t.scale[i] = glm::length(c[i]);
        if (!(t.scale[i] > 0.0) || !std::isfinite(t.scale[i])) {
            *out = t;
            out->scale[i] = 0.0;
            return false;
        }
    }
    const double scale_ref = std::fmax(t.scale.x, std::fmax(t.scale.y, t.scale.z));
    const double tol = 1e-9 * scale_ref * scale_ref;
    if (std::fabs(glm::dot(c[0], c[1])) > tol || std::fabs(glm::dot(c[1], c[2])) > tol ||
        std::fabs(glm::dot(c[0], c[2])) > tol)
        exact = false;
    if (glm::dot(glm::cross(c[0], c[1]), c[2]) < 0.0) t.scale.x = -t.scale.x;
    // Orthonormalise (Gram-Schmidt) so that a sheared input still gives a rotation.
    Vec3d x = glm::normalize(c[0] / t.scale.x);
    Vec3d y = c[1] - glm::dot(c[1], x) * x;
    y = glm::length(y) > 0.0 ? glm::normalize(y) : Vec3d(0, 1, 0);
    Vec3d z = glm::cross(x, y);
    // R(row, col) for R = Rz(g) Ry(b) Rx(a); columns x, y, z.
    auto R = [&](int row, int col) { return (col == 0 ? x : col == 1 ? y : z)[row]; };
    const double sb = -R(2, 0);
    double a, b, g;
    if (std::fabs(sb) < 1.0 - 1e-12) {
        b = std::asin(sb);
        a = std::atan2(R(2, 1), R(2, 2));
        g = std::atan2(R(1, 0), R(0, 0));
    } else {  // gimbal lock: put everything into x
        b = sb > 0 ? 0.5 * M_PI : -0.5 * M_PI;
        g = 0.0;
        a = std::atan2(-R(1, 2), R(1, 1));
    }
    t.rotation_deg = glm::degrees(Vec3d(a, b, g));
    *out = t;
    return exact;
}

}  // namespace ptcr
