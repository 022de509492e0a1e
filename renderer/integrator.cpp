#include "renderer/integrator.h"

#include "renderer/lights.h"
#include "renderer/material.h"
#include "renderer/render_scene.h"

namespace ptcr {

namespace {
constexpr uint32_t kDimsPerBounce = 8;
}

Vec3 PathIntegrator::li(const Ray& camera_ray, IndependentSampler& sampler,
                        TraceCounters& counters) const {
    Vec3 L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    bool specular_bounce = false;
    float prev_bsdf_pdf = 0.0f;  // solid-angle pdf of the direction that produced `ray`
    Vec3 prev_p(0.0f);
    const bool have_lights = !scene_.light_sampler().empty();

    for (int depth = 0;; ++depth) {
        sampler.set_dimension(kFirstDimension + kDimsPerBounce * static_cast<uint32_t>(depth));
        ++counters.rays;
        auto si = scene_.intersect(ray);
        if (!si) {
            // Escaped: the constant environment is reached only by BSDF sampling (weight 1).
            L += beta * scene_.background();
            break;
        }
        const Vec3 wo = -glm::normalize(ray.d);
        const Material& mat = scene_.material(si->info->material);

        // Emission found by BSDF sampling, weighted against light sampling.
        if (mat.is_emissive() && si->info->light >= 0) {
            const Light& light = scene_.lights()[static_cast<size_t>(si->info->light)];
            Vec3 le = light_emitted(light, si->sp.ng, wo);
            if (depth == 0 || specular_bounce) {
                L += beta * le;
            } else if (le != Vec3(0.0f)) {
                float pl = light_pdf(scene_, static_cast<uint32_t>(si->info->light), prev_p, si->sp.p, si->sp.ng);
                L += beta * le * power_heuristic(prev_bsdf_pdf, pl);
            }
        }
        if (depth >= settings_.max_bounces) break;

        Bsdf bsdf(DiffuseBsdf{mat.base_color}, si->ns, si->sp.ng, wo);

        // Next-event estimation.
        float u_choose = sampler.get1d();
        Vec2 u_light = sampler.get2d();
        if (have_lights && !bsdf.is_specular()) {
            auto ls = sample_light(scene_, si->sp, u_choose, u_light);
            if (ls && ls->le != Vec3(0.0f)) {
                Vec3 f = bsdf.eval(wo, ls->wi);
                if (f != Vec3(0.0f)) {
                    ++counters.rays;
                    Ray shadow = spawn_ray_to(si->sp, ls->point);
                    if (!scene_.occluded(shadow, 1.0f)) {
                        float pb = bsdf.pdf(wo, ls->wi);
                        float w = power_heuristic(ls->pdf, pb);
                        L += beta * f * bsdf.abs_cos(ls->wi) * ls->le * (w / ls->pdf);
                    }
                }
            }
        }

        // Continue the path by sampling the BSDF.
        auto bs = bsdf.sample(wo, sampler.get2d());
        if (!bs || bs->f == Vec3(0.0f) || !(bs->pdf > 0.0f)) break;
        beta *= bs->f * (bsdf.abs_cos(bs->wi) / bs->pdf);
        specular_bounce = bs->specular;
        prev_bsdf_pdf = bs->pdf;
        prev_p = si->sp.p;
        ray = spawn_ray(si->sp, bs->wi);

        // Russian roulette once the path has some depth.
        float m = max_component(beta);
        if (depth >= 1 && m < 1.0f) {
            float q = std::fmax(0.0f, 1.0f - m);
            if (sampler.get1d() < q) break;
            beta /= 1.0f - q;
        }
        if (!(m > 0.0f)) break;
    }
    return L;
}

}  // namespace ptcr
