#include "renderer/scene/render_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "engine/mesh_shapes.h"
#include "renderer/geometry/triangle.h"

namespace ptcr {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool finite_transform(const Mat4d& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

}  // namespace

std::shared_ptr<const RenderScene> RenderScene::bake(const SceneDesc& desc, const BakeOptions& opt,
                                                     Diagnostics& diag, const RenderScene* reuse) {
    const auto t_bake = Clock::now();
    auto scene = std::make_shared<RenderScene>();
    RenderScene& s = *scene;
    const FileLoc loc{desc.name, 0};

    // Textures first: materials refer to them. Reused when images and textures are unchanged.
    std::vector<std::shared_ptr<const Image>> images;
    for (size_t i = 0; i < desc.images.size(); ++i) images.push_back(desc.images.shared(i));
    if (reuse && reuse->texture_images_ == images && reuse->texture_descs_ == desc.textures) {
        s.textures_ = reuse->textures_;
        s.texture_diag_ = reuse->texture_diag_;
    } else {
        s.textures_ = std::make_shared<const TextureStore>(desc.images, desc.textures, s.texture_diag_);
    }
    diag.append(s.texture_diag_);
    s.texture_images_ = std::move(images);
    s.texture_descs_ = desc.textures;
    // Materials: index 0 is the default grey; scene materials follow.
    s.materials_.push_back(Material{});
    for (const MaterialDesc& m : desc.materials) s.materials_.push_back(bake_material(m, s.textures_->size(), loc, diag, s.effects_));
    s.media_ = bake_media(desc, s.materials_, loc, diag, s.effects_);
    auto material_index = [&](MaterialId id) -> int32_t {
        return (id >= 0 && static_cast<size_t>(id) < desc.materials.size()) ? id + 1 : 0;
    };

    // Which objects go where: spheres are analytic, quads and boxes join the static world-space
    // geometry, meshes become instances of their (cached) geometry.
    std::vector<StaticShapeKey> static_key;
    std::vector<size_t> mesh_objects;
    for (size_t oi = 0; oi < desc.objects.size(); ++oi) {
        const ObjectDesc& o = desc.objects[oi];
        if (!o.visible) continue;
        const std::string what = "object '" + o.name + "'";
        if (!finite_transform(o.transform)) {
            diag.warning(loc, what + ": non-finite transform, skipped");
            continue;
        }
        if (o.material >= 0 && static_cast<size_t>(o.material) >= desc.materials.size())
            diag.warning(loc, what + ": material index out of range, using the default material");
        const int32_t mat = material_index(o.material);
        if (o.shape == ShapeKind::Sphere) {
            SphereShape sh = SphereShape::from_transform(o.transform);
            if (!(sh.area_jacobian_det > 0.0) || !std::isfinite(sh.area_jacobian_det)) {
                diag.warning(loc, what + ": degenerate sphere transform, skipped");
                continue;
            }
            s.spheres_.push_back(sh);
            s.sphere_info_.push_back(PrimInfo{mat, -1, static_cast<int32_t>(oi)});
        } else if (o.shape == ShapeKind::Quad || o.shape == ShapeKind::Box) {
            static_key.push_back({o.shape, o.transform, mat, static_cast<int32_t>(oi)});
        } else if (o.mesh >= 0 && static_cast<size_t>(o.mesh) < desc.meshes.size()) {
            mesh_objects.push_back(oi);
        } else {
            diag.warning(loc, what + ": mesh index out of range, skipped");
        }
    }
    if (!s.spheres_.empty()) s.effects_.add(Effect::Spheres);

    double bvh_seconds = 0.0;
    // The static geometry (instance 0 when present).
    if (!static_key.empty()) {
        std::shared_ptr<const MeshGeometry> geom;
        if (reuse && !reuse->instances_.empty() && reuse->instances_[0].geom->source == nullptr &&
            reuse->instances_[0].geom->static_key == static_key) {
            geom = reuse->instances_[0].geom;
        } else {
            auto g = std::make_shared<MeshGeometry>();
            const MeshDesc quad = make_quad_mesh();
            const MeshDesc box = make_box_mesh();
            for (const StaticShapeKey& k : static_key)
                append_world_mesh(*g, k.shape == ShapeKind::Quad ? quad : box, k.transform, k.material, k.object);
            g->static_key = static_key;
            g->build_bvh();
            bvh_seconds += g->build_seconds;
            geom = std::move(g);
        }
        Instance in;
        in.geom = geom;
        in.world_bounds = geom->bounds;
        if (geom->size() > 0) s.instances_.push_back(std::move(in));
    }
    // Mesh instances. A geometry is built once per mesh and reused from `reuse` when the mesh
    // is the same object (CowList identity: edited meshes are copies).
    std::unordered_map<const MeshDesc*, std::shared_ptr<const MeshGeometry>> cache;
    if (reuse)
        for (const Instance& in : reuse->instances_)
            if (in.geom->source) cache.emplace(in.geom->source.get(), in.geom);
    std::unordered_map<const MeshDesc*, bool> built_now;
    for (size_t oi : mesh_objects) {
        const ObjectDesc& o = desc.objects[oi];
        std::shared_ptr<const MeshDesc> mesh = desc.meshes.shared(static_cast<size_t>(o.mesh));
        auto it = cache.find(mesh.get());
        if (it == cache.end()) {
            // The same object's geometry in the previous bake: an edit that only moved the
            // mesh's vertices refits its BVH instead of rebuilding it.
            const MeshGeometry* previous = nullptr;
            if (reuse)
                for (const Instance& in : reuse->instances_)
                    if (in.object == static_cast<int32_t>(oi) && in.geom->source) previous = in.geom.get();
            bool refit = false;
            auto g = build_mesh_geometry(mesh, previous, &refit);
            if (refit) ++s.geometries_refit_;
            bvh_seconds += g->build_seconds;
            if (g->skipped)
                diag.warning(loc, "mesh '" + mesh->name + "': " + std::to_string(g->skipped) +
                                      " triangles with bad indices or non-finite positions skipped");
            it = cache.emplace(mesh.get(), std::move(g)).first;
            built_now[mesh.get()] = true;
            ++s.geometries_built_;
        } else if (!built_now.count(mesh.get())) {
            built_now[mesh.get()] = false;
            ++s.geometries_reused_;
        }
        if (it->second->size() == 0) continue;
        Instance in;
        in.geom = it->second;
        in.material = material_index(o.material);
        in.object = static_cast<int32_t>(oi);
        in.set_transform(o.transform);
        const Aabb& lb = in.geom->bounds;
        for (int c = 0; c < 8; ++c) {
            Vec3 corner((c & 1) ? lb.hi.x : lb.lo.x, (c & 2) ? lb.hi.y : lb.lo.y, (c & 4) ? lb.hi.z : lb.lo.z);
            Vec3 w = in.to_world.point(corner);
            Vec3 e = in.to_world.point_error(corner, Vec3(0.0f));
            in.world_bounds.grow(w - e);
            in.world_bounds.grow(w + e);
        }
        s.instances_.push_back(std::move(in));
    }
    for (Instance& in : s.instances_) {
        in.prim_base = s.ntri_;
        s.instance_prim_base_.push_back(s.ntri_);
        s.ntri_ += in.geom->size();
        if (in.geom->has_normals) s.effects_.add(Effect::ShadingNormals);
    }

    // Lights: every primitive with an emissive material. Reserve first: a glowing scanned mesh
    // has hundreds of thousands, and growing the arrays would dominate an interactive re-bake.
    auto is_light_material = [&](int32_t mid) {
        const Material& mat = s.materials_[static_cast<size_t>(mid)];
        return mat.is_emissive() && !mat.desc.emissive_texture.present() && !mat.desc.unlit;
    };
    {
        size_t n = 0;
        for (const Instance& in : s.instances_)
            if (!in.geom->tri_material.empty() || is_light_material(in.material)) n += in.geom->size();
        n = std::min(n, size_t(1) << 26);
        s.lights_.reserve(n + s.spheres_.size() + 8);
        s.emitter_tris_.reserve(n);
    }
    for (Instance& in : s.instances_) {
        const MeshGeometry& g = *in.geom;
        const bool per_tri = !g.tri_material.empty();
        for (uint32_t p = 0; p < g.size(); ++p) {
            const int32_t mid = per_tri ? g.tri_material[p] : in.material;
            const Material& mat = s.materials_[static_cast<size_t>(mid)];
            // Textured emitters are found by BSDF sampling only (their radiance varies over the
            // surface, which light sampling by constant power would get wrong).
            if (!is_light_material(mid)) {
                if (!per_tri) break;
                continue;
            }
            const TriangleVerts t = in.world_triangle(p);
            Light l;
            l.kind = LightKind::Triangle;
            l.prim = in.prim_base + p;
            l.index = static_cast<uint32_t>(s.emitter_tris_.size());
            l.emission = mat.emission;
            l.two_sided = mat.two_sided_emission;
            l.cosine = mat.desc.cosine_emission;
            l.area = 0.5 * glm::length(glm::cross(Vec3d(t.p1) - Vec3d(t.p0), Vec3d(t.p2) - Vec3d(t.p0)));
            if (!(l.area > 0.0)) continue;
            if (in.light_of_tri.empty()) in.light_of_tri.assign(g.size(), -1);
            in.light_of_tri[p] = static_cast<int32_t>(s.lights_.size());
            s.emitter_tris_.push_back(t);
            s.lights_.push_back(l);
        }
    }
    for (uint32_t i = 0; i < s.spheres_.size(); ++i) {
        const Material& mat = s.materials_[static_cast<size_t>(s.sphere_info_[i].material)];
        if (!mat.is_emissive() || mat.desc.emissive_texture.present() || mat.desc.unlit) continue;
        Light l;
        l.kind = LightKind::Sphere;
        l.prim = s.ntri_ + i;
        l.index = i;
        l.emission = mat.emission;
        l.two_sided = mat.two_sided_emission;
        l.cosine = mat.desc.cosine_emission;
        l.area = s.spheres_[i].surface_area();
        if (!(l.area > 0.0)) continue;
        s.sphere_info_[i].light = static_cast<int32_t>(s.lights_.size());
        s.lights_.push_back(l);
    }
    if (!s.lights_.empty()) s.effects_.add(Effect::EmissiveGeometry);

    // The top level over instances, then spheres.
    std::vector<Aabb> bounds;
    bounds.reserve(s.instances_.size() + s.spheres_.size());
    for (const Instance& in : s.instances_) bounds.push_back(in.world_bounds);
    for (const SphereShape& sh : s.spheres_) bounds.push_back(sh.bounds());
    for (const Aabb& b : bounds) s.bounds_.grow(b);
    auto t0 = Clock::now();
    s.top_.build(bounds, nullptr, 0);
    bvh_seconds += since(t0);
    s.scalar_traversal_ = opt.scalar_traversal;
    s.bvh_build_seconds_ = bvh_seconds;
    s.use_bvh_ = opt.use_bvh;

    // Background, sun and punctual lights join the area lights (renderer/lights/scene_lighting.h).
    s.lighting_ = bake_lighting(desc, opt.background_override, s.bounds_, s.lights_, s.effects_, diag,
                                reuse ? &reuse->lighting_ : nullptr);
    // The light tree pays off with many lights but takes seconds to build for hundreds of
    // thousands of emissive triangles (a glowing scanned mesh): an interactive re-bake would
    // stall, so such scenes choose by power (measured: docs/lights.md).
    constexpr size_t kMaxTreeLights = 65536;
    const LightSelection selection =
        s.lights_.size() > kMaxTreeLights ? LightSelection::Power : opt.light_selection;
    s.light_sampler_.build(s, selection);
    s.bake_seconds_ = since(t_bake);
    return scene;
}

size_t RenderScene::instance_of(uint32_t prim) const {
    auto it = std::upper_bound(instance_prim_base_.begin(), instance_prim_base_.end(), prim);
    return static_cast<size_t>(it - instance_prim_base_.begin()) - 1;
}

TriangleVerts RenderScene::triangle(uint32_t prim) const {
    const Instance& in = instances_[instance_of(prim)];
    return in.world_triangle(prim - in.prim_base);
}

std::vector<TriangleVerts> RenderScene::world_triangles() const {
    std::vector<TriangleVerts> out;
    out.reserve(ntri_);
    for (const Instance& in : instances_)
        for (uint32_t p = 0; p < in.geom->size(); ++p) out.push_back(in.world_triangle(p));
    return out;
}

size_t RenderScene::geometry_bytes() const {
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

RenderScene::BvhSummary RenderScene::bvh_summary() const {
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
struct RenderScene::HitCtx {
    const RenderScene* scene;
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

float RenderScene::top_test(void* vctx, uint32_t entry, const Ray& ray, float t_max) {
    auto* c = static_cast<HitCtx*>(vctx);
    const RenderScene& s = *c->scene;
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

std::optional<SurfaceInteraction> RenderScene::intersect(const Ray& caller_ray, float t_max) const {
    const UnitRay unit = to_unit(caller_ray);
    const Ray& ray = unit.ray;
    t_max *= unit.scale;
    HitCtx ctx{this};
    ctx.scalar = scalar_traversal_;
    float t = kInfinity;
    const auto nentries = static_cast<uint32_t>(instances_.size() + spheres_.size());
    if (use_bvh_) {
        WideHit wh;
        if (!top_.intersect(ray, t_max, &wh, {&RenderScene::top_test, &ctx}, scalar_traversal_)) return std::nullopt;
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

bool RenderScene::occluded(const Ray& caller_ray, float t_max) const {
    const UnitRay unit = to_unit(caller_ray);
    const Ray& ray = unit.ray;
    t_max *= unit.scale;
    if (use_bvh_) {
        HitCtx ctx{this};
        ctx.any = true;
        ctx.scalar = scalar_traversal_;
        return top_.occluded(ray, t_max, {&RenderScene::top_test, &ctx}, scalar_traversal_);
    }
    return intersect(caller_ray, t_max / unit.scale).has_value();
}

uint32_t RenderScene::traversal_cost(const Ray& caller_ray) const {
    if (!use_bvh_) return ntri_ + static_cast<uint32_t>(spheres_.size());
    const UnitRay unit = to_unit(caller_ray);
    // Instances and spheres tested by the top level, plus nodes and triangles inside instances.
    uint32_t cost = 0;
    HitCtx ctx{this};
    ctx.cost = &cost;
    WideHit wh;
    top_.intersect(unit.ray, kInfinity, &wh, {&RenderScene::top_test, &ctx}, true);
    return cost;
}

SurfaceInteraction RenderScene::make_interaction(const HitCtx& h, float t) const {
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
