#include "renderer/media/medium.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "renderer/materials/material.h"
#include "renderer/scene/render_scene.h"
#include "renderer/media/phase.h"

namespace ptcr {

namespace {
// Coefficients beyond this are treated as this (a free path of 1e-30 units): keeps sigma * d
// finite for every finite d.
constexpr float kMaxSigma = 1e30f;
}  // namespace

HomogeneousMedium HomogeneousMedium::make(const Vec3& sigma_a, const Vec3& sigma_s, float g) {
    HomogeneousMedium m;
    m.sigma_a = sigma_a;
    m.sigma_s = sigma_s;
    m.sigma_t = glm::min(sigma_a + sigma_s, Vec3(kMaxSigma));
    m.g = g;
    m.scatters = max_component(sigma_s) > 0.0f;
    return m;
}

MediumSample HomogeneousMedium::sample(float t_max, const Vec3& beta, float u_channel,
                                       float u_dist) const {
    MediumSample ms;
    if (!scatters) {
        ms.weight = transmittance(t_max);
        return ms;
    }
    // Channel probabilities proportional to the throughput (uniform when it is degenerate).
    Vec3 p = glm::max(beta, Vec3(0.0f));
    float sum = p.x + p.y + p.z;
    if (!(sum > 0.0f) || !std::isfinite(sum)) p = Vec3(1.0f / 3.0f);
    else p /= sum;
    int c = u_channel < p.x ? 0 : (u_channel < p.x + p.y ? 1 : 2);
    while (p[c] <= 0.0f && c > 0) --c;  // rounding at the top end of u_channel
    const float st = sigma_t[c];
    // u_dist < 1, so -log(1 - u) is finite; a channel without extinction never interacts.
    const float t = st > 0.0f ? -std::log1p(-u_dist) / st : kInfinity;
    Vec3 w;
    if (t < t_max) {
        ms.scattered = true;
        ms.t = t;
        const Vec3 tr = transmittance(t);
        const float pdf = glm::dot(p, sigma_t * tr);
        w = pdf > 0.0f ? sigma_s * tr / pdf : Vec3(0.0f);
    } else {
        const Vec3 tr = transmittance(t_max);
        const float pdf = glm::dot(p, tr);
        w = pdf > 0.0f ? tr / pdf : Vec3(0.0f);
    }
    ms.weight = is_finite(w) ? w : Vec3(0.0f);
    return ms;
}

MediaSet bake_media(const SceneDesc& desc, std::vector<Material>& materials, const FileLoc& loc,
                    Diagnostics& diag, EffectSet& effects) {
    MediaSet set;
    bool clamped = false;
    auto coeff = [&](Vec3 v) {
        for (int c = 0; c < 3; ++c) {
            float o = v[c];
            v[c] = std::isfinite(o) ? glm::clamp(o, 0.0f, kMaxSigma) : (o > 0 ? kMaxSigma : 0.0f);
            clamped |= v[c] != o;
        }
        return v;
    };
    auto asym = [&](float g) {
        float o = g;
        g = std::isfinite(g) ? glm::clamp(g, -kMaxPhaseG, kMaxPhaseG) : 0.0f;
        clamped |= g != o;
        return g;
    };
    if (desc.fog.enabled) {
        const MediumDesc& f = desc.fog.medium;
        HomogeneousMedium m = HomogeneousMedium::make(coeff(f.sigma_a), coeff(f.sigma_s), asym(f.g));
        if (clamped) diag.warning(loc, "fog: negative, non-finite or out-of-range coefficients clamped");
        if (max_component(m.sigma_t) > 0.0f) {
            set.fog = static_cast<int32_t>(set.media.size());
            set.media.push_back(m);
            effects.add(Effect::Media);
        }
    }
    for (Material& mat : materials) {
        if (!mat.is_volumetric()) continue;
        const MaterialDesc& d = mat.desc;
        clamped = false;
        Vec3 sa(0.0f);
        if (std::isfinite(d.attenuation_distance) && d.attenuation_distance > 0.0f)
            sa = -glm::log(glm::max(d.attenuation_color, Vec3(1e-6f))) / d.attenuation_distance;
        HomogeneousMedium m = HomogeneousMedium::make(coeff(sa), coeff(d.interior_scattering), asym(d.interior_g));
        if (clamped)
            diag.warning(loc, "material '" + d.name + "': interior medium coefficients clamped");
        // A boundary that neither bends, reflects nor tints light only delimits the medium.
        bool textured = false;
        for (const TextureSlot* t : {&d.base_color_texture, &d.transmission_texture, &d.normal_texture,
                                     &d.metallic_roughness_texture, &d.emissive_texture, &d.clearcoat_texture})
            textured |= t->present();
        mat.index_matched = d.transmission == 1.0f && d.ior == 1.0f && d.metallic == 0.0f &&
                            d.base_color == Vec3(1.0f) && d.clearcoat == 0.0f &&
                            max_component(d.sheen_color) == 0.0f && !mat.is_emissive() && !d.unlit &&
                            d.alpha_mode == AlphaMode::Opaque && !textured;
        set.index_matched |= mat.index_matched;
        if (!(max_component(m.sigma_t) > 0.0f)) continue;
        mat.interior_medium = static_cast<int32_t>(set.media.size());
        set.media.push_back(m);
        if (m.scatters) effects.add(Effect::Media);
    }
    return set;
}

MediumStack media_at(const RenderScene& scene, const Vec3& p) {
    // Walk out along a fixed direction: a closed object whose boundary is left before it was
    // entered contains p. The first such exit is the innermost object.
    const Vec3 d = glm::normalize(Vec3(0.5377f, 0.8113f, 0.2295f));
    struct Seen {
        int32_t material, object;
        bool entered;
    };
    std::vector<Seen> seen;
    std::vector<std::pair<int32_t, int32_t>> containing;  // (material, medium), innermost first
    Ray ray{p, d};
    for (int i = 0; i < 256; ++i) {
        auto si = scene.intersect(ray);
        if (!si) break;
        const int32_t mid = si->info.material;
        const Material& mat = scene.material(mid);
        if (mat.is_volumetric() || mat.index_matched) {
            const bool entering = glm::dot(d, si->sp.ng) < 0.0f;
            const int32_t obj = si->info.object;
            auto it = std::find_if(seen.begin(), seen.end(), [&](const Seen& s) { return s.object == obj && s.entered; });
            if (entering) seen.push_back({mid, obj, true});
            else if (it != seen.end()) seen.erase(it);
            else containing.emplace_back(mid, mat.interior_medium);
        }
        ray = spawn_ray(si->sp, d);
    }
    MediumStack stack(scene.fog_medium());
    for (auto it = containing.rbegin(); it != containing.rend(); ++it) stack.cross(it->first, it->second, true);
    return stack;
}

}  // namespace ptcr
