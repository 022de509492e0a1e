#include "renderer/integrator/integrator.h"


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
}  // namespace

PathIntegrator::PathIntegrator(const RenderScene& scene, IntegratorSettings settings,
                               const Vec3* camera_origin)
    : scene_(scene), settings_(settings), media_(scene.has_media() || settings.all_effects_kernel),
      camera_media_(scene.fog_medium()) {
    if (media_ && camera_origin) camera_media_ = media_at(scene, *camera_origin);
}

Vec3 PathIntegrator::li(const Ray& camera_ray, Sampler& sampler,
                        TraceCounters& counters) const {
    return media_ ? li_impl<true>(camera_ray, sampler, counters)
                  : li_impl<false>(camera_ray, sampler, counters);
}

template <bool kMedia>
Vec3 PathIntegrator::li_impl(const Ray& camera_ray, Sampler& sampler,
                             TraceCounters& counters) const {
    constexpr uint32_t kDimsPerVertex = kMedia ? 10 : 8;
    Vec3 L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    bool specular_bounce = false;
    float prev_pdf = 0.0f;   // solid-angle pdf of the direction that produced `ray` (BSDF or phase)
    float eta_scale = 1.0f;  // radiance scaling by refraction, undone for Russian roulette
    Vec3 prev_p(0.0f);
    MediumStack media = camera_media_;  // the closed objects the camera is inside
    const bool have_lights = !scene_.light_sampler().empty();
    int depth = 0;  // scattering events so far: surface bounces and scatterings in media
    int pass_through = 0;
    // The Bounce debug view keeps only light that scattered exactly `debug_bounce` times.
    const int only_bounce = settings_.debug_view == DebugView::Bounce ? settings_.debug_bounce : -1;
    auto add = [&](const Vec3& c, int bounces) {
        if (only_bounce < 0 || bounces == only_bounce) L += c;
    };
    const LightStrategy strategy = settings_.light_strategy;

    // Russian roulette once the path has some depth (on throughput without the eta scale,
    // so paths inside glass are not killed for carrying compressed radiance). False: stop.
    auto roulette = [&]() {
        float m = max_component(beta * eta_scale);
        if (depth >= 1 && m < 1.0f) {
            float q = std::fmax(0.0f, 1.0f - m);
            if (sampler.get1d() < q) return false;
            beta /= 1.0f - q;
        }
        return max_component(beta) > 0.0f;
    };

    // Each path vertex (surface hit, scattering event or alpha pass-through) has its own
    // block of sampler dimensions.
    for (uint32_t vertex = 0;; ++vertex) {
        const uint32_t dim0 = kFirstDimension + kDimsPerVertex * vertex;
        sampler.set_dimension(dim0);
        ++counters.rays;
        auto si = scene_.intersect(ray);

        if constexpr (kMedia) {
            if (const int32_t mid = media.current(); mid >= 0) {
                const HomogeneousMedium& med = scene_.medium(mid);
                const float dlen = glm::length(ray.d);
                const Vec3 dir = ray.d / dlen;
                sampler.set_dimension(dim0 + kDimMedium);
                const float u_channel = sampler.get1d();
                const MediumSample ms = med.sample(si ? si->t * dlen : kInfinity, beta, u_channel, sampler.get1d());
                beta *= ms.weight;
                sampler.set_dimension(dim0);
                if (ms.scattered) {
                    if (depth >= settings_.max_bounces || !(max_component(beta) > 0.0f)) break;
                    SurfacePoint ref;
                    ref.p = ray.o + dir * ms.t;
                    float u_choose = sampler.get1d();
                    Vec2 u_light = sampler.get2d();
                    if (have_lights) add(beta * medium_direct(scene_, ref, dir, med, media, u_choose, u_light, strategy, counters), depth + 1);
                    sampler.get1d();  // the lobe choice of a surface vertex: unused here
                    // Phase sampling is exact, so the weight phase / pdf is 1.
                    const Vec3 wi = sample_hg(med.g, dir, sampler.get2d());
                    prev_pdf = hg_phase(med.g, glm::dot(dir, wi));
                    specular_bounce = false;
                    prev_p = ref.p;
                    ray = Ray{ref.p, wi};
                    if (!roulette()) break;
                    ++depth;
                    continue;
                }
                if (!(max_component(beta) > 0.0f)) break;
            }
            // An index-matched medium boundary: crossed without a bounce, like alpha below.
            if (si && pass_through < kMaxPassThrough) {
                const Material& bm = scene_.material(si->info.material);
                if (bm.index_matched) {
                    media.cross(si->info.material, bm.interior_medium, glm::dot(ray.d, si->sp.ng) < 0.0f);
                    ray = spawn_ray(si->sp, ray.d);
                    ++pass_through;
                    continue;
                }
            }
        }

        if (!si) {
            // Escaped: background, environment and sun (MIS-weighted against light sampling).
            add(beta * escaped_radiance(scene_, ray.d, prev_pdf, depth > 0 && !specular_bounce, strategy), depth);
            break;
        }
        const Vec3 wo = -glm::normalize(ray.d);
        const Material& mat = scene_.material(si->info.material);

        // Alpha: transparent surfaces are crossed without counting a bounce.
        if (mat.has_alpha && pass_through < kMaxPassThrough) {
            float a = scene_.eval_alpha(*si);
            sampler.set_dimension(dim0 + kDimAlpha);
            if (a < 1.0f && sampler.get1d() >= a) {
                ray = spawn_ray(si->sp, ray.d);
                ++pass_through;
                continue;
            }
            sampler.set_dimension(dim0);
        }
        MaterialPoint mp = scene_.eval_material(*si);
        if (mp.unlit) {
            add(beta * mp.emission, depth);
            break;
        }

        // Emission found by BSDF or phase sampling, weighted against light sampling when the
        // emitter is a sampled light.
        if (mat.is_emissive()) {
            Vec3 le = emission_toward(mp.emission, mat.two_sided_emission, mat.desc.cosine_emission,
                                      si->sp.ng, wo);
            if (si->info.light < 0 || depth == 0 || specular_bounce) {
                add(beta * le, depth);
            } else if (le != Vec3(0.0f)) {
                float pl = light_pdf(scene_, static_cast<uint32_t>(si->info.light), prev_p, si->sp.p, si->sp.ng);
                add(beta * le * bsdf_hit_weight(strategy, prev_pdf, pl), depth);
            }
        }
        if (depth >= settings_.max_bounces) break;

        Bsdf bsdf(std::move(mp.bsdf), mp.ns, si->sp.ng, wo, mp.two_sided);

        // Next-event estimation.
        float u_choose = sampler.get1d();
        Vec2 u_light = sampler.get2d();
        if (have_lights && !bsdf.is_specular()) {
            auto ls = sample_light(scene_, si->sp, u_choose, u_light);
            if (ls && ls->le != Vec3(0.0f)) {
                Vec3 f = bsdf.eval(wo, ls->wi);
                // BSDF sampling alone finds every non-delta light: no shadow ray for it.
                const bool traced = strategy != LightStrategy::BsdfOnly || ls->delta;
                if (f != Vec3(0.0f) && traced) {
                    ++counters.rays;
                    const Ray shadow = spawn_ray_to(si->sp, ls->point);
                    if constexpr (kMedia) {
                        // The shadow ray starts in the medium on its side of the surface.
                        MediumStack side_media = media;
                        const float side = glm::dot(ls->wi, si->sp.ng);
                        if (mat.is_volumetric() && side * glm::dot(wo, si->sp.ng) < 0.0f)
                            side_media.cross(si->info.material, mat.interior_medium, side < 0.0f);
                        const Vec3 tr = shadow_transmittance_media(scene_, shadow, side_media);
                        if (max_component(tr) > 0.0f) {
                            float w = light_sample_weight(strategy, ls->pdf, bsdf.pdf(wo, ls->wi), ls->delta);
                            add(beta * f * bsdf.abs_cos(ls->wi) * ls->le * tr * (w / ls->pdf), depth + 1);
                        }
                    } else {
                        float tr = shadow_transmittance(scene_, shadow, 1.0f);
                        if (tr > 0.0f) {
                            float w = light_sample_weight(strategy, ls->pdf, bsdf.pdf(wo, ls->wi), ls->delta);
                            add(beta * f * bsdf.abs_cos(ls->wi) * ls->le * (tr * w / ls->pdf), depth + 1);
                        }
                    }
                }
            }
        }

        // Continue the path by sampling the BSDF.
        float uc = sampler.get1d();
        auto bs = bsdf.sample(wo, sampler.get2d(), uc);
        if (!bs || bs->f == Vec3(0.0f) || !(bs->pdf > 0.0f)) break;
        beta *= bs->f * (bsdf.abs_cos(bs->wi) / bs->pdf);
        specular_bounce = bs->specular;
        prev_pdf = bs->specular ? 0.0f : bs->pdf;
        prev_p = si->sp.p;
        if (bs->transmission) {
            eta_scale *= bs->eta * bs->eta;
            // Refracting into or out of a closed object (normals point outwards).
            if constexpr (kMedia)
                if (mat.is_volumetric())
                    media.cross(si->info.material, mat.interior_medium, glm::dot(bs->wi, si->sp.ng) < 0);
        }
        ray = spawn_ray(si->sp, bs->wi);
        if (!roulette()) break;
        ++depth;
    }
    return L;
}


}  // namespace ptcr
