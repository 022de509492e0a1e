#include "renderer/lights/area_lights.h"

#include <algorithm>

namespace ptcr {

namespace {
Light area_light(LightKind kind, const Material& mat, uint32_t prim, uint32_t index, double area) {
    Light l;
    l.kind = kind;
    l.prim = prim;
    l.index = index;
    l.emission = mat.emission;
    l.two_sided = mat.two_sided_emission;
    l.cosine = mat.desc.cosine_emission;
    l.area = area;
    return l;
}
}  // namespace

AreaLights collect_area_lights(const SceneGeometry& geom, const std::vector<Material>& materials,
                               size_t reserve_extra) {
    AreaLights out;
    auto is_light = [&](int32_t mid) { return materials[static_cast<size_t>(mid)].sampled_as_light(); };
    const std::vector<Instance>& instances = geom.instances();
    // Reserve first: a glowing scanned mesh has hundreds of thousands of emissive triangles, and
    // growing the arrays would dominate an interactive re-bake.
    {
        size_t n = 0;
        for (const Instance& in : instances)
            if (!in.geom->tri_material.empty() || is_light(in.material)) n += in.geom->size();
        n = std::min(n, size_t(1) << 26);
        out.lights.reserve(n + geom.sphere_count() + reserve_extra);
        out.triangles.reserve(n);
    }
    out.light_of_tri.resize(instances.size());
    for (size_t ii = 0; ii < instances.size(); ++ii) {
        const Instance& in = instances[ii];
        const MeshGeometry& g = *in.geom;
        const bool per_tri = !g.tri_material.empty();
        std::vector<int32_t>& light_of_tri = out.light_of_tri[ii];
        for (uint32_t p = 0; p < g.size(); ++p) {
            const int32_t mid = per_tri ? g.tri_material[p] : in.material;
            if (!is_light(mid)) {
                if (!per_tri) break;
                continue;
            }
            const TriangleVerts t = in.world_triangle(p);
            const double area =
                0.5 * glm::length(glm::cross(Vec3d(t.p1) - Vec3d(t.p0), Vec3d(t.p2) - Vec3d(t.p0)));
            if (!(area > 0.0)) continue;
            if (light_of_tri.empty()) light_of_tri.assign(g.size(), -1);
            light_of_tri[p] = static_cast<int32_t>(out.lights.size());
            out.lights.push_back(area_light(LightKind::Triangle, materials[static_cast<size_t>(mid)],
                                            in.prim_base + p, static_cast<uint32_t>(out.triangles.size()), area));
            out.triangles.push_back(t);
        }
    }
    const auto ntri = static_cast<uint32_t>(geom.triangle_count());
    out.sphere_light.assign(geom.sphere_count(), -1);
    for (uint32_t i = 0; i < geom.sphere_count(); ++i) {
        const int32_t mid = geom.sphere_info()[i].material;
        if (!is_light(mid)) continue;
        const double area = geom.sphere(i).surface_area();
        if (!(area > 0.0)) continue;
        out.sphere_light[i] = static_cast<int32_t>(out.lights.size());
        out.lights.push_back(area_light(LightKind::Sphere, materials[static_cast<size_t>(mid)], ntri + i, i, area));
    }
    return out;
}

}  // namespace ptcr
