// SceneGeometry::bake: which objects go where, the flat geometry, the mesh instances and the
// top-level BVH (renderer/geometry/scene_geometry.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "engine/mesh_shapes.h"
#include "renderer/geometry/scene_geometry.h"

namespace ptcr {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The warning for the triangles of `mesh` that baking dropped (none: no warning).
void warn_skipped(Diagnostics& diag, const FileLoc& loc, const MeshDesc& mesh, size_t skipped) {
    if (skipped)
        diag.warning(loc, "mesh '" + mesh.name + "': " + std::to_string(skipped) +
                              " triangles with bad indices or non-finite positions skipped");
}

bool finite_transform(const Mat4d& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}
}  // namespace

SceneGeometry SceneGeometry::bake(const SceneDesc& desc, const SceneGeometry* reuse, const FileLoc& loc,
                                  Diagnostics& diag, EffectSet& effects, size_t flatten_triangles,
                                  int32_t keep_instanced, const Vec3d& render_origin) {
    SceneGeometry g;
    // Render space from world space: exact for the identity (the usual case).
    const bool rebased = render_origin != Vec3d(0.0);
    const Mat4d render_from_world = translation_matrix(-render_origin);
    auto to_render = [&](const Mat4d& m) { return rebased ? render_from_world * m : m; };
    // Which objects go where: spheres are analytic, quads and boxes join the flat world-space
    // geometry, meshes become instances of their (cached) geometry unless they are small enough
    // to join the flat geometry too.
    std::vector<FlatPieceKey> flat_key;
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
        const int32_t mat = render_material_index(desc, o.material);
        if (o.shape == ShapeKind::Sphere) {
            SphereShape sh = SphereShape::from_transform(to_render(o.transform));
            if (!(sh.area_jacobian_det > 0.0) || !std::isfinite(sh.area_jacobian_det)) {
                diag.warning(loc, what + ": degenerate sphere transform, skipped");
                continue;
            }
            g.spheres_.push_back(sh);
            g.sphere_info_.push_back(PrimInfo{mat, -1, static_cast<int32_t>(oi)});
        } else if (o.shape == ShapeKind::Quad || o.shape == ShapeKind::Box) {
            flat_key.push_back({o.shape, to_render(o.transform), mat, static_cast<int32_t>(oi), nullptr});
        } else if (o.mesh >= 0 && static_cast<size_t>(o.mesh) < desc.meshes.size()) {
            mesh_objects.push_back(oi);
        } else {
            diag.warning(loc, what + ": mesh index out of range, skipped");
        }
    }
    if (!g.spheres_.empty()) effects.add(Effect::Spheres);

    // Small mesh objects first, while the flat geometry stays within its budget (quads and boxes are
    // a few triangles each and always flat). Ties keep object order, so the choice depends on
    // the document only.
    std::vector<size_t> by_size = mesh_objects;
    auto tris_of = [&](size_t oi) { return desc.meshes[static_cast<size_t>(desc.objects[oi].mesh)].indices.size() / 3; };
    std::stable_sort(by_size.begin(), by_size.end(), [&](size_t a, size_t b) { return tris_of(a) < tris_of(b); });
    size_t flat_tris = 0;
    std::vector<bool> flat(desc.objects.size(), false);
    for (size_t oi : by_size) {
        if (static_cast<int64_t>(oi) == keep_instanced) continue;
        const size_t n = tris_of(oi);
        if (n > kFlattenObjectTriangles || flat_tris + n > flatten_triangles) break;
        flat_tris += n;
        flat[oi] = true;
    }
    std::vector<size_t> instanced;
    for (size_t oi : mesh_objects) {
        if (!flat[oi]) {
            instanced.push_back(oi);
            continue;
        }
        const ObjectDesc& o = desc.objects[oi];
        flat_key.push_back({o.shape, to_render(o.transform), render_material_index(desc, o.material), static_cast<int32_t>(oi),
                              desc.meshes.shared(static_cast<size_t>(o.mesh))});
    }
    // In object order, whatever the sizes (the flat geometry's triangle order).
    std::stable_sort(flat_key.begin(), flat_key.end(),
                     [](const FlatPieceKey& a, const FlatPieceKey& b) { return a.object < b.object; });
    if (!flat_key.empty()) g.bake_flat(flat_key, reuse, loc, diag);
    g.bake_instances(desc, instanced, reuse, loc, diag, render_origin);
    for (Instance& in : g.instances_) {
        in.prim_base = g.ntri_;
        g.instance_prim_base_.push_back(g.ntri_);
        g.ntri_ += in.geom->size();
        if (in.geom->has_normals) effects.add(Effect::ShadingNormals);
    }
    g.build_top_level();
    return g;
}

// The flat geometry: instance 0, reused when every quad, box and flat mesh object is as before.
void SceneGeometry::bake_flat(const std::vector<FlatPieceKey>& flat_key, const SceneGeometry* reuse,
                              const FileLoc& loc, Diagnostics& diag) {
    std::shared_ptr<const MeshGeometry> geom;
    if (reuse && !reuse->instances_.empty() && reuse->instances_[0].geom->source == nullptr &&
        reuse->instances_[0].geom->flat_key == flat_key) {
        geom = reuse->instances_[0].geom;
    } else {
        auto g = std::make_shared<MeshGeometry>();
        const MeshDesc quad = make_quad_mesh();
        const MeshDesc box = make_box_mesh();
        for (const FlatPieceKey& k : flat_key) {
            const MeshDesc& m = k.mesh ? *k.mesh : k.shape == ShapeKind::Quad ? quad : box;
            const size_t skipped = g->skipped;
            append_world_mesh(*g, m, k.transform, k.material, k.object);
            if (k.mesh) warn_skipped(diag, loc, *k.mesh, g->skipped - skipped);
        }
        g->flat_key = flat_key;
        g->build_bvh();
        bvh_build_seconds_ += g->build_seconds;
        geom = std::move(g);
    }
    Instance in;
    in.geom = geom;
    in.world_bounds = geom->bounds;
    if (geom->size() > 0) instances_.push_back(std::move(in));
}

// Mesh instances. A geometry is built once per mesh and reused from `reuse` when the mesh is the
// same object (CowList identity: edited meshes are copies).
void SceneGeometry::bake_instances(const SceneDesc& desc, const std::vector<size_t>& mesh_objects,
                                   const SceneGeometry* reuse, const FileLoc& loc, Diagnostics& diag,
                                   const Vec3d& render_origin) {
    const Mat4d render_from_world = translation_matrix(-render_origin);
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
            if (refit) ++geometries_refit_;
            bvh_build_seconds_ += g->build_seconds;
            warn_skipped(diag, loc, *mesh, g->skipped);
            it = cache.emplace(mesh.get(), std::move(g)).first;
            built_now[mesh.get()] = true;
            ++geometries_built_;
        } else if (!built_now.count(mesh.get())) {
            built_now[mesh.get()] = false;
            ++geometries_reused_;
        }
        if (it->second->size() == 0) continue;
        Instance in;
        in.geom = it->second;
        in.material = render_material_index(desc, o.material);
        in.object = static_cast<int32_t>(oi);
        {
            Mat4d m = render_origin != Vec3d(0.0) ? render_from_world * o.transform : o.transform;
            if (in.geom->local_origin != Vec3d(0.0)) m = m * translation_matrix(in.geom->local_origin);
            in.set_transform(m);
        }
        const Aabb& lb = in.geom->bounds;
        for (int c = 0; c < 8; ++c) {
            Vec3 corner((c & 1) ? lb.hi.x : lb.lo.x, (c & 2) ? lb.hi.y : lb.lo.y, (c & 4) ? lb.hi.z : lb.lo.z);
            Vec3 w = in.to_world.point(corner);
            Vec3 e = in.to_world.point_error(corner, Vec3(0.0f));
            in.world_bounds.grow(w - e);
            in.world_bounds.grow(w + e);
        }
        instances_.push_back(std::move(in));
    }
}

// The top level over instances, then spheres.
void SceneGeometry::build_top_level() {
    std::vector<Aabb> boxes;
    boxes.reserve(instances_.size() + spheres_.size());
    for (const Instance& in : instances_) boxes.push_back(in.world_bounds);
    for (const SphereShape& sh : spheres_) boxes.push_back(sh.bounds());
    for (const Aabb& b : boxes) bounds_.grow(b);
    auto t0 = Clock::now();
    top_.build(boxes, nullptr, 0);
    bvh_build_seconds_ += since(t0);
}

void SceneGeometry::assign_lights(std::vector<std::vector<int32_t>> light_of_tri, std::vector<int32_t> sphere_light) {
    for (size_t i = 0; i < instances_.size() && i < light_of_tri.size(); ++i)
        instances_[i].light_of_tri = std::move(light_of_tri[i]);
    for (size_t i = 0; i < sphere_info_.size() && i < sphere_light.size(); ++i) sphere_info_[i].light = sphere_light[i];
}

}  // namespace ptcr
