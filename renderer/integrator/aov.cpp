#include "renderer/integrator/aov.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "renderer/materials/material.h"
#include "renderer/scene/render_scene.h"

namespace ptcr {

namespace {
constexpr int kMaxSpecularChain = 8;
constexpr int kMaxAlphaSkips = 64;
constexpr uint32_t kAovDimension = 4;  // after the camera's pixel and lens dimensions

// The closest hit that is not skipped as alpha-transparent.
std::optional<SurfaceInteraction> visible_hit(const RenderScene& scene, Ray ray, Sampler& sampler) {
    for (int i = 0; i < kMaxAlphaSkips; ++i) {
        auto si = scene.intersect(ray);
        if (!si) return si;
        const Material& mat = scene.material(si->info.material);
        if (!mat.has_alpha) return si;
        float a = scene.eval_alpha(*si);
        if (a >= 1.0f || sampler.get1d() < a) return si;
        ray = spawn_ray(si->sp, ray.d);
    }
    return std::nullopt;
}

// Barycentric distance of `p` to the nearest edge of triangle `t`, in world units.
float edge_distance(const TriangleVerts& t, const Vec3& p) {
    Vec3 e0 = t.p2 - t.p1, e1 = t.p0 - t.p2, e2 = t.p1 - t.p0;
    Vec3 n = glm::cross(e2, -e1);
    float a2 = glm::length(n);
    if (!(a2 > 0.0f)) return 0.0f;
    // Distance to each edge line = |cross(edge, p - edge start)| / |edge|.
    float d0 = glm::length(glm::cross(e0, p - t.p1)) / std::max(glm::length(e0), 1e-30f);
    float d1 = glm::length(glm::cross(e1, p - t.p2)) / std::max(glm::length(e1), 1e-30f);
    float d2 = glm::length(glm::cross(e2, p - t.p0)) / std::max(glm::length(e2), 1e-30f);
    return std::min({d0, d1, d2});
}
}  // namespace

Vec3 bsdf_albedo(const MaterialPoint& mp) {
    if (mp.unlit) return Vec3(0.0f);
    if (const auto* d = std::get_if<DiffuseBsdf>(&mp.bsdf)) return d->albedo;
    if (const auto* b = std::get_if<PbrBaseBsdf>(&mp.bsdf)) return b->albedo();
    return std::get<PbrBsdf>(mp.bsdf).albedo();
}

Vec3 heat_map(float t) {
    static const Vec3 stops[] = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {1, 1, 1}};
    constexpr int n = 6;
    if (!(t > 0.0f)) return stops[0];
    if (t >= 1.0f) return stops[n - 1];
    float x = t * (n - 1);
    int i = static_cast<int>(x);
    float f = x - static_cast<float>(i);
    return stops[i] * (1.0f - f) + stops[i + 1] * f;
}

AovSample first_surface(const RenderScene& scene, const Ray& camera_ray, Sampler& sampler) {
    AovSample out;
    Ray ray = camera_ray;
    for (int chain = 0; chain <= kMaxSpecularChain; ++chain) {
        auto si = visible_hit(scene, ray, sampler);
        if (!si) return out;
        if (chain == 0) {
            out.hit = true;
            out.depth = si->t * glm::length(camera_ray.d);
            out.position = si->sp.p;
        }
        const Vec3 wo = -glm::normalize(ray.d);
        MaterialPoint mp = scene.eval_material(*si);
        Vec3 ns = glm::dot(mp.ns, wo) < 0.0f ? -mp.ns : mp.ns;
        out.normal = ns;
        out.albedo = bsdf_albedo(mp);
        if (mp.unlit) return out;
        Bsdf bsdf(std::move(mp.bsdf), mp.ns, si->sp.ng, wo, mp.two_sided, mp.coat_ns);
        if (!bsdf.is_specular() || chain == kMaxSpecularChain) return out;
        float uc = sampler.get1d();
        auto bs = bsdf.sample(wo, sampler.get2d(), uc);
        if (!bs || bs->f == Vec3(0.0f)) return out;
        ray = spawn_ray(si->sp, bs->wi);
    }
    return out;
}

Vec3 debug_view_color(const RenderScene& scene, DebugView view, const Ray& ray, Sampler& sampler,
                      float pixel_spread) {
    if (view == DebugView::BvhCost) {
        // 0 .. 256 units of work (nodes + primitives) on a log-like ramp.
        float c = static_cast<float>(scene.traversal_cost(ray));
        return heat_map(std::log2(1.0f + c) / 8.0f);
    }
    if (view == DebugView::Albedo) return first_surface(scene, ray, sampler).albedo;
    auto si = visible_hit(scene, ray, sampler);
    if (!si) return Vec3(0.0f);
    const Vec3 wo = -glm::normalize(ray.d);
    switch (view) {
    case DebugView::ShadingNormal: {
        MaterialPoint mp = scene.eval_material(*si);
        return 0.5f + 0.5f * glm::normalize(mp.ns);
    }
    case DebugView::Uv:
        return {si->uv.x - std::floor(si->uv.x), si->uv.y - std::floor(si->uv.y), 0.0f};
    case DebugView::FrontBack:
        return glm::dot(si->sp.ng, wo) >= 0.0f ? Vec3(0.1f, 0.8f, 0.1f) : Vec3(0.9f, 0.1f, 0.1f);
    case DebugView::Depth: {
        float r = 0.5f * glm::length(scene.bounds().hi - scene.bounds().lo);
        float t = si->t * glm::length(ray.d);
        return Vec3(1.0f / (1.0f + t / std::max(r, 1e-30f)));
    }
    case DebugView::Wireframe: {
        MaterialPoint mp = scene.eval_material(*si);
        Vec3 base = 0.25f + 0.5f * bsdf_albedo(mp);
        if (si->prim >= scene.triangle_count()) return base;
        float t = si->t * glm::length(ray.d);
        float d = edge_distance(scene.triangle(si->prim), si->sp.p);
        return d < 1.0f * pixel_spread * t ? Vec3(1.0f, 0.55f, 0.1f) : base;
    }
    default:
        return Vec3(0.0f);
    }
}

AovImages render_aovs(const RenderScene& scene, const Camera& camera, int spp, uint64_t seed,
                      int threads) {
    AovImages img;
    const int w = camera.width(), h = camera.height();
    img.width = w;
    img.height = h;
    const auto n = static_cast<size_t>(w) * static_cast<size_t>(h);
    img.albedo.assign(3 * n, 0.0f);
    img.normal.assign(3 * n, 0.0f);
    img.position.assign(3 * n, 0.0f);
    img.depth.assign(n, 0.0f);
    img.coverage.assign(n, 0.0f);
    spp = std::max(1, spp);
    const int nt = threads > 0 ? threads : omp_get_num_procs();
#pragma omp parallel for schedule(dynamic, 4) num_threads(nt)
    for (int y = 0; y < h; ++y) {
        Sampler sampler(SamplerKind::Sobol, seed ^ 0xa0f5ULL);
        for (int x = 0; x < w; ++x) {
            const size_t i = static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x);
            Vec3 alb(0.0f), nrm(0.0f), pos(0.0f);
            float depth = 0.0f, hits = 0.0f;
            for (int s = 0; s < spp; ++s) {
                sampler.start(i, static_cast<uint64_t>(s), 0);
                Vec2 u_pix = sampler.get2d();
                Vec2 u_lens = sampler.get2d();
                Ray ray = camera.generate_ray(static_cast<float>(x) + u_pix.x,
                                              static_cast<float>(y) + u_pix.y, u_lens);
                sampler.set_dimension(kAovDimension);
                AovSample a = first_surface(scene, ray, sampler);
                if (!a.hit) continue;
                hits += 1.0f;
                alb += a.albedo;
                nrm += a.normal;
                pos += a.position;
                depth += a.depth;
            }
            const float inv = 1.0f / static_cast<float>(spp);
            for (int c = 0; c < 3; ++c) {
                img.albedo[3 * i + c] = alb[c] * inv;
                img.normal[3 * i + c] = nrm[c] * inv;
                img.position[3 * i + c] = hits > 0 ? pos[c] / hits : 0.0f;
            }
            img.depth[i] = hits > 0 ? depth / hits : 0.0f;
            img.coverage[i] = hits * inv;
        }
    }
    return img;
}

}  // namespace ptcr
