// The MTL -> PTCR material mapping of the OBJ importer (engine/loaders/obj_internal.h).
#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include "engine/loaders/obj_internal.h"
#include "engine/loaders/text_util.h"

namespace ptcr::obj {

namespace fs = std::filesystem;
using text::join;
using text::lower;

namespace {

Vec3 rgb(const float c[3]) { return Vec3(c[0], c[1], c[2]); }

/// Clamps a reflectance colour to [0,1] (NaN to 0), warning when it changed.
Vec3 color01(const float c[3], const MtlInfo& info, const char* key, Diagnostics& diag) {
    Vec3 v = rgb(c), r(clamp01(v.x), clamp01(v.y), clamp01(v.z));
    if (r != v)
        diag.warning({info.file, info.line_of(key)},
                     "material '" + info.name + "': " + key + " clamped to [0,1]");
    return r;
}

TextureSlot make_slot(TextureId tex, const tinyobj::texture_option_t& opt) {
    TextureSlot s;
    s.texture = tex;
    // OBJ's -s/-o act on bottom-left UVs: u' = s u + o. With v_top = 1 - v_obj that becomes
    // v_top' = s v_top + (1 - s - o), a KHR_texture_transform scale and offset.
    const float su = std::isfinite(opt.scale[0]) ? opt.scale[0] : 1.0f;
    const float sv = std::isfinite(opt.scale[1]) ? opt.scale[1] : 1.0f;
    const float ou = std::isfinite(opt.origin_offset[0]) ? opt.origin_offset[0] : 0.0f;
    const float ov = std::isfinite(opt.origin_offset[1]) ? opt.origin_offset[1] : 0.0f;
    s.transform.scale = Vec2(su, sv);
    s.transform.offset = Vec2(ou, 1.0f - sv - ov);
    return s;
}

WrapMode wrap_of(const tinyobj::texture_option_t& opt) {
    return opt.clamp ? WrapMode::ClampToEdge : WrapMode::Repeat;
}

/// The Ns -> roughness mapping most OBJ importers use: roughness = sqrt(2 / (Ns + 2)), the
/// Blinn-Phong exponent to microfacet width relation of Walter et al. 2007 (Ns = 2 / a^2 - 2),
/// with the width taken as the roughness. Ns 0 -> 1, Ns 10 -> 0.41, Ns 100 -> 0.14,
/// Ns 1000 -> 0.045. (Reading the width as roughness^2 instead would give rougher surfaces.)
float roughness_from_ns(float ns) {
    if (!std::isfinite(ns) || ns < 0.0f) ns = 0.0f;
    return std::sqrt(2.0f / (ns + 2.0f));
}

/// What each step of convert_material reads: the material as tinyobjloader parsed it, the MTL
/// statements it really had, the scene's textures and the diagnostics.
struct MtlSource {
    const tinyobj::material_t& tm;
    const MtlInfo& info;
    TextureCache& tex;
    Diagnostics& diag;
    std::string what;  ///< "material 'name'", the start of every message

    /// Warns at the line of statement `key` (or of `newmtl` without one).
    void warn(const char* key, const std::string& msg) const {
        diag.warning({info.file, info.line_of(key)}, what + ": " + msg);
    }
    /// The text after the keyword of statement `key`, or "" without one.
    std::string statement(const char* key) const {
        const MtlStatement* s = info.find(key);
        return s ? s->rest : std::string();
    }
};

/// Kd -> base colour (clamped); without Kd, 1 under map_Kd and PTCR's 0.8 grey otherwise.
void set_base_color(const MtlSource& s, MaterialDesc& m) {
    if (s.info.has("Kd"))
        m.base_color = color01(s.tm.diffuse, s.info, "Kd", s.diag);
    else if (!s.tm.diffuse_texname.empty())
        m.base_color = Vec3(1.0f);
    else
        m.base_color = Vec3(0.8f);
}

/// Ks -> specular layer, Pr or Ns -> roughness, and Pm, Ps, Pc, Pcr -> metallic, sheen, clearcoat.
void set_specular_and_factors(const MtlSource& s, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    const MtlInfo& info = s.info;
    const Vec3 ks = info.has("Ks") ? color01(tm.specular, info, "Ks", s.diag) : Vec3(0.0f);
    const float ks_max = max_component(ks);
    if (ks_max > 0.0f) {
        m.specular = clamp01(luminance(ks));
        m.specular_color = ks / ks_max;
    }
    if (info.has("Pr"))
        m.roughness = clamp01(tm.roughness);
    else if (info.has("Ns"))
        m.roughness = roughness_from_ns(tm.shininess);
    else
        m.roughness = 1.0f;
    if (info.has("Pm")) m.metallic = clamp01(tm.metallic);
    if (info.has("Ps")) {
        m.sheen_color = Vec3(clamp01(tm.sheen));
        m.sheen_roughness = 0.5f;
    }
    if (info.has("Pc")) m.clearcoat = clamp01(tm.clearcoat_thickness);
    if (info.has("Pcr")) m.clearcoat_roughness = clamp01(tm.clearcoat_roughness);
}

/// Ni -> index of refraction when usable (in [1, 5]), else a warning and 1.5 kept.
void set_ior(const MtlSource& s, MaterialDesc& m) {
    if (!s.info.has("Ni")) return;
    if (std::isfinite(s.tm.ior) && s.tm.ior >= 1.0f && s.tm.ior <= 5.0f)
        m.ior = s.tm.ior;
    else
        s.warn("Ni", "Ni " + std::to_string(s.tm.ior) +
                         " is not a usable index of refraction; using 1.5");
}

/// Ke -> emission (negative or non-finite parts 0), else Ka above 1 read as emission; front only.
void set_emission(const MtlSource& s, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    if (s.info.has("Ke")) {
        Vec3 e = rgb(tm.emission);
        Vec3 c(std::isfinite(e.x) ? std::max(e.x, 0.0f) : 0.0f,
               std::isfinite(e.y) ? std::max(e.y, 0.0f) : 0.0f,
               std::isfinite(e.z) ? std::max(e.z, 0.0f) : 0.0f);
        if (c != e) s.warn("Ke", "negative or non-finite Ke set to 0");
        m.emission = c;
    } else if (s.info.has("Ka") && max_component(rgb(tm.ambient)) > 1.0f &&
               is_finite(rgb(tm.ambient))) {
        m.emission = glm::max(rgb(tm.ambient), Vec3(0.0f));
        s.warn("Ka", "Ka above 1 read as emission (no Ke given)");
    }
    m.two_sided_emission = false;
}

/// d or Tr -> alpha, or the glass settings when illum, Tf and Ni say glass; returns whether glass.
bool set_transparency_or_glass(const MtlSource& s, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    const MtlInfo& info = s.info;
    const bool has_d = info.has("d"), has_tr = info.has("Tr");
    float alpha = (has_d || has_tr) ? tm.dissolve : 1.0f;
    if (!std::isfinite(alpha)) alpha = 1.0f;
    if (has_tr && !has_d && alpha <= 0.0f) {
        s.warn("Tr",
               "Tr 1 would make the material invisible; taken as opacity (as some exporters "
               "write it) and left opaque");
        alpha = 1.0f;
    }
    alpha = clamp01(alpha);
    const char* tf_key = info.has("Tf") ? "Tf" : (info.has("Kt") ? "Kt" : nullptr);
    const Vec3 tf = tf_key ? color01(tm.transmittance, info, tf_key, s.diag) : Vec3(0.0f);
    const bool tf_filter =
        tf_key && max_component(tf) > 0.0f && std::min({tf.x, tf.y, tf.z}) < 1.0f;
    const int illum = info.has("illum") ? tm.illum : -1;
    const bool glass = illum == 4 || illum == 6 || illum == 7 ||
                       (illum == 5 && (tf_filter || alpha < 1.0f)) ||
                       (tf_filter && info.has("Ni") && tm.ior > 1.0f);
    if (glass) {
        m.transmission = 1.0f;
        m.thickness = 1.0f;
        m.specular = 1.0f;
        m.specular_color = Vec3(1.0f);
        m.base_color = tf_key && max_component(tf) > 0.0f ? tf : Vec3(1.0f);
        m.alpha = 1.0f;
    } else {
        m.alpha = alpha;
        if (alpha < 1.0f) m.alpha_mode = AlphaMode::Blend;
    }
    return glass;
}

/// Notes that aniso and anisor are ignored.
void report_anisotropy(const MtlSource& s) {
    if (s.info.has("aniso") || s.info.has("anisor"))
        s.diag.info({s.info.file, s.info.line_of("aniso")},
                    s.what + ": anisotropy (aniso, anisor) is not supported; ignored");
}

/// map_Kd and map_d -> base colour texture (alpha packed in when needed) and its alpha mode.
void set_base_color_texture(const MtlSource& s, bool glass, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    TextureCache& tex = s.tex;
    ImageId base_img = -1;
    if (!tm.diffuse_texname.empty())
        base_img = tex.image(tm.diffuse_texname, s.info, s.info.line_of("map_Kd"));
    if (!tm.alpha_texname.empty()) {
        ImageId a_img = tex.image(tm.alpha_texname, s.info, s.info.line_of("map_d"));
        const Image& ai = tex.get(a_img);
        const bool same_with_alpha = a_img == base_img && (ai.channels == 2 || ai.channels == 4);
        if (!same_with_alpha) {
            PackRequest req;
            req.name = (base_img >= 0 ? tex.get(base_img).name + " + " : std::string()) + ai.name +
                       " (alpha)";
            req.channels = 4;
            if (base_img >= 0) {
                const Image& bi = tex.get(base_img);
                for (int c = 0; c < 3; ++c) req.src[c] = {&bi, bi.channels >= 3 ? c : 0, true, 255};
            }
            req.src[3] = {&ai,
                          scalar_channel(ai, s.statement("map_d"), tm.alpha_texopt.imfchan, true),
                          false, 255};
            base_img = tex.packed(req);
        }
        if (!glass) m.alpha_mode = m.alpha < 1.0f ? AlphaMode::Blend : AlphaMode::Mask;
    }
    if (base_img >= 0)
        m.base_color_texture =
            make_slot(tex.texture(base_img, wrap_of(tm.diffuse_texopt)), tm.diffuse_texopt);
}

/// map_Pr and map_Pm -> the packed metallic-roughness texture (G = roughness, B = metallic).
void set_metallic_roughness_texture(const MtlSource& s, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    const MtlInfo& info = s.info;
    TextureCache& tex = s.tex;
    if (tm.roughness_texname.empty() && tm.metallic_texname.empty()) return;
    // Load both before taking references: adding an image may move scene.images.
    const ImageId r_id = tm.roughness_texname.empty()
                             ? -1
                             : tex.image(tm.roughness_texname, info, info.line_of("map_Pr"));
    const ImageId m_id = tm.metallic_texname.empty()
                             ? -1
                             : tex.image(tm.metallic_texname, info, info.line_of("map_Pm"));
    PackRequest req;
    req.channels = 3;
    std::string name;
    const tinyobj::texture_option_t* opt = &tm.roughness_texopt;
    if (r_id >= 0) {
        const Image& ri = tex.get(r_id);
        req.src[1] = {&ri,
                      scalar_channel(ri, s.statement("map_Pr"), tm.roughness_texopt.imfchan, false),
                      false, 255};
        name = ri.name;
        if (!info.has("Pr")) m.roughness = 1.0f;  // the map alone gives the roughness
    }
    if (m_id >= 0) {
        const Image& mi = tex.get(m_id);
        req.src[2] = {&mi,
                      scalar_channel(mi, s.statement("map_Pm"), tm.metallic_texopt.imfchan, false),
                      false, 255};
        name += (name.empty() ? "" : " + ") + mi.name;
        if (!info.has("Pm")) m.metallic = 1.0f;
        if (r_id < 0) opt = &tm.metallic_texopt;
    }
    req.name = name + " (metallic-roughness)";
    ImageId id = tex.packed(req);
    m.metallic_roughness_texture = make_slot(tex.texture(id, wrap_of(*opt)), *opt);
}

/// map_Ke -> emissive texture (emission 1 when there is no Ke).
void set_emissive_texture(const MtlSource& s, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    if (tm.emissive_texname.empty()) return;
    ImageId id = s.tex.image(tm.emissive_texname, s.info, s.info.line_of("map_Ke"));
    m.emissive_texture =
        make_slot(s.tex.texture(id, wrap_of(tm.emissive_texopt)), tm.emissive_texopt);
    if (!s.info.has("Ke")) m.emission = Vec3(1.0f);
}

/// A normal-map slot for `id`, its scale from -bm (1 when not finite).
TextureSlot normal_slot(TextureCache& tex, ImageId id, const tinyobj::texture_option_t& opt) {
    TextureSlot slot = make_slot(tex.texture(id, wrap_of(opt)), opt);
    slot.scale = std::isfinite(opt.bump_multiplier) ? opt.bump_multiplier : 1.0f;
    return slot;
}

/// map_Bump/bump -> normal texture when it looks like a normal map, else ignored with a warning.
void set_normal_texture_from_bump(const MtlSource& s, MaterialDesc& m) {
    const tinyobj::material_t& tm = s.tm;
    const MtlInfo& info = s.info;
    TextureCache& tex = s.tex;
    const char* key =
        info.has("map_Bump") ? "map_Bump" : (info.has("map_bump") ? "map_bump" : "bump");
    // Without pixels to look at, the statement has to tell.
    const std::string lname = lower(tm.bump_texname);
    bool normal_map = s.statement(key).find("-bm") != std::string::npos ||
                      lname.find("normal") != std::string::npos ||
                      lname.find("nrm") != std::string::npos;
    ImageId id = -1;
    std::error_code ec;
    if (fs::is_regular_file(TextureCache::resolve(tm.bump_texname, info.file), ec)) {
        bool loaded = false;
        id = tex.image(tm.bump_texname, info, info.line_of(key), &loaded);
        if (loaded) normal_map = looks_like_normal_map(tex.get(id));
        if (!normal_map) tex.discard(id);
    } else if (normal_map) {
        id = tex.image(tm.bump_texname, info, info.line_of(key));  // placeholder, warned
    }
    if (normal_map) {
        m.normal_texture = normal_slot(tex, id, tm.bump_texopt);
        s.diag.info({info.file, info.line_of(key)}, s.what + ": " + key + " '" + tm.bump_texname +
                                                        "' used as a tangent-space normal map");
    } else {
        s.warn(key, std::string(key) + " '" + tm.bump_texname +
                        "' is a height (bump) map; bump mapping is not supported yet, ignored");
    }
}

/// norm -> normal texture; without norm, a bump map that is really a normal map.
void set_normal_texture(const MtlSource& s, MaterialDesc& m) {
    if (!s.tm.normal_texname.empty()) {
        ImageId id = s.tex.image(s.tm.normal_texname, s.info, s.info.line_of("norm"));
        m.normal_texture = normal_slot(s.tex, id, s.tm.normal_texopt);
    } else if (!s.tm.bump_texname.empty()) {
        set_normal_texture_from_bump(s, m);
    }
}

/// Warns once about the texture statements PTCR does not use (map_Ka, map_Ks, disp, ...).
void report_ignored_maps(const MtlSource& s) {
    std::vector<std::string> ignored;
    for (const char* key :
         {"map_Ka", "map_Ks", "map_Ns", "map_Ps", "disp", "map_disp", "map_Disp", "refl"})
        if (s.info.has(key)) ignored.push_back(key);
    if (!ignored.empty())
        s.diag.warning({s.info.file, s.info.line_of(ignored.front().c_str())},
                       s.what + ": " + join(ignored) + " not supported; ignored");
}

}  // namespace

/// Converts one tinyobjloader material. The mapping (MTL has no physically based model, so
/// these are conventions, the common ones where there is one):
/// - Kd -> base_color (clamped). No Kd: 1 with map_Kd (the texture unmodulated), else PTCR's
///   0.8 grey. map_Kd -> base_color_texture (sRGB).
/// - Ks -> specular layer: specular = luminance(Ks) clamped to [0,1], specular_color = Ks over
///   its largest component (the tint). Ks absent or black: no specular layer.
/// - Roughness: Pr when given, else from Ns by roughness_from_ns, else 1.
/// - Pm -> metallic, Ps -> sheen colour (grey, sheen roughness 0.5), Pc -> clearcoat,
///   Pcr -> clearcoat_roughness, all clamped to [0,1]. aniso/anisor are ignored.
/// - Ni -> ior when in [1, 5] (Ni < 1 or absurd values come from exporters writing 0 or
///   garbage; they are warned about and 1.5 kept).
/// - d, or Tr as 1 - d (tinyobjloader: d wins when both are given) -> alpha; alpha < 1 sets
///   alpha_mode Blend. Tr 1 alone (alpha 0) is taken as an exporter writing opacity into Tr,
///   with a warning, and left opaque.
/// - Ke -> emission (front side only). map_Ke -> emissive_texture (Ke 1 when only the map is
///   given). Without Ke, an ambient Ka above 1 is read as emission, as in Embree's
///   cornell_box.mtl, with a warning.
/// - Glass, i.e. transmission 1, thickness 1 (a solid that refracts), specular 1 (full
///   dielectric Fresnel), alpha 1, base colour = the Tf filter (white without one; Kd is
///   ignored), when the material is clearly glass:
///     illum 4, 6 or 7 (the spec's glass and refraction models), or
///     illum 5 (Fresnel ray-traced reflection) with Tf as a real filter or d < 1, or
///     Tf as a real filter together with Ni > 1,
///   where "a real filter" is a Tf (or Kt) that is neither black nor white: exporters such as
///   3ds Max write Tf 1 1 1 and Ni 1.5 on every opaque material.
/// - Textures: map_Pr and map_Pm are packed into the metallic-roughness texture (G and B);
///   map_d becomes the base colour texture's alpha (packed with map_Kd when the files differ)
///   with alpha_mode Mask (cut-outs), or Blend when d < 1 as well; norm -> normal_texture
///   (scale from -bm). map_Bump/bump is a height map in the spec and PTCR has no bump
///   mapping: it is used as a normal map only when its pixels look like one (mostly blue,
///   red and green around 0.5), or, when it cannot be decoded, when the statement has -bm
///   (Blender writes normal maps as `map_Bump -bm s file`) or the file name says normal/nrm;
///   otherwise it is ignored with a warning. map_Ka, map_Ks, map_Ns, map_Ps, disp and refl
///   are ignored with a warning. -s and -o become the texture transform, -clamp on selects
///   clamp-to-edge; other options are ignored.
MaterialDesc convert_material(const tinyobj::material_t& tm, const MtlInfo& info, TextureCache& tex,
                              Diagnostics& diag) {
    MaterialDesc m;
    m.name = tm.name;
    const MtlSource s{tm, info, tex, diag, "material '" + m.name + "'"};
    set_base_color(s, m);
    set_specular_and_factors(s, m);
    set_ior(s, m);
    set_emission(s, m);
    const bool glass = set_transparency_or_glass(s, m);
    report_anisotropy(s);
    set_base_color_texture(s, glass, m);
    set_metallic_roughness_texture(s, m);
    set_emissive_texture(s, m);
    set_normal_texture(s, m);
    report_ignored_maps(s);
    return m;
}

}  // namespace ptcr::obj
