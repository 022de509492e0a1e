// SceneGeometry's queries: closest hit, occlusion and traversal cost through the two levels,
// and the hit's surface interaction (renderer/geometry/scene_geometry.h).
#include <algorithm>
#include <cmath>

#include "renderer/geometry/scene_geometry.h"
#include "renderer/geometry/triangle.h"

namespace ptcr {

size_t SceneGeometry::instance_of(uint32_t prim) const {
    auto it = std::upper_bound(instance_prim_base_.begin(), instance_prim_base_.end(), prim);
    return static_cast<size_t>(it - instance_prim_base_.begin()) - 1;
}

TriangleVerts SceneGeometry::triangle(uint32_t prim) const {
    const Instance& in = instances_[instance_of(prim)];
    return in.world_triangle(prim - in.prim_base);
}

std::vector<TriangleVerts> SceneGeometry::world_triangles() const {
    std::vector<TriangleVerts> out;
    out.reserve(ntri_);
    for (const Instance& in : instances_)
        for (uint32_t p = 0; p < in.geom->size(); ++p) out.push_back(in.world_triangle(p));
    return out;
}

size_t SceneGeometry::bytes() const {
    size_t bytes = top_.stats().bytes + instances_.size() * sizeof(Instance) + spheres_.size() * sizeof(SphereShape);
    std::vector<const MeshGeometry*> seen;
    for (const Instance& in : instances_) {
        bytes += in.light_of_tri.capacity() * 4;
        if (std::find(seen.begin(), seen.end(), in.geom.get()) != seen.end()) continue;
        seen.push_back(in.geom.get());
        bytes += in.geom->bytes();
    }
    return bytes;
}

SceneGeometry::BvhSummary SceneGeometry::bvh_summary() const {
    BvhSummary b;
    b.instances = instances_.size();
    b.top_nodes = top_.stats().nodes;
    b.nodes = b.top_nodes;
    std::vector<const MeshGeometry*> seen;
    for (const Instance& in : instances_) {
        if (std::find(seen.begin(), seen.end(), in.geom.get()) != seen.end()) continue;
        seen.push_back(in.geom.get());
        b.nodes += in.geom->bvh.stats().nodes;
    }
    b.geometries = seen.size();
    return b;
}

// What a query needs to know about the closest hit so far.
struct SceneGeometry::HitCtx {
    const SceneGeometry* scene;
    bool any = false;       // occlusion query: stop at the first hit
    bool scalar = false;
    uint32_t* cost = nullptr;  // BVH cost query: count nodes and primitive tests
    uint32_t entry = kNoPrim;  // top-level entry hit: instance, or instances + sphere index
    uint32_t local = 0;        // triangle within the instance
    float b1 = 0.0f, b2 = 0.0f;
    Vec3d p_object{0.0};
};

namespace {
// Global skip ids as seen inside an instance: its own triangles by local id, others never match
// but still mark the ray as leaving a triangle (see intersect_triangle's conservative_t).
constexpr uint32_t kOtherPrim = kNoPrim - 1;
uint32_t local_skip(uint32_t global, uint32_t base, uint32_t n) {
    if (global == kNoPrim) return kNoPrim;
    return global >= base && global - base < n ? global - base : kOtherPrim;
}
}  // namespace

float SceneGeometry::top_test(void* vctx, uint32_t entry, const Ray& ray, float t_max) {
    auto* c = static_cast<HitCtx*>(vctx);
    const SceneGeometry& s = *c->scene;
    const auto ninst = static_cast<uint32_t>(s.instances_.size());
    if (entry >= ninst) {
        auto h = intersect_sphere(s.spheres_[entry - ninst], ray, t_max);
        if (c->cost) ++*c->cost;
        if (!h) return kInfinity;
        if (c->any) return 0.0f;
        c->entry = entry;
        c->p_object = h->p_object;
        return h->t;
    }
    const Instance& in = s.instances_[entry];
    const MeshGeometry& g = *in.geom;
    Ray r{ray.o, ray.d, local_skip(ray.skip_prim, in.prim_base, g.size()),
          local_skip(ray.skip_prim_end, in.prim_base, g.size())};
    // World t = (local unit t + shift) / scale.
    float scale = 1.0f, shift = 0.0f, tm = t_max;
    if (!in.identity) {
        const Vec3 o = in.to_local.point(ray.o);
        const Vec3 err = in.to_local.point_error(ray.o, Vec3(0.0f));
        Vec3 d = in.to_local.vector(ray.d);
        scale = glm::length(d);
        if (!(scale > 0.0f) || !std::isfinite(scale)) return kInfinity;
        d /= scale;
        // Move the origin forward past its rounding error (pbrt-v4's ray transform), so that a
        // ray leaving a surface does not start behind it in the instance's space.
        shift = glm::dot(glm::abs(d), err);
        r.o = o + d * shift;
        r.d = d;
        tm = t_max * scale - shift;
        if (!(tm > 0.0f)) return kInfinity;
    }
    if (c->cost) {
        *c->cost += 1 + g.bvh.traversal_cost(r, tm);
        WideHit ch;
        if (!g.bvh.intersect(r, tm, &ch)) return kInfinity;
        const float t = (ch.t + shift) / scale;
        return t < t_max ? t : kInfinity;
    }
    if (c->any) return g.bvh.occluded(r, tm, {}, c->scalar) ? 0.0f : kInfinity;
    WideHit wh;
    if (!g.bvh.intersect(r, tm, &wh, {}, c->scalar)) return kInfinity;
    const float t = (wh.t + shift) / scale;
    if (!(t < t_max)) return kInfinity;  // rounding put it at the current closest: a tie
    c->entry = entry;
    c->local = wh.prim;
    c->b1 = wh.b1;
    c->b2 = wh.b2;
    return t;
}

namespace {
// Primitive tests want unit directions (see intersect_triangle); t is rescaled to the caller's.
struct UnitRay {
    Ray ray;
    float scale;  // |caller's d|: t_unit = t * scale
};
UnitRay to_unit(const Ray& r) {
    float len = glm::length(r.d);
    if (!(len > 0.0f) || !std::isfinite(len)) return {r, 1.0f};
    return {{r.o, r.d / len, r.skip_prim, r.skip_prim_end}, len};
}
}  // namespace

std::optional<SurfaceInteraction> SceneGeometry::intersect(const Ray& caller_ray, float t_max) const {
    const UnitRay unit = to_unit(caller_ray);
    const Ray& ray = unit.ray;
    t_max *= unit.scale;
    HitCtx ctx{this};
    ctx.scalar = scalar_traversal_;
    float t = kInfinity;
    const auto nentries = static_cast<uint32_t>(instances_.size() + spheres_.size());
    if (use_bvh_) {
        WideHit wh;
        if (!top_.intersect(ray, t_max, &wh, {&SceneGeometry::top_test, &ctx}, scalar_traversal_)) return std::nullopt;
        t = wh.t;
    } else {
        // Brute force (to show what the BVH buys): every triangle and sphere, no tree. World-space
        // triangles: an affine map keeps barycentrics, so the hit is rebuilt as from the BVH.
        for (uint32_t e = 0; e < nentries; ++e) {
            if (e >= instances_.size()) {
                float ts = top_test(&ctx, e, ray, t_max);
                if (ts < t_max) t_max = t = ts;
                continue;
            }
            const Instance& in = instances_[e];
            for (uint32_t p = 0; p < in.geom->size(); ++p) {
                if (in.prim_base + p == ray.skip_prim || in.prim_base + p == ray.skip_prim_end) continue;
                const TriangleVerts tv = in.world_triangle(p);
                auto h = intersect_triangle(ray, t_max, tv.p0, tv.p1, tv.p2, ray.skip_prim == kNoPrim);
                if (!h || !(h->t < t_max)) continue;
                t_max = t = h->t;
                ctx.entry = e;
                ctx.local = p;
                ctx.b1 = h->b1;
                ctx.b2 = h->b2;
            }
        }
    }
    if (ctx.entry == kNoPrim) return std::nullopt;
    SurfaceInteraction si = make_interaction(ctx, t);
    si.t = t / unit.scale;
    return si;
}

bool SceneGeometry::occluded(const Ray& caller_ray, float t_max) const {
    const UnitRay unit = to_unit(caller_ray);
    const Ray& ray = unit.ray;
    t_max *= unit.scale;
    if (use_bvh_) {
        HitCtx ctx{this};
        ctx.any = true;
        ctx.scalar = scalar_traversal_;
        return top_.occluded(ray, t_max, {&SceneGeometry::top_test, &ctx}, scalar_traversal_);
    }
    return intersect(caller_ray, t_max / unit.scale).has_value();
}

uint32_t SceneGeometry::traversal_cost(const Ray& caller_ray) const {
    if (!use_bvh_) return ntri_ + static_cast<uint32_t>(spheres_.size());
    const UnitRay unit = to_unit(caller_ray);
    // Instances and spheres tested by the top level, plus nodes and triangles inside instances.
    uint32_t cost = 0;
    HitCtx ctx{this};
    ctx.cost = &cost;
    WideHit wh;
    top_.intersect(unit.ray, kInfinity, &wh, {&SceneGeometry::top_test, &ctx}, true);
    return cost;
}

SurfaceInteraction SceneGeometry::make_interaction(const HitCtx& h, float t) const {
    SurfaceInteraction si;
    si.t = t;
    const auto ninst = static_cast<uint32_t>(instances_.size());
    if (h.entry >= ninst) {
        const uint32_t i = h.entry - ninst;
        si.prim = ntri_ + i;
        si.info = sphere_info_[i];
        const SphereShape& sh = spheres_[i];
        si.sp = sphere_point(sh, h.p_object);
        si.ns = si.sp.ng;
        si.uv = sphere_uv(h.p_object);
        return si;
    }
    const Instance& in = instances_[h.entry];
    const MeshGeometry& g = *in.geom;
    const uint32_t p = h.local;
    si.prim = in.prim_base + p;
    const bool per_tri = !g.tri_material.empty();
    si.info.material = per_tri ? g.tri_material[p] : in.material;
    si.info.object = per_tri ? g.tri_object[p] : in.object;
    si.info.light = in.light_of_tri.empty() ? -1 : in.light_of_tri[p];

    const TriangleVerts& tl = g.tris[p];
    TriangleHit th{t, 1.0f - h.b1 - h.b2, h.b1, h.b2};
    // Object space first; then the point with its error, and the normals, go to world space.
    SurfacePoint sp = triangle_point(th, tl.p0, tl.p1, tl.p2);
    auto to_world_n = [&](const Vec3& n) {
        if (in.identity) return n;
        Vec3 w = in.normal_to_world(n);
        float len = glm::length(w);
        return len > 0.0f && std::isfinite(len) ? w / len : n;
    };
    auto to_world_v = [&](const Vec3& v) { return in.identity ? v : in.to_world.vector(v); };
    if (!in.identity) {
        Vec3 pw = in.to_world.point(sp.p);
        sp.error = in.to_world.point_error(sp.p, sp.error);
        sp.p = pw;
        sp.ng = to_world_n(sp.ng);
    }
    sp.planar_prim = si.prim;
    si.sp = sp;
    si.ns = sp.ng;
    if (!g.vidx.empty() && g.vidx[3 * p] != ~0u) {
        const uint32_t v0 = g.vidx[3 * p], v1 = g.vidx[3 * p + 1], v2 = g.vidx[3 * p + 2];
        Vec3 n = th.b0 * g.normals[v0] + th.b1 * g.normals[v1] + th.b2 * g.normals[v2];
        float len = glm::length(n);
        if (len > 0.0f && std::isfinite(len)) si.ns = to_world_n(n / len);
        si.uv = th.b0 * g.uvs[v0] + th.b1 * g.uvs[v1] + th.b2 * g.uvs[v2];
        si.uv1 = th.b0 * g.uvs1[v0] + th.b1 * g.uvs1[v1] + th.b2 * g.uvs1[v2];
        si.color = th.b0 * g.colors[v0] + th.b1 * g.colors[v1] + th.b2 * g.colors[v2];
        const float handed = in.flips ? -1.0f : 1.0f;
        Vec4 t0 = g.tangents[v0], t1 = g.tangents[v1], t2 = g.tangents[v2];
        if (t0.w != 0.0f && t1.w != 0.0f && t2.w != 0.0f) {
            Vec3 tv = to_world_v(th.b0 * Vec3(t0) + th.b1 * Vec3(t1) + th.b2 * Vec3(t2));
            si.tangent = Vec4(tv, t0.w * handed);
        } else {
            // No authored tangents: dp/du of the triangle from its UVs.
            Vec2 uv0 = g.uvs[v0], uv1 = g.uvs[v1], uv2 = g.uvs[v2];
            Vec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
            float det = d1.x * d2.y - d1.y * d2.x;
            if (std::fabs(det) > 1e-20f) {
                Vec3 e1 = tl.p1 - tl.p0, e2 = tl.p2 - tl.p0;
                Vec3 dpdu = to_world_v((d2.y * e1 - d1.y * e2) / det);
                Vec3 dpdv = to_world_v((d1.x * e2 - d2.x * e1) / det);
                // glTF's bitangent points along -v (UV origin top-left).
                float w = glm::dot(glm::cross(si.ns, dpdu), -dpdv) < 0.0f ? -1.0f : 1.0f;
                if (is_finite(dpdu)) si.tangent = Vec4(dpdu, w);
            }
        }
    } else {
        si.uv = {h.b1, h.b2};
    }
    return si;
}

}  // namespace ptcr
