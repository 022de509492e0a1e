#include "renderer/integrator/integrator.h"

#include "renderer/integrator/aov.h"


#include "renderer/lights/lights.h"
#include "renderer/materials/material.h"
#include "renderer/media/medium.h"
#include "renderer/media/phase.h"
#include "renderer/scene/render_scene.h"

namespace ptcr {

namespace {
// Sampler dimensions per path vertex: 0 light choice, 1-2 light point, 3 lobe choice, 4-5
// direction, 6 Russian roulette, 7 alpha; with media also 8 channel and 9 free-flight distance.
constexpr uint32_t kDimAlpha = 7, kDimMedium = 8;
constexpr int kMaxPassThrough = 256;  // alpha-transparent surfaces crossed without a bounce

// Visibility along a shadow segment over t in (0, t_max): 1 when clear, 0 when blocked, and
// the product of (1 - alpha) over alpha-blended surfaces in between.
float shadow_transmittance(const RenderScene& scene, Ray ray, float t_max) {
    if (!scene.effects().has(Effect::Alpha)) return scene.occluded(ray, t_max) ? 0.0f : 1.0f;
    float tr = 1.0f;
    for (int i = 0; i < kMaxPassThrough; ++i) {
        auto si = scene.intersect(ray, t_max);
        if (!si) return tr;
        float a = scene.eval_alpha(*si);
        if (a >= 1.0f) return 0.0f;
        tr *= 1.0f - a;
        if (tr <= 0.0f) return 0.0f;
        // Continue from the hit towards the same end point.
        Vec3 end = ray.o + ray.d * t_max;
        Vec3 o = offset_ray_origin(si->sp, ray.d);
        ray = {o, end - o, si->sp.planar_prim, ray.skip_prim_end};
        t_max = 1.0f;
    }
    return 0.0f;
}

// The same along a shadow segment (t in (0, 1)) that starts in the media `stack`: the
// transmittance of each medium it crosses times alpha coverage; index-matched medium
// boundaries are crossed (changing the medium), any other surface blocks it.
Vec3 shadow_transmittance_media(const RenderScene& scene, Ray ray, MediumStack stack) {
    if (!scene.effects().has(Effect::Alpha) && !scene.has_index_matched()) {
        if (scene.occluded(ray, 1.0f)) return Vec3(0.0f);
        const int32_t m = stack.current();
        return m >= 0 ? scene.medium(m).transmittance(glm::length(ray.d)) : Vec3(1.0f);
    }
    Vec3 tr(1.0f);
    const Vec3 end = ray.o + ray.d;
    for (int i = 0; i < kMaxPassThrough; ++i) {
        auto si = scene.intersect(ray, 1.0f);
        if (const int32_t m = stack.current(); m >= 0)
            tr *= scene.medium(m).transmittance((si ? si->t : 1.0f) * glm::length(ray.d));
        if (!si) return tr;
        const Material& mat = scene.material(si->info.material);
        if (mat.index_matched) {
            stack.cross(si->info.material, mat.interior_medium, glm::dot(ray.d, si->sp.ng) < 0.0f);
        } else {
            if (!mat.has_alpha) return Vec3(0.0f);
            const float a = scene.eval_alpha(*si);
            if (a >= 1.0f) return Vec3(0.0f);
            tr *= 1.0f - a;
        }
        if (!(max_component(tr) > 0.0f)) return Vec3(0.0f);
        // Continue from the hit towards the same end point.
        Vec3 o = offset_ray_origin(si->sp, ray.d);
        ray = {o, end - o, si->sp.planar_prim, ray.skip_prim_end};
    }
    return Vec3(0.0f);
}

// Next-event estimation from a scattering point `ref` inside `med` (travel direction `dir`):
// one light sample, weighted against phase-function sampling by the power heuristic; the
// shadow segment is attenuated by the medium's transmittance.
Vec3 medium_direct(const RenderScene& scene, const SurfacePoint& ref, const Vec3& dir,
                   const HomogeneousMedium& med, const MediumStack& stack, float u_choose,
                   Vec2 u_light, LightStrategy strategy, TraceCounters& counters) {
    auto ls = sample_light(scene, ref, u_choose, u_light);
    if (!ls || ls->le == Vec3(0.0f)) return Vec3(0.0f);
    const float ph = hg_phase(med.g, glm::dot(dir, ls->wi));
    if (!(ph > 0.0f)) return Vec3(0.0f);
    const float w = light_sample_weight(strategy, ls->pdf, ph, ls->delta);
    if (!(w > 0.0f)) return Vec3(0.0f);
    ++counters.rays;
    const Vec3 tr = shadow_transmittance_media(scene, spawn_ray_to(ref, ls->point), stack);
    if (!(max_component(tr) > 0.0f)) return Vec3(0.0f);
    return ls->le * tr * (ph * w / ls->pdf);
}

// The state of one path between its vertices.
struct PathState {
    Vec3 L{0.0f}, beta{1.0f};
    Ray ray;
    bool specular_bounce = false;
    float prev_pdf = 0.0f;   // solid-angle pdf of the direction that produced `ray` (BSDF or phase)
    float eta_scale = 1.0f;  // radiance scaling by refraction, undone for Russian roulette
    Vec3 prev_p{0.0f};
    MediumStack media;       // the closed objects the path is inside
    int depth = 0;           // scattering events so far: surface bounces and scatterings in media
    int pass_through = 0;
    int only_bounce = -1;    // the Bounce debug view keeps only light that scattered this often
    float clamp_direct = kInfinity, clamp_indirect = kInfinity;  // IntegratorSettings' clamps

    PathState(const Ray& camera_ray, const MediumStack& camera_media, int only, const IntegratorSettings& s)
        : ray(camera_ray), media(camera_media), only_bounce(only),
          clamp_direct(s.clamp_direct > 0.0f ? s.clamp_direct : kInfinity),
          clamp_indirect(s.clamp_indirect > 0.0f ? s.clamp_indirect : kInfinity) {}
    void add(const Vec3& c, int bounces) {
        if (only_bounce >= 0 && bounces != only_bounce) return;
        const float limit = bounces <= 0 ? kInfinity : bounces == 1 ? clamp_direct : clamp_indirect;
        const float m = max_component(c);
        L += m > limit ? c * (limit / m) : c;
    }
    // Russian roulette once the path has `min_depth` scattering events (on throughput without
    // the eta scale, so paths inside glass are not killed for carrying compressed radiance),
    // surviving with probability sqrt(throughput). False: stop.
    bool roulette(Sampler& sampler, int min_depth) {
        const float m = max_component(beta * eta_scale);
        if (min_depth >= 0 && depth >= min_depth && m < 1.0f) {
            const float survive = std::sqrt(std::fmax(0.0f, m));
            if (sampler.get1d() >= survive) return false;
            beta /= survive;
        }
        return max_component(beta) > 0.0f;
    }
};

// The denoiser's guide at a surface vertex of a camera path: the first hit gives depth and
// position, each vertex until the first non-specular one overwrites albedo and normal (so a
// mirror shows what it reflects, as first_surface does for the AOV images).
void record_guide(AovSample& g, const SurfaceInteraction& si, const MaterialPoint& mp, const Vec3& wo,
                  const Ray& camera_ray) {
    if (!g.hit) {
        g.hit = true;
        g.position = si.sp.p;
        g.depth = glm::length(si.sp.p - camera_ray.o);
    }
    g.normal = glm::dot(mp.ns, wo) < 0.0f ? -mp.ns : mp.ns;
    g.albedo = bsdf_albedo(mp);
}

// What a vertex in a medium leaves the path loop to do.
enum class Step { Stop, Next, Surface };

// With media, before the surface: the free flight through the medium the ray travels in (a
// scattering event there is the vertex: light sampling, then phase sampling), or an
// index-matched boundary crossed without a bounce. Surface: go on with the surface hit.
Step medium_vertex(const RenderScene& scene, const IntegratorSettings& settings, PathState& p,
                   const std::optional<SurfaceInteraction>& si, Sampler& sampler, uint32_t dim0, bool have_lights,
                   TraceCounters& counters) {
    if (const int32_t mid = p.media.current(); mid >= 0) {
        const HomogeneousMedium& med = scene.medium(mid);
        const float dlen = glm::length(p.ray.d);
        const Vec3 dir = p.ray.d / dlen;
        sampler.set_dimension(dim0 + kDimMedium);
        const float u_channel = sampler.get1d();
        const MediumSample ms = med.sample(si ? si->t * dlen : kInfinity, p.beta, u_channel, sampler.get1d());
        p.beta *= ms.weight;
        sampler.set_dimension(dim0);
        if (ms.scattered) {
            if (p.depth >= settings.max_bounces || !(max_component(p.beta) > 0.0f)) return Step::Stop;
            SurfacePoint ref;
            ref.p = p.ray.o + dir * ms.t;
            float u_choose = sampler.get1d();
            Vec2 u_light = sampler.get2d();
            if (have_lights)
                p.add(p.beta * medium_direct(scene, ref, dir, med, p.media, u_choose, u_light, settings.light_strategy,
                                             counters),
                      p.depth + 1);
            sampler.get1d();  // the lobe choice of a surface vertex: unused here
            // Phase sampling is exact, so the weight phase / pdf is 1.
            const Vec3 wi = sample_hg(med.g, dir, sampler.get2d());
            p.prev_pdf = hg_phase(med.g, glm::dot(dir, wi));
            p.specular_bounce = false;
            p.prev_p = ref.p;
            p.ray = Ray{ref.p, wi};
            if (!p.roulette(sampler, settings.roulette_depth)) return Step::Stop;
            ++p.depth;
            return Step::Next;
        }
        if (!(max_component(p.beta) > 0.0f)) return Step::Stop;
    }
    // An index-matched medium boundary: crossed without a bounce, like alpha.
    if (si && p.pass_through < kMaxPassThrough) {
        const Material& bm = scene.material(si->info.material);
        if (bm.index_matched) {
            p.media.cross(si->info.material, bm.interior_medium, glm::dot(p.ray.d, si->sp.ng) < 0.0f);
            p.ray = spawn_ray(si->sp, p.ray.d);
            ++p.pass_through;
            return Step::Next;
        }
    }
    return Step::Surface;
}

// Emission found by BSDF or phase sampling (`emission`: the material's, textures applied),
// weighted against light sampling when the emitter is a sampled light.
void surface_emission(const RenderScene& scene, LightStrategy strategy, PathState& p, const SurfaceInteraction& si,
                      const Material& mat, const Vec3& emission, const Vec3& wo) {
    Vec3 le = emission_toward(emission, mat.two_sided_emission, mat.desc.cosine_emission, si.sp.ng, wo);
    if (si.info.light < 0 || p.depth == 0 || p.specular_bounce) {
        p.add(p.beta * le, p.depth);
    } else if (le != Vec3(0.0f)) {
        float pl = light_pdf(scene, static_cast<uint32_t>(si.info.light), p.prev_p, si.sp.p, si.sp.ng);
        p.add(p.beta * le * bsdf_hit_weight(strategy, p.prev_pdf, pl), p.depth);
    }
}

// Next-event estimation at a surface: one light sample, weighted against BSDF sampling; with
// media the shadow ray starts in the medium on its side of the surface.
template <bool kMedia>
void surface_direct(const RenderScene& scene, LightStrategy strategy, PathState& p, const SurfaceInteraction& si,
                    const Material& mat, const Bsdf& bsdf, const Vec3& wo, float u_choose, Vec2 u_light,
                    TraceCounters& counters) {
    auto ls = sample_light(scene, si.sp, u_choose, u_light);
    if (!ls || ls->le == Vec3(0.0f)) return;
    Vec3 f = bsdf.eval(wo, ls->wi);
    // BSDF sampling alone finds every non-delta light: no shadow ray for it.
    const bool traced = strategy != LightStrategy::BsdfOnly || ls->delta;
    if (f == Vec3(0.0f) || !traced) return;
    ++counters.rays;
    const Ray shadow = spawn_ray_to(si.sp, ls->point);
    if constexpr (kMedia) {
        MediumStack side_media = p.media;
        const float side = glm::dot(ls->wi, si.sp.ng);
        if (mat.is_volumetric() && side * glm::dot(wo, si.sp.ng) < 0.0f)
            side_media.cross(si.info.material, mat.interior_medium, side < 0.0f);
        const Vec3 tr = shadow_transmittance_media(scene, shadow, side_media);
        if (max_component(tr) > 0.0f) {
            float w = light_sample_weight(strategy, ls->pdf, bsdf.pdf(wo, ls->wi), ls->delta);
            p.add(p.beta * f * bsdf.abs_cos(ls->wi) * ls->le * tr * (w / ls->pdf), p.depth + 1);
        }
    } else {
        float tr = shadow_transmittance(scene, shadow, 1.0f);
        if (tr > 0.0f) {
            float w = light_sample_weight(strategy, ls->pdf, bsdf.pdf(wo, ls->wi), ls->delta);
            p.add(p.beta * f * bsdf.abs_cos(ls->wi) * ls->le * (tr * w / ls->pdf), p.depth + 1);
        }
    }
}
}  // namespace

PathIntegrator::PathIntegrator(const RenderScene& scene, IntegratorSettings settings,
                               const Vec3* camera_origin)
    : scene_(scene), settings_(settings), media_(scene.has_media() || settings.all_effects_kernel),
      camera_media_(scene.fog_medium()) {
    if (media_ && camera_origin) camera_media_ = media_at(scene, *camera_origin);
}

Vec3 PathIntegrator::li(const Ray& camera_ray, Sampler& sampler, TraceCounters& counters,
                        AovSample* guide) const {
    return media_ ? li_impl<true>(camera_ray, sampler, counters, guide)
                  : li_impl<false>(camera_ray, sampler, counters, guide);
}

template <bool kMedia>
Vec3 PathIntegrator::li_impl(const Ray& camera_ray, Sampler& sampler, TraceCounters& counters,
                             AovSample* guide) const {
    constexpr uint32_t kDimsPerVertex = kMedia ? 10 : 8;
    // Starts inside the closed objects the camera is in.
    PathState p(camera_ray, camera_media_, settings_.debug_view == DebugView::Bounce ? settings_.debug_bounce : -1,
                settings_);
    const bool have_lights = !scene_.light_sampler().empty();
    const LightStrategy strategy = settings_.light_strategy;

    // Each path vertex (surface hit, scattering event or alpha pass-through) has its own
    // block of sampler dimensions.
    for (uint32_t vertex = 0;; ++vertex) {
        const uint32_t dim0 = kFirstDimension + kDimsPerVertex * vertex;
        sampler.set_dimension(dim0);
        ++counters.rays;
        auto si = scene_.intersect(p.ray);

        if constexpr (kMedia) {
            const Step step = medium_vertex(scene_, settings_, p, si, sampler, dim0, have_lights, counters);
            if (step == Step::Stop) break;
            if (step == Step::Next) continue;
        }

        if (!si) {
            // Escaped: background, environment and sun (MIS-weighted against light sampling).
            p.add(p.beta * escaped_radiance(scene_, p.ray.d, p.prev_pdf, p.depth > 0 && !p.specular_bounce, strategy),
                  p.depth);
            break;
        }
        const Vec3 wo = -glm::normalize(p.ray.d);
        const Material& mat = scene_.material(si->info.material);

        // Alpha: transparent surfaces are crossed without counting a bounce.
        if (mat.has_alpha && p.pass_through < kMaxPassThrough) {
            float a = scene_.eval_alpha(*si);
            sampler.set_dimension(dim0 + kDimAlpha);
            if (a < 1.0f && sampler.get1d() >= a) {
                p.ray = spawn_ray(si->sp, p.ray.d);
                ++p.pass_through;
                continue;
            }
            sampler.set_dimension(dim0);
        }
        MaterialPoint mp = scene_.eval_material(*si);
        if (guide) record_guide(*guide, *si, mp, wo, camera_ray);
        if (mp.unlit) {
            p.add(p.beta * mp.emission, p.depth);
            break;
        }
        if (mat.is_emissive()) surface_emission(scene_, strategy, p, *si, mat, mp.emission, wo);
        if (p.depth >= settings_.max_bounces) break;

        Bsdf bsdf(std::move(mp.bsdf), mp.ns, si->sp.ng, wo, mp.two_sided, mp.coat_ns);
        if (guide && !bsdf.is_specular()) guide = nullptr;  // found: later vertices leave it
        float u_choose = sampler.get1d();
        Vec2 u_light = sampler.get2d();
        if (have_lights && !bsdf.is_specular())
            surface_direct<kMedia>(scene_, strategy, p, *si, mat, bsdf, wo, u_choose, u_light, counters);

        // Continue the path by sampling the BSDF.
        float uc = sampler.get1d();
        auto bs = bsdf.sample(wo, sampler.get2d(), uc);
        if (!bs || bs->f == Vec3(0.0f) || !(bs->pdf > 0.0f)) break;
        p.beta *= bs->f * (bsdf.abs_cos(bs->wi) / bs->pdf);
        p.specular_bounce = bs->specular;
        p.prev_pdf = bs->specular ? 0.0f : bs->pdf;
        p.prev_p = si->sp.p;
        if (bs->transmission) {
            p.eta_scale *= bs->eta * bs->eta;
            // Refracting into or out of a closed object (normals point outwards).
            if constexpr (kMedia)
                if (mat.is_volumetric())
                    p.media.cross(si->info.material, mat.interior_medium, glm::dot(bs->wi, si->sp.ng) < 0);
        }
        p.ray = spawn_ray(si->sp, bs->wi);
        if (!p.roulette(sampler, settings_.roulette_depth)) break;
        ++p.depth;
    }
    return p.L;
}

}  // namespace ptcr
