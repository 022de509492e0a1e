#include "engine/editor/manipulate.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {

/// Bounds of an origin-centred shape under an affine map, from per-axis half extents:
/// half_extent_i = f(row i of the linear part).
template <class F>
Aabb3d affine_bounds(const Mat4d& m, F half_extent_of_row) {
    Aabb3d b;
    Vec3d t(m[3]);
    Vec3d h;
    for (int i = 0; i < 3; ++i) h[i] = half_extent_of_row(Vec3d(m[0][i], m[1][i], m[2][i]));
    b.grow(t - h);
    b.grow(t + h);
    return b;
}

double focus_distance_of(const CameraDesc& cam) {
    if (cam.focus_distance > 0.0 && std::isfinite(cam.focus_distance)) return cam.focus_distance;
    double d = glm::length(cam.target - cam.position);
    return d > 0.0 && std::isfinite(d) ? d : 5.0;
}

/// World from object for a primitive centred on the view axis: `rotation` columns as axes.
ObjectDesc place_primitive(const CameraDesc& cam, double aspect, std::string name, ShapeKind shape,
                           double size_fraction, bool face_camera) {
    ViewBasis v = view_basis(cam, aspect);
    double dist = focus_distance_of(cam);
    double half_view = v.orthographic ? v.ortho_half_height : v.tan_half_v * dist;
    double s = size_fraction * half_view;
    Vec3d centre = v.origin + dist * v.forward;
    Mat4d rot(1.0);
    if (face_camera) {
        rot[0] = glm::dvec4(v.right, 0.0);
        rot[1] = glm::dvec4(-v.forward, 0.0);
        rot[2] = glm::dvec4(-v.up, 0.0);
    }
    ObjectDesc o;
    o.name = std::move(name);
    o.shape = shape;
    o.transform = translation_matrix(centre) * rot * scale_matrix(Vec3d(s));
    return o;
}

}  // namespace

Aabb3d object_world_bounds(const SceneDesc& scene, int object) {
    if (object < 0 || object >= static_cast<int>(scene.objects.size())) return {};
    const ObjectDesc& o = scene.objects[static_cast<size_t>(object)];
    const Mat4d& m = o.transform;
    switch (o.shape) {
        case ShapeKind::Sphere:
            return affine_bounds(m, [](const Vec3d& r) { return glm::length(r); });
        case ShapeKind::Box:
            return affine_bounds(m, [](const Vec3d& r) { return std::fabs(r.x) + std::fabs(r.y) + std::fabs(r.z); });
        case ShapeKind::Quad:
            return affine_bounds(m, [](const Vec3d& r) { return std::fabs(r.x) + std::fabs(r.z); });
        case ShapeKind::Mesh: break;
    }
    Aabb3d b;
    if (o.mesh < 0 || o.mesh >= static_cast<int>(scene.meshes.size())) return b;
    for (const Vec3& p : scene.meshes[static_cast<size_t>(o.mesh)].positions)
        b.grow(transform_point(m, Vec3d(p)));
    return b;
}

Aabb3d scene_world_bounds(const SceneDesc& scene, bool visible_only) {
    Aabb3d b;
    for (size_t i = 0; i < scene.objects.size(); ++i)
        if (!visible_only || scene.objects[i].visible) b.grow(object_world_bounds(scene, static_cast<int>(i)));
    return b;
}

ViewBasis view_basis(const CameraDesc& cam, double aspect) {
    // Mirrors renderer/integrator/camera.cpp so that what the editor projects is what the renderer shows.
    ViewBasis v;
    Vec3d f = cam.target - cam.position;
    if (!(glm::length(f) > 0.0)) f = {0, 0, -1};
    f = glm::normalize(f);
    Vec3d r = glm::cross(f, cam.up);
    if (!(glm::length(r) > 1e-9)) r = glm::cross(f, std::fabs(f.y) < 0.9 ? Vec3d(0, 1, 0) : Vec3d(1, 0, 0));
    r = glm::normalize(r);
    v.origin = cam.position;
    v.forward = f;
    v.right = r;
    v.up = glm::cross(r, f);
    v.tan_half_v = std::tan(0.5 * glm::radians(glm::clamp(cam.vfov_deg, 1e-3, 179.0)));
    v.aspect = aspect > 0.0 ? aspect : (cam.aspect > 0.0 ? cam.aspect : 1.0);
    v.orthographic = cam.orthographic;
    v.ortho_half_height = 0.5 * (cam.ortho_height > 0.0 ? cam.ortho_height : 2.0);
    return v;
}

Vec3d project(const ViewBasis& v, const Vec3d& p) {
    Vec3d d = p - v.origin;
    double z = glm::dot(d, v.forward);
    double x = glm::dot(d, v.right), y = glm::dot(d, v.up);
    if (v.orthographic) return {x / (v.ortho_half_height * v.aspect), y / v.ortho_half_height, z};
    double w = z * v.tan_half_v;
    return {x / (w * v.aspect), y / w, z};
}

ViewRay ndc_ray(const ViewBasis& v, Vec2 ndc) {
    double sx = static_cast<double>(ndc.x), sy = static_cast<double>(ndc.y);
    if (v.orthographic) {
        Vec3d o = v.origin + sx * v.ortho_half_height * v.aspect * v.right + sy * v.ortho_half_height * v.up;
        return {o, v.forward};
    }
    return {v.origin, v.forward + sx * v.tan_half_v * v.aspect * v.right + sy * v.tan_half_v * v.up};
}

Mat4d drag_in_view_plane(const Mat4d& transform, const CameraDesc& cam, double aspect, Vec2 ndc_from,
                         Vec2 ndc_to, Vec3d pivot) {
    ViewBasis v = view_basis(cam, aspect);
    double depth = glm::dot(pivot - v.origin, v.forward);
    if (!(depth > 0.0) || !std::isfinite(depth)) return transform;
    auto hit = [&](Vec2 ndc, Vec3d* out) {
        ViewRay r = ndc_ray(v, ndc);
        double dn = glm::dot(r.direction, v.forward);
        if (!(dn > 0.0)) return false;
        double t = (depth - glm::dot(r.origin - v.origin, v.forward)) / dn;
        *out = r.origin + t * r.direction;
        return is_finite(*out);
    };
    Vec3d a, b;
    if (!hit(ndc_from, &a) || !hit(ndc_to, &b)) return transform;
    return translation_matrix(b - a) * transform;
}

CameraDesc frame_bounds(const CameraDesc& cam, const Aabb3d& bounds, double aspect) {
    if (bounds.empty() || !is_finite(bounds.lo) || !is_finite(bounds.hi)) return cam;
    ViewBasis v = view_basis(cam, aspect);
    const Vec3d c = bounds.center();
    // A point (or a tiny box) is framed as a small box, not from an infinitesimal distance.
    const double r_min = 1e-4 * (1.0 + std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)}));
    const double r = std::max(0.5 * glm::length(bounds.extent()), r_min);
    Aabb3d box = bounds;
    box.grow(c - Vec3d(r_min));
    box.grow(c + Vec3d(r_min));
    constexpr double kMargin = 1.02;
    // Exact fit of the 8 corners: with the camera at c - d f, a corner at (x, y, z) in the view
    // frame (relative to c) has depth d + z and must satisfy |x| <= (d + z) tan_h, |y| <= ...
    const double tan_v = v.tan_half_v / kMargin, tan_h = v.tan_half_v * v.aspect / kMargin;
    double dist = 0.0, half_height = 1e-6, max_back = -r;
    for (int i = 0; i < 8; ++i) {
        Vec3d d = box.corner(i) - c;
        double x = std::fabs(glm::dot(d, v.right)), y = std::fabs(glm::dot(d, v.up)), z = glm::dot(d, v.forward);
        dist = std::max({dist, x / tan_h - z, y / tan_v - z});
        half_height = std::max({half_height, y * kMargin, x * kMargin / v.aspect});
        max_back = std::max(max_back, -z);
    }
    CameraDesc out = cam;
    if (v.orthographic) {
        out.ortho_height = 2.0 * half_height;
        dist = max_back + r + 1e-3;
    } else {
        dist = std::max(dist, max_back + 1e-3 * r);  // every corner in front of the camera
    }
    out.position = c - dist * v.forward;
    out.target = c;
    if (out.focus_distance > 0.0) out.focus_distance = dist;
    return out;
}

Mat4d look_transform(const Vec3d& position, const Vec3d& direction) {
    Vec3d f = glm::length(direction) > 0.0 && is_finite(direction) ? glm::normalize(direction) : Vec3d(0, -1, 0);
    Vec3d z = -f;
    Vec3d up = std::fabs(z.y) < 0.999 ? Vec3d(0, 1, 0) : Vec3d(0, 0, -1);
    Vec3d x = glm::normalize(glm::cross(up, z));
    Vec3d y = glm::cross(z, x);
    Mat4d m(1.0);
    m[0] = glm::dvec4(x, 0.0);
    m[1] = glm::dvec4(y, 0.0);
    m[2] = glm::dvec4(z, 0.0);
    m[3] = glm::dvec4(position, 1.0);
    return m;
}

Vec3d forward_axis(const Mat4d& m) {
    Vec3d f = -Vec3d(m[2]);
    return glm::length(f) > 0.0 ? glm::normalize(f) : Vec3d(0, 0, -1);
}

ObjectDesc make_sphere_object(const CameraDesc& cam, double aspect, std::string name) {
    return place_primitive(cam, aspect, std::move(name), ShapeKind::Sphere, 0.2, false);
}
ObjectDesc make_box_object(const CameraDesc& cam, double aspect, std::string name) {
    return place_primitive(cam, aspect, std::move(name), ShapeKind::Box, 0.2, false);
}
ObjectDesc make_quad_object(const CameraDesc& cam, double aspect, std::string name) {
    return place_primitive(cam, aspect, std::move(name), ShapeKind::Quad, 0.3, true);
}

}  // namespace ptcr
