#include "renderer/lights/area_lights.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

Vec3 textured_emission(const Material& mat, const TextureStore& textures, const Vec2 uv_sets[2]) {
    if (!mat.desc.emissive_texture.present()) return mat.emission;
    return mat.emission * Vec3(textures.eval(mat.desc.emissive_texture, uv_sets, true));
}

namespace {
// Barycentric points of a 7-point rule over a triangle (centroid, and towards each corner and
// each edge midpoint): the average emission of a textured light, for choosing lights.
constexpr float kAvgPoints[7][2] = {{1.0f / 3, 1.0f / 3}, {2.0f / 3, 1.0f / 6}, {1.0f / 6, 2.0f / 3},
                                    {1.0f / 6, 1.0f / 6}, {0.5f, 0.25f},       {0.25f, 0.5f},
                                    {0.25f, 0.25f}};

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
                               const TextureStore& textures, size_t reserve_extra) {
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
            const Material& mat = materials[static_cast<size_t>(mid)];
            Light l = area_light(LightKind::Triangle, mat, in.prim_base + p, static_cast<uint32_t>(out.triangles.size()), area);
            if (mat.desc.emissive_texture.present()) {
                std::array<Vec2, 6> uv{};
                if (!g.vidx.empty() && g.vidx[3 * p] != ~0u)
                    for (int c = 0; c < 3; ++c) {
                        uv[static_cast<size_t>(c)] = g.uvs[g.vidx[3 * p + static_cast<uint32_t>(c)]];
                        uv[static_cast<size_t>(c) + 3] = g.uvs1[g.vidx[3 * p + static_cast<uint32_t>(c)]];
                    }
                Vec3 avg(0.0f);
                for (const auto& b : kAvgPoints) {
                    const float b2 = 1.0f - b[0] - b[1];
                    const Vec2 at[2] = {b[0] * uv[0] + b[1] * uv[1] + b2 * uv[2], b[0] * uv[3] + b[1] * uv[4] + b2 * uv[5]};
                    avg += textured_emission(mat, textures, at);
                }
                l.emission = avg / 7.0f;
                if (!(max_component(l.emission) > 0.0f)) continue;  // black here: nothing to sample
                l.textured = true;
                l.material = mid;
                l.uv = static_cast<uint32_t>(out.uvs.size());
                out.uvs.push_back(uv);
            }
            if (light_of_tri.empty()) light_of_tri.assign(g.size(), -1);
            light_of_tri[p] = static_cast<int32_t>(out.lights.size());
            out.lights.push_back(l);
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
        const Material& mat = materials[static_cast<size_t>(mid)];
        Light l = area_light(LightKind::Sphere, mat, ntri + i, i, area);
        if (mat.desc.emissive_texture.present()) {
            // The texture's average over the sphere: 64 points of a Fibonacci lattice.
            Vec3 avg(0.0f);
            constexpr int kN = 64;
            for (int k = 0; k < kN; ++k) {
                const double z = 1.0 - (2.0 * k + 1.0) / kN, r = std::sqrt(std::max(0.0, 1.0 - z * z));
                const double phi = 2.399963229728653 * k;
                const Vec2 uv = sphere_uv(Vec3d(r * std::cos(phi), r * std::sin(phi), z));
                const Vec2 at[2] = {uv, uv};
                avg += textured_emission(mat, textures, at);
            }
            l.emission = avg / float(kN);
            if (!(max_component(l.emission) > 0.0f)) continue;
            l.textured = true;
            l.material = mid;
        }
        out.sphere_light[i] = static_cast<int32_t>(out.lights.size());
        out.lights.push_back(l);
    }
    return out;
}

}  // namespace ptcr
