#include "renderer/geometry/mesh_geometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "renderer/geometry/float_util.h"
#include "renderer/geometry/rebase.h"

namespace ptcr {

Affine3 Affine3::from(const Mat4d& t) {
    Affine3 a;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) a.m[r][c] = static_cast<float>(t[c][r]);
    return a;
}

Vec3 Affine3::point_error(const Vec3& p, const Vec3& err) const {
    // pbrt-v4, Transform::operator()(Point3fi): rounding of the products and sums, plus the
    // input error carried through the linear part.
    Vec3 out;
    for (int r = 0; r < 3; ++r) {
        float rounding = std::fabs(m[r][0] * p.x) + std::fabs(m[r][1] * p.y) + std::fabs(m[r][2] * p.z) +
                         std::fabs(m[r][3]);
        float carried = std::fabs(m[r][0]) * err.x + std::fabs(m[r][1]) * err.y + std::fabs(m[r][2]) * err.z;
        out[r] = gamma_bound(3) * rounding + (gamma_bound(3) + 1.0f) * carried;
    }
    return out;
}

size_t MeshGeometry::bytes() const {
    return tris.capacity() * sizeof(TriangleVerts) + vidx.capacity() * 4 + normals.capacity() * sizeof(Vec3) +
           (uvs.capacity() + uvs1.capacity()) * sizeof(Vec2) + (tangents.capacity() + colors.capacity()) * sizeof(Vec4) +
           (tri_material.capacity() + tri_object.capacity()) * 4 + bvh.stats().bytes;
}

void MeshGeometry::build_bvh() {
    auto t0 = std::chrono::steady_clock::now();
    std::vector<Aabb> boxes;
    boxes.reserve(tris.size());
    bounds = Aabb{};
    for (const TriangleVerts& t : tris) {
        Aabb b;
        b.grow(t.p0); b.grow(t.p1); b.grow(t.p2);
        bounds.grow(b);
        boxes.push_back(b);
    }
    // The binary SAH tree is built, collapsed into the wide tree and dropped.
    bvh.build(boxes, tris.empty() ? nullptr : &tris[0].p0, size());
    build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

// Appends `mesh`'s triangles and attributes, positions mapped by `pos` and attributes by
// `attr` (identity for object space). Returns the number of triangles added.
template <class PosFn, class AttrFn>
size_t append_mesh(MeshGeometry& g, const MeshDesc& mesh, bool flips, PosFn pos, AttrFn attr) {
    const size_t nv = mesh.positions.size();
    const bool has_n = mesh.normals.size() == nv;
    const bool has_uv = mesh.uvs.size() == nv;
    const bool has_uv1 = mesh.uvs1.size() == nv;
    const bool has_t = mesh.tangents.size() == nv;
    const bool has_c = mesh.colors.size() == nv;
    const bool has_attr = has_n || has_uv || has_uv1 || has_t || has_c;
    if (has_n) g.has_normals = true;
    std::vector<Vec3> p(nv);
    for (size_t i = 0; i < nv; ++i) p[i] = pos(mesh.positions[i]);
    const auto base = static_cast<uint32_t>(g.normals.size());
    // Grown ahead, geometrically (appending many meshes to the flat geometry must not copy it
    // once per mesh): element-wise growth would copy and page-fault each array many times.
    auto grow = [](auto& v, size_t extra) {
        if (v.capacity() < v.size() + extra) v.reserve(std::max(v.size() + extra, 2 * v.capacity()));
    };
    grow(g.tris, mesh.indices.size() / 3);
    grow(g.vidx, mesh.indices.size());
    if (has_attr) {
        grow(g.normals, nv), grow(g.uvs, nv), grow(g.uvs1, nv), grow(g.tangents, nv), grow(g.colors, nv);
        for (size_t i = 0; i < nv; ++i) {
            Vec3 n(0.0f);
            Vec4 t(0.0f);
            attr(has_n ? &mesh.normals[i] : nullptr, has_t ? &mesh.tangents[i] : nullptr, n, t);
            g.normals.push_back(is_finite(n) ? n : Vec3(0.0f));
            Vec2 uv = has_uv ? mesh.uvs[i] : Vec2(0.0f);
            Vec2 uv1 = has_uv1 ? mesh.uvs1[i] : Vec2(0.0f);
            g.uvs.push_back(std::isfinite(uv.x) && std::isfinite(uv.y) ? uv : Vec2(0.0f));
            g.uvs1.push_back(std::isfinite(uv1.x) && std::isfinite(uv1.y) ? uv1 : Vec2(0.0f));
            g.tangents.push_back(t);
            Vec4 c = has_c ? mesh.colors[i] : Vec4(1.0f);
            if (!std::isfinite(c.x + c.y + c.z + c.w)) c = Vec4(1.0f);
            g.colors.push_back(glm::clamp(c, Vec4(0.0f), Vec4(1.0f)));
        }
    }
    size_t added = 0;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
        if (i0 >= nv || i1 >= nv || i2 >= nv) { ++g.skipped; continue; }
        if (flips) std::swap(i1, i2);  // keep the authored facing under mirror transforms
        TriangleVerts tv{p[i0], p[i1], p[i2]};
        if (!is_finite(tv.p0) || !is_finite(tv.p1) || !is_finite(tv.p2)) { ++g.skipped; continue; }
        if (has_n) {
            // The authored normals define the outside: wind the triangle to agree with them so
            // the geometric normal (used for one-sided emission) faces the same way.
            Vec3 fn = glm::cross(tv.p1 - tv.p0, tv.p2 - tv.p0);
            Vec3 an = g.normals[base + i0] + g.normals[base + i1] + g.normals[base + i2];
            if (glm::dot(fn, an) < 0.0f) { std::swap(i1, i2); std::swap(tv.p1, tv.p2); }
        }
        g.tris.push_back(tv);
        if (has_attr) g.vidx.insert(g.vidx.end(), {base + i0, base + i1, base + i2});
        else g.vidx.insert(g.vidx.end(), {~0u, ~0u, ~0u});
        ++added;
    }
    return added;
}

}  // namespace

Vec3d local_origin_of(const MeshDesc& mesh) {
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const Vec3& p : mesh.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    if (!(lo.x <= hi.x)) return Vec3d(0.0);
    // A float, so that float vertices minus it are exact.
    return Vec3d(Vec3(rebase_point(Vec3d(lo), Vec3d(hi))));
}

std::shared_ptr<MeshGeometry> build_mesh_geometry(std::shared_ptr<const MeshDesc> mesh, const MeshGeometry* previous,
                                                  bool* refit) {
    if (refit) *refit = false;
    auto g = std::make_shared<MeshGeometry>();
    g->tris.reserve(mesh->indices.size() / 3);
    g->vidx.reserve(mesh->indices.size());
    g->local_origin = local_origin_of(*mesh);
    const Vec3d lo = g->local_origin;
    const bool moved = lo != Vec3d(0.0);
    append_mesh(*g, *mesh, false, [&](const Vec3& p) { return moved ? Vec3(Vec3d(p) - lo) : p; },
                [](const Vec3* n, const Vec4* t, Vec3& n_out, Vec4& t_out) {
                    if (n) {
                        float len = glm::length(*n);
                        n_out = len > 0.0f && std::isfinite(len) ? *n / len : Vec3(0.0f);
                    }
                    if (t) {
                        Vec3 tv(*t);
                        float len = glm::length(tv);
                        if (len > 0.0f && std::isfinite(len)) t_out = Vec4(tv / len, t->w < 0 ? -1.0f : 1.0f);
                    }
                });
    bool any_attr = false;
    for (uint32_t v : g->vidx) any_attr = any_attr || v != ~0u;
    if (!any_attr) g->vidx.clear();
    const bool can_refit = previous && previous->source && previous->skipped == 0 && g->skipped == 0 &&
                           previous->size() == g->size() && previous->source->indices == mesh->indices &&
                           previous->local_origin == g->local_origin && !previous->bvh.empty();
    g->source = std::move(mesh);
    if (!can_refit) {
        g->build_bvh();
        return g;
    }
    auto t0 = std::chrono::steady_clock::now();
    g->bvh = previous->bvh;
    g->bvh.refit(&g->tris[0].p0);
    g->bounds = Aabb{};
    for (const TriangleVerts& t : g->tris) {
        g->bounds.grow(t.p0); g->bounds.grow(t.p1); g->bounds.grow(t.p2);
    }
    g->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (refit) *refit = true;
    return g;
}

void append_world_mesh(MeshGeometry& g, const MeshDesc& mesh, const Mat4d& m, int32_t material, int32_t object) {
    const Mat3d nm = glm::transpose(glm::inverse(Mat3d(m)));
    const Mat3d lin(m);
    const bool flips = glm::determinant(lin) < 0.0;
    const double handed = flips ? -1.0 : 1.0;
    size_t added = append_mesh(
        g, mesh, flips, [&](const Vec3& p) { return Vec3(transform_point(m, Vec3d(p))); },
        [&](const Vec3* n, const Vec4* t, Vec3& n_out, Vec4& t_out) {
            if (n) n_out = Vec3(glm::normalize(nm * Vec3d(*n)));
            if (t) {
                Vec3d tw = lin * Vec3d(Vec3(*t));
                double len = glm::length(tw);
                if (len > 0.0 && std::isfinite(len))
                    t_out = Vec4(Vec3(tw / len), static_cast<float>((t->w < 0 ? -1.0 : 1.0) * handed));
            }
        });
    g.tri_material.insert(g.tri_material.end(), added, material);
    g.tri_object.insert(g.tri_object.end(), added, object);
}

void Instance::set_transform(const Mat4d& m) {
    to_world = Affine3::from(m);
    to_local = Affine3::from(glm::inverse(m));
    const Mat3d nm = glm::transpose(glm::inverse(Mat3d(m)));
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) normal[r][c] = static_cast<float>(nm[c][r]);
    flips = glm::determinant(Mat3d(m)) < 0.0;
    identity = m == Mat4d(1.0);
}

Vec3 Instance::normal_to_world(const Vec3& n) const {
    return {normal[0][0] * n.x + normal[0][1] * n.y + normal[0][2] * n.z,
            normal[1][0] * n.x + normal[1][1] * n.y + normal[1][2] * n.z,
            normal[2][0] * n.x + normal[2][1] * n.y + normal[2][2] * n.z};
}

}  // namespace ptcr
