#include "renderer/render_scene.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "engine/mesh_shapes.h"
#include "renderer/triangle.h"

namespace ptcr {


std::shared_ptr<const RenderScene> RenderScene::bake(const SceneDesc& desc, const BakeOptions& opt,
                                                     Diagnostics& diag) {
    auto scene = std::make_shared<RenderScene>();
    RenderScene& s = *scene;
    const FileLoc loc{desc.name, 0};

    // Textures first: materials refer to them.
    s.textures_ = TextureStore(desc.images, desc.textures, diag);
    // Materials: index 0 is the default grey; scene materials follow.
    s.materials_.push_back(Material{});
    for (const MaterialDesc& m : desc.materials) s.materials_.push_back(bake_material(m, s.textures_.size(), loc, diag, s.effects_));
    s.media_ = bake_media(desc, s.materials_, loc, diag, s.effects_);
    auto material_index = [&](MaterialId id) -> int32_t {
        return (id >= 0 && static_cast<size_t>(id) < desc.materials.size()) ? id + 1 : 0;
    };

    const MeshDesc quad = make_quad_mesh();
    const MeshDesc box = make_box_mesh();
    std::vector<PrimInfo> sphere_info;

    {
        // Reserve the world-space arrays once: large meshes would otherwise be copied on growth.
        size_t tris = 0, verts = 0;
        for (const ObjectDesc& o : desc.objects)
            if (o.shape == ShapeKind::Mesh && o.mesh >= 0 && static_cast<size_t>(o.mesh) < desc.meshes.size()) {
                tris += desc.meshes[static_cast<size_t>(o.mesh)].indices.size() / 3;
                verts += desc.meshes[static_cast<size_t>(o.mesh)].positions.size();
            }
        s.tris_.reserve(tris + 64);
        s.info_.reserve(tris + 64);
        s.shading_normals_.reserve(verts);
        s.shading_uvs_.reserve(verts);
        s.shading_uvs1_.reserve(verts);
        s.shading_tangents_.reserve(verts);
        s.shading_colors_.reserve(verts);
    }
    for (size_t oi = 0; oi < desc.objects.size(); ++oi) {
        const ObjectDesc& o = desc.objects[oi];
        if (!o.visible) continue;
        const std::string what = "object '" + o.name + "'";
        bool finite = true;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) finite = finite && std::isfinite(o.transform[c][r]);
        if (!finite) {
            diag.warning(loc, what + ": non-finite transform, skipped");
            continue;
        }
        if (o.material >= 0 && static_cast<size_t>(o.material) >= desc.materials.size())
            diag.warning(loc, what + ": material index out of range, using the default material");
        PrimInfo info;
        info.material = material_index(o.material);
        info.object = static_cast<int32_t>(oi);

        if (o.shape == ShapeKind::Sphere) {
            SphereShape sh = SphereShape::from_transform(o.transform);
            if (!(sh.area_jacobian_det > 0.0) || !std::isfinite(sh.area_jacobian_det)) {
                diag.warning(loc, what + ": degenerate sphere transform, skipped");
                continue;
            }
            s.spheres_.push_back(sh);
            sphere_info.push_back(info);
            continue;
        }
        const MeshDesc* mesh = nullptr;
        if (o.shape == ShapeKind::Quad) mesh = &quad;
        else if (o.shape == ShapeKind::Box) mesh = &box;
        else if (o.mesh >= 0 && static_cast<size_t>(o.mesh) < desc.meshes.size()) mesh = &desc.meshes[o.mesh];
        if (!mesh) {
            diag.warning(loc, what + ": mesh index out of range, skipped");
            continue;
        }
        const Mat4d& m = o.transform;
        const Mat3d nm = glm::transpose(glm::inverse(Mat3d(m)));
        const bool flips = glm::determinant(Mat3d(m)) < 0.0;
        const bool has_n = mesh->normals.size() == mesh->positions.size();
        const bool has_uv = mesh->uvs.size() == mesh->positions.size();
        const bool has_uv1 = mesh->uvs1.size() == mesh->positions.size();
        const bool has_t = mesh->tangents.size() == mesh->positions.size();
        const bool has_c = mesh->colors.size() == mesh->positions.size();
        const bool has_attr = has_n || has_uv || has_uv1 || has_t || has_c;
        if (has_n) s.effects_.add(Effect::ShadingNormals);
        std::vector<Vec3> world(mesh->positions.size());
        for (size_t i = 0; i < world.size(); ++i) world[i] = Vec3(transform_point(m, Vec3d(mesh->positions[i])));
        auto base = static_cast<uint32_t>(s.shading_normals_.size());
        if (has_attr) {
            const Mat3d lin(m);
            const double handed = flips ? -1.0 : 1.0;
            for (size_t i = 0; i < world.size(); ++i) {
                Vec3 n = has_n ? Vec3(glm::normalize(nm * Vec3d(mesh->normals[i]))) : Vec3(0.0f);
                if (!is_finite(n)) n = Vec3(0.0f);
                s.shading_normals_.push_back(n);
                Vec2 uv = has_uv ? mesh->uvs[i] : Vec2(0.0f);
                Vec2 uv1 = has_uv1 ? mesh->uvs1[i] : Vec2(0.0f);
                s.shading_uvs_.push_back(std::isfinite(uv.x) && std::isfinite(uv.y) ? uv : Vec2(0.0f));
                s.shading_uvs1_.push_back(std::isfinite(uv1.x) && std::isfinite(uv1.y) ? uv1 : Vec2(0.0f));
                Vec4 t(0.0f);
                if (has_t) {
                    Vec3d tw = lin * Vec3d(Vec3(mesh->tangents[i]));
                    double len = glm::length(tw);
                    if (len > 0.0 && std::isfinite(len))
                        t = Vec4(Vec3(tw / len), static_cast<float>((mesh->tangents[i].w < 0 ? -1.0 : 1.0) * handed));
                }
                s.shading_tangents_.push_back(t);
                Vec4 c = has_c ? mesh->colors[i] : Vec4(1.0f);
                if (!std::isfinite(c.x + c.y + c.z + c.w)) c = Vec4(1.0f);
                s.shading_colors_.push_back(glm::clamp(c, Vec4(0.0f), Vec4(1.0f)));
            }
        }
        size_t bad = 0;
        for (size_t t = 0; t + 2 < mesh->indices.size(); t += 3) {
            uint32_t i0 = mesh->indices[t], i1 = mesh->indices[t + 1], i2 = mesh->indices[t + 2];
            if (i0 >= world.size() || i1 >= world.size() || i2 >= world.size()) { ++bad; continue; }
            if (flips) std::swap(i1, i2);  // keep the authored facing under mirror transforms
            TriangleVerts tv{world[i0], world[i1], world[i2]};
            if (!is_finite(tv.p0) || !is_finite(tv.p1) || !is_finite(tv.p2)) { ++bad; continue; }
            if (has_n) {
                // The authored normals define the outside: wind the triangle to agree with them
                // so the geometric normal (used for one-sided emission) faces the same way.
                Vec3 fn = glm::cross(tv.p1 - tv.p0, tv.p2 - tv.p0);
                Vec3 an = s.shading_normals_[base + i0] + s.shading_normals_[base + i1] +
                          s.shading_normals_[base + i2];
                if (glm::dot(fn, an) < 0.0f) { std::swap(i1, i2); std::swap(tv.p1, tv.p2); }
            }
            PrimInfo ti = info;
            if (has_attr) {
                ti.v[0] = base + i0; ti.v[1] = base + i1; ti.v[2] = base + i2;
            }
            s.tris_.push_back(tv);
            s.info_.push_back(ti);
        }
        if (bad) diag.warning(loc, what + ": " + std::to_string(bad) + " triangles with bad indices or non-finite positions skipped");
    }
    s.info_.insert(s.info_.end(), sphere_info.begin(), sphere_info.end());
    if (!s.spheres_.empty()) s.effects_.add(Effect::Spheres);

    // Lights: every primitive with an emissive material.
    const auto ntri = static_cast<uint32_t>(s.tris_.size());
    for (uint32_t p = 0; p < s.info_.size(); ++p) {
        const Material& mat = s.materials_[static_cast<size_t>(s.info_[p].material)];
        // Textured emitters are found by BSDF sampling only (their radiance varies over the
        // surface, which light sampling by constant power would get wrong).
        if (!mat.is_emissive() || mat.desc.emissive_texture.present() || mat.desc.unlit) continue;
        Light l;
        l.prim = p;
        l.emission = mat.emission;
        l.two_sided = mat.two_sided_emission;
        l.cosine = mat.desc.cosine_emission;
        if (p < ntri) {
            const TriangleVerts& t = s.tris_[p];
            l.kind = LightKind::Triangle;
            l.index = p;
            l.area = 0.5 * glm::length(glm::cross(Vec3d(t.p1) - Vec3d(t.p0), Vec3d(t.p2) - Vec3d(t.p0)));
        } else {
            l.kind = LightKind::Sphere;
            l.index = p - ntri;
            l.area = s.spheres_[l.index].surface_area();
        }
        if (!(l.area > 0.0)) continue;
        s.info_[p].light = static_cast<int32_t>(s.lights_.size());
        s.lights_.push_back(l);
    }
    if (!s.lights_.empty()) s.effects_.add(Effect::EmissiveGeometry);

    // One BVH over triangles, then spheres.
    std::vector<Aabb> bounds;
    bounds.reserve(s.info_.size());
    for (const TriangleVerts& t : s.tris_) {
        Aabb b;
        b.grow(t.p0); b.grow(t.p1); b.grow(t.p2);
        bounds.push_back(b);
    }
    for (const SphereShape& sh : s.spheres_) bounds.push_back(sh.bounds());
    for (const Aabb& b : bounds) s.bounds_.grow(b);
    auto t0 = std::chrono::steady_clock::now();
    s.bvh_.build(bounds);
    static_assert(sizeof(TriangleVerts) == 3 * sizeof(Vec3));
    s.wide_.build(s.bvh_, s.tris_.empty() ? nullptr : &s.tris_[0].p0, static_cast<uint32_t>(s.tris_.size()));
    s.scalar_traversal_ = opt.scalar_traversal;
    s.bvh_build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.use_bvh_ = opt.use_bvh;

    // Background, sun and punctual lights join the area lights (renderer/scene_lighting.h).
    s.lighting_ = bake_lighting(desc, opt.background_override, s.bounds_, s.lights_, s.effects_, diag);
    // The light tree pays off with many lights but takes seconds to build for hundreds of
    // thousands of emissive triangles (a glowing scanned mesh): an interactive re-bake would
    // stall, so such scenes choose by power (measured: docs/lights.md).
    constexpr size_t kMaxTreeLights = 65536;
    const LightSelection selection =
        s.lights_.size() > kMaxTreeLights ? LightSelection::Power : opt.light_selection;
    s.light_sampler_.build(s, selection);
    return scene;
}

float RenderScene::intersect_prim(uint32_t prim, const Ray& ray, float t_max, PrimHit* hit) const {
    const auto ntri = static_cast<uint32_t>(tris_.size());
    if (prim < ntri) {
        if (prim == ray.skip_prim || prim == ray.skip_prim_end) return kInfinity;
        const TriangleVerts& t = tris_[prim];
        auto h = intersect_triangle(ray, t_max, t.p0, t.p1, t.p2, ray.skip_prim == kNoPrim);
        if (!h) return kInfinity;
        if (hit) *hit = PrimHit{h->t, prim, h->b1, h->b2, Vec3d(0.0)};
        return h->t;
    }
    auto h = intersect_sphere(spheres_[prim - ntri], ray, t_max);
    if (!h) return kInfinity;
    if (hit) *hit = PrimHit{h->t, prim, 0.0f, 0.0f, h->p_object};
    return h->t;
}

namespace {
struct SphereHitCtx {
    const RenderScene* scene;
    Vec3d p_object;  // of the last (hence closest) sphere hit recorded
};
}  // namespace

float RenderScene::sphere_test(void* ctx, uint32_t prim, const Ray& ray, float t_max) {
    auto* c = static_cast<SphereHitCtx*>(ctx);
    const RenderScene& s = *c->scene;
    auto h = intersect_sphere(s.spheres_[prim - static_cast<uint32_t>(s.tris_.size())], ray, t_max);
    if (!h) return kInfinity;
    c->p_object = h->p_object;
    return h->t;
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
    const float scale = unit.scale;
    t_max *= scale;
    PrimHit best{kInfinity, 0, 0, 0, Vec3d(0.0)};
    bool found = false;
    auto test = [&](uint32_t prim, float tm) {
        PrimHit h;
        float t = intersect_prim(prim, ray, tm, &h);
        if (t < tm) { best = h; found = true; }
        return t;
    };
    if (use_bvh_) {
        SphereHitCtx ctx{this, Vec3d(0.0)};
        WideHit wh;
        if (!wide_.intersect(ray, t_max, &wh, {&RenderScene::sphere_test, &ctx}, scalar_traversal_))
            return std::nullopt;
        best = PrimHit{wh.t, wh.prim, wh.b1, wh.b2, ctx.p_object};
        found = true;
    } else {
        for (uint32_t p = 0; p < info_.size(); ++p) {
            float t = test(p, t_max);
            if (t < t_max) t_max = t;
        }
    }
    if (!found) return std::nullopt;
    SurfaceInteraction si = make_interaction(best, ray);
    si.t = best.t / scale;
    return si;
}

bool RenderScene::occluded(const Ray& caller_ray, float t_max) const {
    const UnitRay unit = to_unit(caller_ray);
    const Ray& ray = unit.ray;
    const float scale = unit.scale;
    t_max *= scale;
    auto test = [&](uint32_t prim, float tm) { return intersect_prim(prim, ray, tm, nullptr) < tm; };
    if (use_bvh_) {
        SphereHitCtx ctx{this, Vec3d(0.0)};
        return wide_.occluded(ray, t_max, {&RenderScene::sphere_test, &ctx}, scalar_traversal_);
    }
    for (uint32_t p = 0; p < info_.size(); ++p)
        if (test(p, t_max)) return true;
    return false;
}

uint32_t RenderScene::traversal_cost(const Ray& caller_ray) const {
    const UnitRay unit = to_unit(caller_ray);
    uint32_t nodes = 0, prims = 0;
    auto test = [&](uint32_t prim, float tm) {
        ++prims;
        return intersect_prim(prim, unit.ray, tm, nullptr);
    };
    if (use_bvh_) {
        bvh_.traverse(unit.ray, kInfinity, test, &nodes);
    } else {
        float t_max = kInfinity;
        for (uint32_t p = 0; p < info_.size(); ++p) t_max = std::fmin(t_max, test(p, t_max));
    }
    return nodes + prims;
}

SurfaceInteraction RenderScene::make_interaction(const PrimHit& h, const Ray& ray) const {
    SurfaceInteraction si;
    si.t = h.t;
    si.prim = h.prim;
    si.info = &info_[h.prim];
    const auto ntri = static_cast<uint32_t>(tris_.size());
    if (h.prim < ntri) {
        const TriangleVerts& t = tris_[h.prim];
        TriangleHit th{h.t, 1.0f - h.b1 - h.b2, h.b1, h.b2};
        si.sp = triangle_point(th, t.p0, t.p1, t.p2);
        si.sp.planar_prim = h.prim;
        si.ns = si.sp.ng;
        const PrimInfo& pi = *si.info;
        if (pi.v[0] != ~0u) {
            Vec3 n = th.b0 * shading_normals_[pi.v[0]] + th.b1 * shading_normals_[pi.v[1]] +
                     th.b2 * shading_normals_[pi.v[2]];
            float len = glm::length(n);
            if (len > 0.0f && std::isfinite(len)) {
                si.ns = n / len;
            }
            si.uv = th.b0 * shading_uvs_[pi.v[0]] + th.b1 * shading_uvs_[pi.v[1]] + th.b2 * shading_uvs_[pi.v[2]];
            si.uv1 = th.b0 * shading_uvs1_[pi.v[0]] + th.b1 * shading_uvs1_[pi.v[1]] + th.b2 * shading_uvs1_[pi.v[2]];
            si.color = th.b0 * shading_colors_[pi.v[0]] + th.b1 * shading_colors_[pi.v[1]] + th.b2 * shading_colors_[pi.v[2]];
            Vec4 t0 = shading_tangents_[pi.v[0]], t1 = shading_tangents_[pi.v[1]], t2 = shading_tangents_[pi.v[2]];
            if (t0.w != 0.0f && t1.w != 0.0f && t2.w != 0.0f) {
                Vec3 tv = th.b0 * Vec3(t0) + th.b1 * Vec3(t1) + th.b2 * Vec3(t2);
                si.tangent = Vec4(tv, t0.w);
            } else {
                // No authored tangents: dp/du of the triangle from its UVs.
                Vec2 uv0 = shading_uvs_[pi.v[0]], uv1 = shading_uvs_[pi.v[1]], uv2 = shading_uvs_[pi.v[2]];
                Vec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
                float det = d1.x * d2.y - d1.y * d2.x;
                if (std::fabs(det) > 1e-20f) {
                    Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
                    Vec3 dpdu = (d2.y * e1 - d1.y * e2) / det;
                    Vec3 dpdv = (d1.x * e2 - d2.x * e1) / det;
                    // glTF's bitangent points along -v (UV origin top-left).
                    float w = glm::dot(glm::cross(si.ns, dpdu), -dpdv) < 0.0f ? -1.0f : 1.0f;
                    if (is_finite(dpdu)) si.tangent = Vec4(dpdu, w);
                }
            }
        } else {
            si.uv = {h.b1, h.b2};
        }
    } else {
        const SphereShape& sh = spheres_[h.prim - ntri];
        si.sp = sphere_point(sh, h.p_object);
        si.ns = si.sp.ng;
        si.uv = sphere_uv(h.p_object);
    }
    (void)ray;
    return si;
}

}  // namespace ptcr

