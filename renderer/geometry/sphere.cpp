#include "renderer/geometry/sphere.h"

#include <cmath>

namespace ptcr {

SphereShape SphereShape::from_transform(const Mat4d& m) {
    SphereShape s;
    s.world_from_object = m;
    s.object_from_world = glm::inverse(m);
    Mat3d lin(m);
    s.normal_matrix = glm::transpose(glm::inverse(lin));
    s.area_jacobian_det = std::fabs(glm::determinant(lin));
    s.center = Vec3d(m[3]);
    // Round when the columns are orthogonal with equal lengths.
    double l0 = glm::length(lin[0]), l1 = glm::length(lin[1]), l2 = glm::length(lin[2]);
    double lmax = std::fmax(l0, std::fmax(l1, l2));
    double tol = 1e-6 * lmax;
    s.is_round = std::fabs(l0 - l1) <= tol && std::fabs(l1 - l2) <= tol &&
                 std::fabs(glm::dot(lin[0], lin[1])) <= tol * lmax &&
                 std::fabs(glm::dot(lin[1], lin[2])) <= tol * lmax &&
                 std::fabs(glm::dot(lin[0], lin[2])) <= tol * lmax;
    s.radius = (l0 + l1 + l2) / 3.0;
    return s;
}

Aabb SphereShape::bounds() const {
    // Exact bounds of an ellipsoid: half-extent along axis i is the norm of row i of M.
    Mat3d lin(world_from_object);
    Aabb b;
    Vec3 half;
    for (int i = 0; i < 3; ++i)
        half[i] = static_cast<float>(std::sqrt(lin[0][i] * lin[0][i] + lin[1][i] * lin[1][i] +
                                               lin[2][i] * lin[2][i]) * (1.0 + 1e-6));
    Vec3 c(center);
    b.grow(c - half);
    b.grow(c + half);
    return b;
}

double SphereShape::surface_area() const {
    if (is_round) return 4.0 * M_PI * radius * radius;
    // Knud Thomsen's approximation (error < 1.1%); only used to weight light selection.
    Mat3d lin(world_from_object);
    // Semi-axes: singular values of the linear part.
    Mat3d ata = glm::transpose(lin) * lin;
    // Eigenvalues of a symmetric 3x3 (closed form).
    double p1 = ata[0][1] * ata[0][1] + ata[0][2] * ata[0][2] + ata[1][2] * ata[1][2];
    double q = (ata[0][0] + ata[1][1] + ata[2][2]) / 3.0;
    double p2 = (ata[0][0] - q) * (ata[0][0] - q) + (ata[1][1] - q) * (ata[1][1] - q) +
                (ata[2][2] - q) * (ata[2][2] - q) + 2.0 * p1;
    double p = std::sqrt(p2 / 6.0);
    double e1 = q, e2 = q, e3 = q;
    if (p > 0) {
        Mat3d bm = (1.0 / p) * (ata - q * Mat3d(1.0));
        double r = glm::clamp(glm::determinant(bm) / 2.0, -1.0, 1.0);
        double phi = std::acos(r) / 3.0;
        e1 = q + 2 * p * std::cos(phi);
        e3 = q + 2 * p * std::cos(phi + 2.0 * M_PI / 3.0);
        e2 = 3 * q - e1 - e3;
    }
    double a = std::sqrt(std::fmax(e1, 0.0)), b = std::sqrt(std::fmax(e2, 0.0)),
           c = std::sqrt(std::fmax(e3, 0.0));
    const double k = 1.6075;
    double ap = std::pow(a, k), bp = std::pow(b, k), cp = std::pow(c, k);
    return 4.0 * M_PI * std::pow((ap * bp + ap * cp + bp * cp) / 3.0, 1.0 / k);
}

std::optional<SphereHit> intersect_sphere(const SphereShape& s, const Ray& ray, float t_max) {
    Vec3d o = transform_point(s.object_from_world, Vec3d(ray.o));
    Vec3d d = transform_vector(s.object_from_world, Vec3d(ray.d));
    double a = glm::dot(d, d);
    if (!(a > 0.0)) return std::nullopt;
    double b = 2.0 * glm::dot(d, o);
    // Discriminant in the numerically stable form 4a (r^2 - |o - (b / 2a) d|^2).
    Vec3d f = o - (b / (2.0 * a)) * d;
    double disc = 4.0 * a * (1.0 - glm::dot(f, f));
    if (disc < 0.0) return std::nullopt;
    double root = std::sqrt(disc);
    double c = glm::dot(o, o) - 1.0;
    double q = (b < 0.0) ? -0.5 * (b - root) : -0.5 * (b + root);
    double t0 = q / a, t1 = (q != 0.0) ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    double t = t0;
    if (!(t > 0.0)) t = t1;
    if (!(t > 0.0) || !(t < double(t_max))) return std::nullopt;
    Vec3d p = o + t * d;
    double len = glm::length(p);
    if (!(len > 0.0)) return std::nullopt;
    return SphereHit{static_cast<float>(t), p / len};
}

SurfacePoint sphere_point(const SphereShape& s, const Vec3d& p_object) {
    SurfacePoint sp;
    Vec3d pw = transform_point(s.world_from_object, p_object);
    sp.p = Vec3(pw);
    // Object-space error of the reprojected point, carried through the transform, plus the
    // rounding of the world-space result.
    Mat3d lin(s.world_from_object);
    Vec3d abs_obj = glm::abs(p_object);
    Vec3d err_obj = double(gamma_bound(5)) * abs_obj;
    Vec3d err(0.0);
    for (int i = 0; i < 3; ++i) {
        double row_abs = 0.0, row_err = 0.0;
        for (int j = 0; j < 3; ++j) {
            row_abs += std::fabs(lin[j][i]) * abs_obj[j];
            row_err += std::fabs(lin[j][i]) * err_obj[j];
        }
        err[i] = double(gamma_bound(3)) * (row_abs + std::fabs(s.world_from_object[3][i])) +
                 (1.0 + double(gamma_bound(3))) * row_err;
    }
    sp.error = Vec3(err);
    sp.ng = Vec3(glm::normalize(s.normal_matrix * p_object));
    return sp;
}

Vec2 sphere_uv(const Vec3d& p) {
    double u = std::atan2(p.z, p.x) / (2.0 * M_PI) + 0.5;
    double v = std::acos(glm::clamp(p.y, -1.0, 1.0)) / M_PI;
    return {static_cast<float>(u), static_cast<float>(v)};
}

}  // namespace ptcr
