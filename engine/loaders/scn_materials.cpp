// `.scn` materials: the second section's `albedo` lines become MaterialDescs, in file order
// (objects refer to them by index), with their textures (engine/loaders/scn_translator.h).
// What the seed's fields meant and how each maps is docs/history.md#materials and
// docs/history.md#textures.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include "engine/image.h"
#include "engine/loaders/scn_translator.h"
#include "engine/loaders/text_util.h"

namespace ptcr::scn {

namespace {

namespace fs = std::filesystem;

/// Glass absorbs by distance here instead of tinting at every interface: the seed's tint c^2
/// applied twice per pass matches Beer-Lambert over a chord of twice this distance.
constexpr float kGlassAttenuationDistance = 1.0f;

MaterialInputs material_inputs(const SeedMaterial& seed) {
    MaterialInputs in;
    const std::vector<double>& rgb = seed.rgb.values;
    const std::vector<double>& mer = seed.mer.values;
    in.colour = squared(to_vec3(rgb));
    in.opacity = std::clamp(static_cast<float>(rgb[3]), 0.0f, 1.0f);
    in.metal = std::clamp(static_cast<float>(mer[0]), 0.0f, 1.0f);
    in.emission = static_cast<float>(mer[1] * mer[1]);  // emission strength, squared (gamma 2)
    in.rough = std::clamp(static_cast<float>(mer[2]), 0.0f, 1.0f);  // GGX alpha = ro^2 in both
    in.tint_colour = squared(to_vec3(seed.tint));
    in.tint_strength = std::clamp(static_cast<float>(seed.tint[3]), 0.0f, 1.0f);
    in.rep = static_cast<float>(seed.rep);
    in.textured_rgb = seed.rgb.name != "0" && seed.rgb.solid != 1;  // solid: the constant rgb
    return in;
}

}  // namespace

/// `albedo type=T rgb=NAME,r,g,b,a,solid mer=NAME,metal,emission,rough,solid
/// nor=NAME,x,y,z,solid scl=S ir=IOR tint=r,g,b,strength alpha=0|1 check=0|1`, any order,
/// any left out.
void Translator::material(const MaterialStatement& st) {
    here_ = st.loc;
    if (st.keyword != "albedo") {
        error("expected a material line 'albedo type=... rgb=... mer=... nor=... scl=... ir=... "
              "tint=... alpha=... check=...'");
        return;
    }
    SeedMaterial seed;
    for (const Field& f : st.fields) material_field(f, seed);
    // Without a type the seed added no material (its pattern needed one conversion), so the
    // indices of the later materials do not advance.
    if (seed.type == -1) {
        error("material line without 'type=': ignored (material indices do not advance)");
        return;
    }
    if (seed.type < 0) seed.type = 0;  // reported; keep the index sequence intact

    MaterialDesc m;
    m.name = "material " + std::to_string(scene_.materials.size());
    const MaterialInputs in = material_inputs(seed);
    if (seed.type == 3 || seed.type == 4)
        light_material(seed, in, m);
    else
        surface_material(seed, in, m);
    if (seed.nor.name != "0" && seed.nor.solid != 1) {
        m.normal_texture = image_slot(seed.nor.name, in.rep);
        warning("normal map '" + seed.nor.name +
                "': PTCR 2.0 used an arbitrary tangent frame, we use the UV "
                "tangents, so its orientation differs");
    }
    if (seed.check_flag & ~1)
        warning("unknown bits in 'check=" + std::to_string(seed.check_flag) + "'");
    scene_.add_material(std::move(m));
}

void Translator::material_field(const Field& f, SeedMaterial& seed) {
    const std::string& key = f.key;
    const std::string& val = f.value;
    if (key == "type") {
        if (!text::parse_int(val, seed.type) || seed.type < 0 || seed.type > 4) {
            error("bad material 'type=" + val + "' (0 Mix, 1 GGX, 2 VNDF, 3 Light, 4 Dir. light)");
            seed.type = -2;
        }
    } else if (key == "rgb") {
        texture_field(f, 4, seed.rgb, true);
    } else if (key == "mer") {
        texture_field(f, 3, seed.mer, true);
    } else if (key == "nor") {
        texture_field(f, 3, seed.nor, false);
    } else if (key == "scl") {
        if (!text::parse_double(val, seed.rep)) error("bad 'scl=" + val + "'");
    } else if (key == "ir") {
        if (!text::parse_double(val, seed.ir) || seed.ir <= 0.0) {
            error("bad 'ir=" + val + "' (an IOR > 0)");
            seed.ir = 1.0;
        }
    } else if (key == "tint") {
        if (!text::parse_number_list(val, 4, seed.tint))
            error("bad 'tint=" + val + "' (expected r,g,b,strength)");
    } else if (key == "alpha") {
        if (!text::parse_int(val, seed.alpha_flag)) error("bad 'alpha=" + val + "'");
    } else if (key == "check") {
        if (!text::parse_int(val, seed.check_flag)) error("bad 'check=" + val + "'");
    } else {
        error("unknown material field '" + f.text + "'");
    }
}

/// `NAME,x1..xn,solid`. A malformed field is reported and leaves `tex` as it was, but for its
/// solid flag when only that is malformed and starts with an integer ("1x" leaves 1).
void Translator::texture_field(const Field& f, size_t numbers, SeedTexture& tex,
                               bool keep_values) {
    std::vector<std::string> parts = text::split(f.value, ',');
    bool ok = parts.size() == numbers + 2 && !parts[0].empty();
    std::vector<double> nums(numbers);
    for (size_t k = 0; ok && k < numbers; ++k) ok = text::parse_double(parts[k + 1], nums[k]);
    ok = ok && text::parse_int(parts.back(), tex.solid);
    if (!ok) {
        error("bad '" + f.key + "=" + f.value + "' (expected NAME," + std::to_string(numbers) +
              " numbers,solid)");
        return;
    }
    tex.name = parts[0];
    if (keep_values) tex.values = nums;
}

/// "Light" (type 3) emits only, on both sides; "Dir. light" (type 4) also falls off with the
/// cosine to the normal. Neither scatters.
void Translator::light_material(const SeedMaterial& seed, const MaterialInputs& in,
                                MaterialDesc& m) {
    m.base_color = Vec3(0.0f);
    m.emission = in.colour * in.emission;
    m.two_sided_emission = true;
    m.cosine_emission = seed.type == 4;
    if (in.tint_strength > 0.0f)
        warning("the grazing-angle tint of a light (tint strength " +
                text::format_g(in.tint_strength) + ") has no counterpart; ignored");
    if (in.textured_rgb) {
        m.emissive_texture = image_slot(seed.rgb.name, in.rep);
        m.emission = Vec3(in.emission);
    }
}

/// Mix (0), GGX (1) and VNDF (2): a metal / dielectric blend, glass or an alpha cutout when not
/// opaque (Mix only), emitting as well when the emission channel is set.
void Translator::surface_material(const SeedMaterial& seed, const MaterialInputs& in,
                                  MaterialDesc& m) {
    m.base_color = in.colour;
    m.metallic = in.metal;
    m.roughness = in.rough;
    // Mix takes a pure Lambert fast path when it is not metal and fully rough; otherwise its
    // non-metal lobe is a dielectric specular with F0 = 0.04 (IOR 1.5).
    bool lambert = seed.type == 0 && in.metal < 1e-4f && in.rough > 1.0f - 1e-4f;
    m.specular = lambert ? 0.0f : 1.0f;
    m.ior = 1.5f;
    // The seed's emission applied to every type: they emit and scatter, on both sides (it
    // flipped the normal toward the viewer).
    if (in.emission > 0.0f) {
        m.emission = in.colour * in.emission;
        m.two_sided_emission = true;
    }
    // Edge tint: the seed blends F toward tint^2 by (1-HoV)*tint.w; our f90 with the
    // strength folded in approximates it.
    if (in.tint_strength > 0.0f)
        m.edge_tint = glm::mix(Vec3(1.0f), in.tint_colour, in.tint_strength);
    if (seed.type == 0 && in.opacity < 1.0f) transparency(seed, in, m);
    base_color_texture(seed, in, m);
    if (seed.mer.name != "0" && seed.mer.solid != 1)
        warning("mer texture '" + seed.mer.name +
                "' (metal, emission, roughness channels) has no counterpart in "
                "our channel layout; using the constant values");
}

/// A Mix material that is not opaque (rgb.w < 1): with the alpha flag a straight pass-through
/// (an alpha cutout or coloured film), else glass, opaque with probability rgb.w.
void Translator::transparency(const SeedMaterial& seed, const MaterialInputs& in,
                              MaterialDesc& m) {
    if (seed.alpha_flag) {
        m.alpha = in.opacity;
        m.alpha_mode = AlphaMode::Blend;
        return;
    }
    m.transmission = 1.0f - in.opacity;
    m.thickness = 1.0f;  // > 0: a closed volume, not thin-walled
    m.ior = static_cast<float>(seed.ir);
    m.specular = 1.0f;
    m.metallic = 0.0f;
    if (in.opacity <= 0.0f) {
        // Clear glass: colour by absorption (white glass absorbs nothing).
        const Vec3& c = in.colour;
        bool white = c.x >= 1.0f && c.y >= 1.0f && c.z >= 1.0f;
        m.attenuation_color = c;
        m.attenuation_distance = white ? kInfinity : kGlassAttenuationDistance;
        m.base_color = Vec3(1.0f);
    }  // partly opaque: the base colour tints both the opaque and the glass part
}

/// The checker (check=1) or the rgb image, either replacing the base colour of a surface that
/// does not transmit.
void Translator::base_color_texture(const SeedMaterial& seed, const MaterialInputs& in,
                                    MaterialDesc& m) {
    if (seed.check_flag & 1) {
        // The seed's checker, sign(sin(rep*P.x) * sin(rep*P.y) * sin(rep*P.z)), picks rgb or
        // tint in world space; ours is in UV space (a square every pi/rep units -> rep/pi
        // squares per unit).
        TextureDesc t;
        t.name = m.name + " checker";
        t.kind = TextureDesc::Kind::Checker;
        t.checker_a = in.colour;
        t.checker_b = in.tint_colour;
        t.checker_scale = std::max(std::fabs(in.rep) / kPi, 1e-3f);
        m.base_color_texture.texture = scene_.add_texture(std::move(t));
        if (m.transmission <= 0.0f) m.base_color = Vec3(1.0f);
        warning(
            "checker: PTCR 2.0's is in world space, ours in texture (UV) space; the pattern "
            "differs");
    } else if (in.textured_rgb) {
        m.base_color_texture = image_slot(seed.rgb.name, in.rep);
        if (m.transmission <= 0.0f) m.base_color = Vec3(1.0f);
    }
}

/// The seed's texture search: NAME, NAME.jpg/.png/.gif/.tga, then the same under textures/,
/// relative to the .scn folder, then its parent (the seed's working folder).
std::optional<std::string> Translator::find_texture(const std::string& name) const {
    std::error_code ec;
    for (const fs::path& root : {dir_, dir_ / ".."}) {
        for (const fs::path& base : {root / name, root / "textures" / name}) {
            for (const char* ext : {"", ".jpg", ".png", ".gif", ".tga"}) {
                fs::path p = base;
                p += ext;
                if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
            }
        }
    }
    return std::nullopt;
}

/// A texture of the image NAME (loaded once; the missing-texture checker when it cannot be
/// found or read), sampled nearest-neighbour as the seed did, its UVs scaled by `rep`.
TextureSlot Translator::image_slot(const std::string& name, float rep) {
    TextureSlot slot;
    ImageId img = -1;
    auto it = image_cache_.find(name);
    if (it != image_cache_.end()) {
        img = it->second;
    } else {
        std::optional<std::string> p = find_texture(name);
        if (p) {
            ImageLoadResult r = load_image_file(*p);
            if (r.image)
                img = scene_.add_image(std::move(*r.image));
            else
                warning("texture '" + name + "' (" + *p + "): " + r.error +
                        "; using the missing-texture checker");
        } else {
            warning("texture '" + name +
                    "' not found (tried NAME, NAME.jpg/.png/.gif/.tga and textures/NAME...); "
                    "using the missing-texture checker");
        }
        if (img < 0) img = scene_.add_image(make_missing_texture_image(name));
        image_cache_[name] = img;
    }
    TextureDesc t;
    t.name = name;
    t.image = img;
    t.filter = FilterMode::Nearest;
    slot.texture = scene_.add_texture(std::move(t));
    slot.transform.scale = Vec2(rep);  // the seed's rep scales the UVs of all three textures
    return slot;
}

}  // namespace ptcr::scn
