// Materials on the renderer side: baking a MaterialDesc (validation, effects) and evaluating
// a material at a hit (textures, vertex colour, normal map, alpha) into a BSDF.
#include <cmath>
#include <limits>
#include <optional>

#include "engine/material_slots.h"
#include "renderer/materials/material.h"
#include "renderer/scene/render_scene.h"

namespace ptcr {

Vec3 sanitize_color(const Vec3& c, float hi) {
    Vec3 r;
    for (int i = 0; i < 3; ++i) r[i] = std::isfinite(c[i]) ? glm::clamp(c[i], 0.0f, hi) : 0.0f;
    return r;
}

float sanitize(float v, float lo, float hi, float fallback) {
    return std::isfinite(v) ? glm::clamp(v, lo, hi) : fallback;
}

Material bake_material(const MaterialDesc& in, size_t n_textures, const FileLoc& loc,
                       Diagnostics& diag, EffectSet& effects) {
    Material bm;
    MaterialDesc m = in;
    bool clamped = false;
    auto col = [&](Vec3& c, float hi) { Vec3 o = c; c = sanitize_color(c, hi); clamped |= (o != c); };
    auto val = [&](float& v, float lo, float hi, float fb) { float o = v; v = sanitize(v, lo, hi, fb); clamped |= (o != v); };
    col(m.base_color, 1.0f);
    col(m.emission, std::numeric_limits<float>::max());
    col(m.specular_color, 1e4f);
    col(m.attenuation_color, 1.0f);
    col(m.sheen_color, 1.0f);
    col(m.edge_tint, 1.0f);
    val(m.alpha, 0.0f, 1.0f, 1.0f);
    val(m.metallic, 0.0f, 1.0f, 0.0f);
    val(m.roughness, 0.0f, 1.0f, 1.0f);
    val(m.ior, 1.0f, 10.0f, 1.5f);
    val(m.specular, 0.0f, 1.0f, 0.0f);
    val(m.transmission, 0.0f, 1.0f, 0.0f);
    val(m.thickness, 0.0f, std::numeric_limits<float>::max(), 0.0f);
    if (!(m.attenuation_distance > 0.0f)) { m.attenuation_distance = kInfinity; clamped = true; }
    val(m.clearcoat, 0.0f, 1.0f, 0.0f);
    val(m.clearcoat_roughness, 0.0f, 1.0f, 0.0f);
    val(m.sheen_roughness, 0.0f, 1.0f, 0.0f);
    val(m.alpha_cutoff, 0.0f, 1.0f, 0.5f);
    if (clamped) diag.warning(loc, "material '" + in.name + "': out-of-range or non-finite values clamped");
    bool textured = false;
    for_each_texture_slot(m, [&](const TextureSlotInfo&, TextureSlot& t) {
        if (t.texture >= 0 && static_cast<size_t>(t.texture) >= n_textures) {
            diag.warning(loc, "material '" + in.name + "': texture index out of range, ignored");
            t.texture = -1;
        }
        if (t.texcoord != 0 && t.texcoord != 1) t.texcoord = 0;
        textured |= t.present();
    });
    if (textured) effects.add(Effect::Textures);
    if (m.normal_texture.present() || (m.clearcoat > 0.0f && m.clearcoat_normal_texture.present()))
        effects.add(Effect::NormalMaps);
    if (m.alpha_mode != AlphaMode::Opaque && (m.alpha < 1.0f || m.base_color_texture.present())) {
        bm.has_alpha = true;
        effects.add(Effect::Alpha);
    }
    if (m.transmission > 0.0f) effects.add(Effect::Transmission);
    if (m.transmission > 0.0f && m.thickness > 0.0f && std::isfinite(m.attenuation_distance)) effects.add(Effect::Volumes);
    if (m.metallic > 0.0f || m.specular > 0.0f || m.clearcoat > 0.0f) effects.add(Effect::Specular);
    if (max_component(m.sheen_color) > 0.0f) effects.add(Effect::Sheen);
    if (m.unlit) effects.add(Effect::Unlit);
    bm.desc = m;
    bm.base_color = m.base_color;
    bm.emission = m.emission;
    bm.two_sided_emission = m.two_sided_emission;
    bm.is_plain_diffuse = !textured && m.metallic == 0.0f && m.specular == 0.0f && m.transmission == 0.0f &&
                          m.clearcoat == 0.0f && max_component(m.sheen_color) == 0.0f && !m.unlit;
    return bm;
}

float RenderScene::eval_alpha(const SurfaceInteraction& si) const {
    const Material& mat = materials_[static_cast<size_t>(si.info.material)];
    if (!mat.has_alpha) return 1.0f;
    const MaterialDesc& d = mat.desc;
    const Vec2 uvs[2] = {si.uv, si.uv1};
    float a = d.alpha * si.color.w;
    if (d.base_color_texture.present()) a *= textures_.store->eval(d.base_color_texture, uvs, true).w;
    if (d.alpha_mode == AlphaMode::Mask) return a >= d.alpha_cutoff ? 1.0f : 0.0f;
    return glm::clamp(a, 0.0f, 1.0f);
}

MaterialPoint RenderScene::eval_material(const SurfaceInteraction& si) const {
    const Material& mat = materials_[static_cast<size_t>(si.info.material)];
    MaterialPoint mp;
    mp.ns = si.ns;
    mp.emission = mat.emission;
    if (mat.is_plain_diffuse) {
        mp.bsdf = DiffuseBsdf{mat.base_color * Vec3(si.color)};
        return mp;
    }
    const MaterialDesc& d = mat.desc;
    const Vec2 uvs[2] = {si.uv, si.uv1};
    auto tex = [&](const TextureSlot& slot, bool srgb) {
        return slot.present() ? textures_.store->eval(slot, uvs, srgb) : Vec4(1.0f);
    };
    Vec4 bc = tex(d.base_color_texture, true);
    Vec3 base = d.base_color * Vec3(bc) * Vec3(si.color);
    mp.alpha = mat.has_alpha ? eval_alpha(si) : 1.0f;
    if (d.emissive_texture.present()) mp.emission *= Vec3(tex(d.emissive_texture, true));
    if (d.unlit) {
        mp.unlit = true;
        mp.emission = base;
        return mp;
    }
    // Normal maps in the tangent frame (T, B = (N x T) w, N), perturbing the mesh's shading normal.
    auto mapped_normal = [&](const TextureSlot& slot) -> std::optional<Vec3> {
        if (!slot.present() || si.tangent.w == 0.0f) return std::nullopt;
        const Vec3 n = si.ns;
        Vec3 t = Vec3(si.tangent) - n * glm::dot(n, Vec3(si.tangent));
        const float tl = glm::length(t);
        if (!(tl > 1e-12f) || !std::isfinite(tl)) return std::nullopt;
        t /= tl;
        const Vec3 b = glm::cross(n, t) * si.tangent.w;
        Vec3 c = Vec3(tex(slot, false)) * 2.0f - Vec3(1.0f);
        c.x *= slot.scale;
        c.y *= slot.scale;
        const Vec3 nm = c.x * t + c.y * b + c.z * n;
        const float nl = glm::length(nm);
        if (!(nl > 1e-12f) || !std::isfinite(nl)) return std::nullopt;
        return nm / nl;
    };
    if (auto n = mapped_normal(d.normal_texture)) mp.ns = *n;
    PbrParams p;
    p.base_color = glm::clamp(base, Vec3(0.0f), Vec3(1.0f));
    Vec4 mr = tex(d.metallic_roughness_texture, false);
    p.metallic = glm::clamp(d.metallic * mr.z, 0.0f, 1.0f);
    p.edge_tint = d.edge_tint;
    p.roughness = glm::clamp(d.roughness * mr.y, 0.0f, 1.0f);
    p.ior = d.ior;
    p.specular = glm::clamp(d.specular * tex(d.specular_texture, false).w, 0.0f, 1.0f);
    p.specular_color = d.specular_color * Vec3(tex(d.specular_color_texture, true));
    p.transmission = glm::clamp(d.transmission * tex(d.transmission_texture, false).x, 0.0f, 1.0f);
    p.thin_walled = !(d.thickness > 0.0f);
    p.clearcoat = glm::clamp(d.clearcoat * tex(d.clearcoat_texture, false).x, 0.0f, 1.0f);
    p.clearcoat_roughness = glm::clamp(d.clearcoat_roughness * tex(d.clearcoat_roughness_texture, false).y, 0.0f, 1.0f);
    p.sheen_color = glm::clamp(d.sheen_color * Vec3(tex(d.sheen_color_texture, true)), Vec3(0.0f), Vec3(1.0f));
    p.sheen_roughness = glm::clamp(d.sheen_roughness * tex(d.sheen_roughness_texture, false).w, 0.0f, 1.0f);
    // KHR_materials_clearcoat: the coat has its own normal map, and without one it is not
    // normal-mapped even when the base is.
    if (p.clearcoat > 0.0f) {
        if (auto n = mapped_normal(d.clearcoat_normal_texture)) mp.coat_ns = *n;
        else if (mp.ns != si.ns) mp.coat_ns = si.ns;
    }
    mp.two_sided = !(p.transmission > 0.0f && !p.thin_walled);
    if (specialize_lobes_ && base_lobes_only(p)) mp.bsdf = PbrBaseBsdf(p);
    else mp.bsdf = PbrBsdf(p);
    return mp;
}

}  // namespace ptcr
