#include "renderer/integrator.h"

#include "renderer/lights.h"
#include "renderer/material.h"
#include "renderer/render_scene.h"

namespace ptcr {

namespace {
constexpr uint32_t kDimsPerBounce = 8;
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
}  // namespace

Vec3 PathIntegrator::li(const Ray& camera_ray, Sampler& sampler,
                        TraceCounters& counters) const {
    Vec3 L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    bool specular_bounce = false;
    float prev_bsdf_pdf = 0.0f;  // solid-angle pdf of the direction that produced `ray`
    float eta_scale = 1.0f;      // radiance scaling by refraction, undone for Russian roulette
    Vec3 prev_p(0.0f);
    const Material* medium = nullptr;  // absorbing interior the path is in, if any
    const bool have_lights = !scene_.light_sampler().empty();
    int pass_through = 0;

    for (int depth = 0;; ++depth) {
        sampler.set_dimension(kFirstDimension + kDimsPerBounce * static_cast<uint32_t>(depth));
        ++counters.rays;
        auto si = scene_.intersect(ray);
        if (medium) {
            // Beer-Lambert over the segment inside the medium (ray.d is unit length here).
            const MaterialDesc& md = medium->desc;
            if (!si) break;
            Vec3 sigma = -glm::log(glm::max(md.attenuation_color, Vec3(1e-6f))) / md.attenuation_distance;
            beta *= glm::exp(-sigma * si->t * glm::length(ray.d));
        }
        if (!si) {
            // Escaped: background, environment and sun (MIS-weighted against light sampling).
            L += beta * escaped_radiance(scene_, ray.d, prev_bsdf_pdf, depth > 0 && !specular_bounce);
            break;
        }
        const Vec3 wo = -glm::normalize(ray.d);
        const Material& mat = scene_.material(si->info->material);

        // Alpha: transparent surfaces are crossed without counting a bounce.
        if (mat.has_alpha && pass_through < kMaxPassThrough) {
            float a = scene_.eval_alpha(*si);
            sampler.set_dimension(kFirstDimension + kDimsPerBounce * static_cast<uint32_t>(depth) + 7);
            if (a < 1.0f && sampler.get1d() >= a) {
                ray = spawn_ray(si->sp, ray.d);
                ++pass_through;
                --depth;
                continue;
            }
            sampler.set_dimension(kFirstDimension + kDimsPerBounce * static_cast<uint32_t>(depth));
        }
        MaterialPoint mp = scene_.eval_material(*si);
        if (mp.unlit) {
            L += beta * mp.emission;
            break;
        }

        // Emission found by BSDF sampling, weighted against light sampling when the emitter
        // is a sampled light.
        if (mat.is_emissive()) {
            Vec3 le = emission_toward(mp.emission, mat.two_sided_emission, mat.desc.cosine_emission,
                                      si->sp.ng, wo);
            if (si->info->light < 0 || depth == 0 || specular_bounce) {
                L += beta * le;
            } else if (le != Vec3(0.0f)) {
                float pl = light_pdf(scene_, static_cast<uint32_t>(si->info->light), prev_p, si->sp.p, si->sp.ng);
                L += beta * le * power_heuristic(prev_bsdf_pdf, pl);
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
                if (f != Vec3(0.0f)) {
                    ++counters.rays;
                    float tr = shadow_transmittance(scene_, spawn_ray_to(si->sp, ls->point), 1.0f);
                    if (tr > 0.0f) {
                        float pb = bsdf.pdf(wo, ls->wi);
                        float w = ls->delta ? 1.0f : power_heuristic(ls->pdf, pb);
                        L += beta * f * bsdf.abs_cos(ls->wi) * ls->le * (tr * w / ls->pdf);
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
        prev_bsdf_pdf = bs->specular ? 0.0f : bs->pdf;
        prev_p = si->sp.p;
        if (bs->transmission) {
            eta_scale *= bs->eta * bs->eta;
            // Entering or leaving an absorbing interior (normals point outwards).
            if (mat.is_volumetric() && std::isfinite(mat.desc.attenuation_distance))
                medium = glm::dot(bs->wi, si->sp.ng) < 0 ? &mat : nullptr;
        }
        ray = spawn_ray(si->sp, bs->wi);

        // Russian roulette once the path has some depth (on throughput without the eta scale,
        // so paths inside glass are not killed for carrying compressed radiance).
        float m = max_component(beta * eta_scale);
        if (depth >= 1 && m < 1.0f) {
            float q = std::fmax(0.0f, 1.0f - m);
            if (sampler.get1d() < q) break;
            beta /= 1.0f - q;
        }
        if (!(max_component(beta) > 0.0f)) break;
    }
    return L;
}

}  // namespace ptcr
