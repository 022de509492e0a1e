// glTF materials, textures, samplers and images to MaterialDesc / TextureDesc / Image. glTF's
// own defaults are applied explicitly (MaterialDesc's defaults describe a plain diffuse).
// Images are decoded here, with the engine's decoders and limits, not by tinygltf; a missing
// or undecodable image is a warning and the magenta checkerboard, never a failed load.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/image.h"
#include "engine/loaders/gltf_internal.h"

namespace ptcr::gltf {

bool keep_encoded_image(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
    // Buffer-view images: tinygltf passes a pointer it has not bounds-checked; the importer
    // reads the view itself. URI images (data or file): keep the encoded bytes.
    if (image->bufferView >= 0 || !bytes || size <= 0) return true;
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

namespace {

using tinygltf::Value;

/// A finite number member of `obj`, or `def` (warning when present but unusable).
float number(Context& ctx, const Value& obj, const char* key, float def, const std::string& where) {
    const Value* v = member(obj, key);
    if (!v) return def;
    if (v->IsNumber() && std::isfinite(v->GetNumberAsDouble()))
        return static_cast<float>(v->GetNumberAsDouble());
    ctx.warning(where + "." + key + ": not a finite number; using the default");
    return def;
}

/// A member array of `N` finite numbers, or `def`.
template <int N>
glm::vec<N, float> numbers(Context& ctx, const Value& obj, const char* key, glm::vec<N, float> def,
                           const std::string& where) {
    const Value* v = member(obj, key);
    if (!v) return def;
    glm::vec<N, float> out = def;
    bool ok = v->IsArray() && v->ArrayLen() == static_cast<size_t>(N);
    for (int i = 0; ok && i < N; ++i) {
        const Value& e = v->Get(i);
        ok = e.IsNumber() && std::isfinite(e.GetNumberAsDouble());
        if (ok) out[i] = static_cast<float>(e.GetNumberAsDouble());
    }
    if (!ok) {
        ctx.warning(where + "." + key + ": expected " + std::to_string(N) +
                    " numbers; using the default");
        return def;
    }
    return out;
}

float finite_or(double v, float def) { return std::isfinite(v) ? static_cast<float>(v) : def; }

Vec3 vec3_or(const std::vector<double>& v, Vec3 def) {
    if (v.size() < 3) return def;
    return Vec3(finite_or(v[0], def.x), finite_or(v[1], def.y), finite_or(v[2], def.z));
}

std::string percent_decode(const std::string& s) {
    auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
            out.push_back(static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2])));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

ImageId image_id(Context& ctx, int index, const std::string& where) {
    const tinygltf::Model& m = ctx.model;
    if (index < 0 || static_cast<size_t>(index) >= m.images.size()) {
        ctx.warning(where + ": image " + std::to_string(index) + " does not exist; using the " +
                    "missing-texture image");
        return ctx.scene.add_image(make_missing_texture_image(ctx.file + ": " + where));
    }
    ImageId& cached = ctx.image_ids[static_cast<size_t>(index)];
    if (cached != Context::kUnset) return cached;
    const tinygltf::Image& img = m.images[static_cast<size_t>(index)];
    const std::string path = json_path("images", index);
    std::string label = ctx.file + ": " + path + (img.name.empty() ? "" : " '" + img.name + "'");
    ImageLoadResult r;
    if (img.bufferView >= 0) {
        std::string err;
        if (auto bytes = buffer_view_bytes(m, img.bufferView, path, &err))
            r = load_image_memory(bytes->data, bytes->size, label);
        else
            r.error = err;
    } else if (!img.uri.empty() && !tinygltf::IsDataURI(img.uri)) {
        // External file, resolved against the glTF file's folder.
        std::filesystem::path file = std::filesystem::path(percent_decode(img.uri));
        if (file.is_relative()) file = std::filesystem::path(ctx.base_dir) / file;
        label = file.lexically_normal().string();
        // tinygltf read the bytes when it found the file; otherwise let the loader say why.
        r = img.image.empty() ? load_image_file(label)
                              : load_image_memory(img.image.data(), img.image.size(), label);
    } else if (!img.image.empty()) {
        r = load_image_memory(img.image.data(), img.image.size(), label);
    } else {
        r.error = path + ": has no data";
    }
    if (r.image) {
        r.image->name = label;
        cached = ctx.scene.add_image(std::move(*r.image));
    } else {
        ctx.warning(
            path + (img.uri.empty() || tinygltf::IsDataURI(img.uri) ? "" : " ('" + img.uri + "')") +
            ": " + r.error + "; using the missing-texture image");
        cached = ctx.scene.add_image(make_missing_texture_image(label));
    }
    return cached;
}

WrapMode wrap_mode(Context& ctx, int v, const std::string& where) {
    switch (v) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT:
            return WrapMode::Repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return WrapMode::ClampToEdge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return WrapMode::MirroredRepeat;
        default:
            ctx.warning(where + ": unknown wrap mode " + std::to_string(v) + "; using REPEAT");
            return WrapMode::Repeat;
    }
}

TextureId texture_id(Context& ctx, int index, const std::string& where) {
    const tinygltf::Model& m = ctx.model;
    if (index < 0 || static_cast<size_t>(index) >= m.textures.size()) {
        ctx.warning(where + ".index: texture " + std::to_string(index) + " does not exist; " +
                    "texture ignored");
        return -1;
    }
    TextureId& cached = ctx.texture_ids[static_cast<size_t>(index)];
    if (cached != Context::kUnset) return cached;
    const tinygltf::Texture& t = m.textures[static_cast<size_t>(index)];
    const std::string path = json_path("textures", index);
    TextureDesc d;
    d.name = t.name.empty() ? path : t.name;
    int source = t.source;
    // Image-format extensions (EXT_texture_webp, KHR_texture_basisu, ...) name the source.
    for (const auto& [name, ext] : t.extensions)
        if (source < 0 && member(ext, "source")) source = integer(ext, "source", -1);
    d.image = image_id(ctx, source, path + ".source");
    if (t.sampler >= 0 && static_cast<size_t>(t.sampler) < m.samplers.size()) {
        const tinygltf::Sampler& s = m.samplers[static_cast<size_t>(t.sampler)];
        const std::string sp = json_path("samplers", t.sampler);
        d.wrap_s = wrap_mode(ctx, s.wrapS, sp + ".wrapS");
        d.wrap_t = wrap_mode(ctx, s.wrapT, sp + ".wrapT");
        d.filter = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ? FilterMode::Nearest
                                                                  : FilterMode::Linear;
    } else if (t.sampler >= 0) {
        ctx.warning(path + ".sampler: sampler " + std::to_string(t.sampler) + " does not exist; " +
                    "using repeat and linear filtering");
    }
    cached = ctx.scene.add_texture(std::move(d));
    return cached;
}

/// A texture reference: index, texCoord, KHR_texture_transform (whose texCoord overrides).
TextureSlot make_slot(Context& ctx, int index, int texcoord, float scale, const Value* transform,
                      const std::string& where) {
    TextureSlot s;
    if (index < 0) return s;
    s.texture = texture_id(ctx, index, where);
    if (s.texture < 0) return s;
    s.scale = scale;
    if (transform) {
        const std::string tw = where + ".extensions.KHR_texture_transform";
        s.transform.offset = numbers<2>(ctx, *transform, "offset", Vec2(0.0f), tw);
        s.transform.rotation = number(ctx, *transform, "rotation", 0.0f, tw);
        s.transform.scale = numbers<2>(ctx, *transform, "scale", Vec2(1.0f), tw);
        texcoord = integer(*transform, "texCoord", texcoord);
    }
    if (texcoord < 0 || texcoord > 1) {
        ctx.warning(where + ": TEXCOORD_" + std::to_string(texcoord) + " is not supported " +
                    "(only TEXCOORD_0 and TEXCOORD_1); using TEXCOORD_0");
        texcoord = 0;
    }
    s.texcoord = texcoord;
    return s;
}

TextureSlot slot(Context& ctx, const tinygltf::TextureInfo& t, const std::string& where) {
    return make_slot(ctx, t.index, t.texCoord, 1.0f,
                     find_extension(t.extensions, "KHR_texture_transform"), where);
}

/// A textureInfo object inside an extension (tinygltf leaves those as JSON values).
TextureSlot slot(Context& ctx, const Value& ext, const char* key, const std::string& where) {
    const Value* t = member(ext, key);
    if (!t) return {};
    const std::string w = where + "." + key;
    const Value* exts = member(*t, "extensions");
    return make_slot(ctx, integer(*t, "index", -1), integer(*t, "texCoord", 0),
                     number(ctx, *t, "scale", 1.0f, w),
                     exts ? member(*exts, "KHR_texture_transform") : nullptr, w);
}

MaterialDesc gltf_default_material() {
    MaterialDesc m;  // every field set, since MaterialDesc's defaults are not glTF's
    m.name = "glTF default";
    m.base_color = Vec3(1.0f);
    m.alpha = 1.0f;
    m.metallic = 1.0f;
    m.roughness = 1.0f;
    m.emission = Vec3(0.0f);
    m.alpha_mode = AlphaMode::Opaque;
    m.alpha_cutoff = 0.5f;
    m.double_sided = false;
    m.two_sided_emission = false;
    m.unlit = false;
    m.ior = 1.5f;
    m.specular = 1.0f;
    m.specular_color = Vec3(1.0f);
    m.transmission = 0.0f;
    m.thickness = 0.0f;
    m.attenuation_distance = kInfinity;
    m.attenuation_color = Vec3(1.0f);
    m.clearcoat = 0.0f;
    m.clearcoat_roughness = 0.0f;
    m.sheen_color = Vec3(0.0f);
    m.sheen_roughness = 0.0f;
    return m;
}

/// The KHR_materials_* extensions PTCR maps (others are reported once via extensionsUsed).
void apply_extensions(Context& ctx, const tinygltf::Material& g, const std::string& where,
                      MaterialDesc& m, float* emissive_strength) {
    for (const auto& [name, e] : g.extensions) {
        const std::string w = where + ".extensions." + name;
        if (name == "KHR_materials_emissive_strength") {
            *emissive_strength = std::max(0.0f, number(ctx, e, "emissiveStrength", 1.0f, w));
        } else if (name == "KHR_materials_ior") {
            m.ior = number(ctx, e, "ior", 1.5f, w);
            if (!(m.ior >= 1.0f)) {
                ctx.warning(w + ".ior: must be at least 1; using 1.5");
                m.ior = 1.5f;
            }
        } else if (name == "KHR_materials_specular") {
            m.specular = number(ctx, e, "specularFactor", 1.0f, w);
            m.specular_texture = slot(ctx, e, "specularTexture", w);
            m.specular_color = numbers<3>(ctx, e, "specularColorFactor", Vec3(1.0f), w);
            m.specular_color_texture = slot(ctx, e, "specularColorTexture", w);
        } else if (name == "KHR_materials_transmission") {
            m.transmission = number(ctx, e, "transmissionFactor", 0.0f, w);
            m.transmission_texture = slot(ctx, e, "transmissionTexture", w);
        } else if (name == "KHR_materials_volume") {
            m.thickness = std::max(0.0f, number(ctx, e, "thicknessFactor", 0.0f, w));
            m.thickness_texture = slot(ctx, e, "thicknessTexture", w);
            m.attenuation_distance = number(ctx, e, "attenuationDistance", kInfinity, w);
            if (!(m.attenuation_distance > 0.0f)) {
                ctx.warning(w + ".attenuationDistance: must be positive; using infinity");
                m.attenuation_distance = kInfinity;
            }
            m.attenuation_color = numbers<3>(ctx, e, "attenuationColor", Vec3(1.0f), w);
        } else if (name == "KHR_materials_clearcoat") {
            m.clearcoat = number(ctx, e, "clearcoatFactor", 0.0f, w);
            m.clearcoat_texture = slot(ctx, e, "clearcoatTexture", w);
            m.clearcoat_roughness = number(ctx, e, "clearcoatRoughnessFactor", 0.0f, w);
            m.clearcoat_roughness_texture = slot(ctx, e, "clearcoatRoughnessTexture", w);
            m.clearcoat_normal_texture = slot(ctx, e, "clearcoatNormalTexture", w);
        } else if (name == "KHR_materials_sheen") {
            m.sheen_color = numbers<3>(ctx, e, "sheenColorFactor", Vec3(0.0f), w);
            m.sheen_color_texture = slot(ctx, e, "sheenColorTexture", w);
            m.sheen_roughness = number(ctx, e, "sheenRoughnessFactor", 0.0f, w);
            m.sheen_roughness_texture = slot(ctx, e, "sheenRoughnessTexture", w);
        } else if (name == "KHR_materials_unlit") {
            m.unlit = true;
        }
    }
}

MaterialDesc convert_material(Context& ctx, int index) {
    const tinygltf::Material& g = ctx.model.materials[static_cast<size_t>(index)];
    const std::string where = json_path("materials", index);
    MaterialDesc m = gltf_default_material();
    m.name = g.name.empty() ? where : g.name;
    const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
    const std::string pw = where + ".pbrMetallicRoughness";
    if (pbr.baseColorFactor.size() == 4) {
        m.base_color = vec3_or(pbr.baseColorFactor, Vec3(1.0f));
        m.alpha = finite_or(pbr.baseColorFactor[3], 1.0f);
    }
    m.base_color_texture = slot(ctx, pbr.baseColorTexture, pw + ".baseColorTexture");
    m.metallic = std::clamp(finite_or(pbr.metallicFactor, 1.0f), 0.0f, 1.0f);
    m.roughness = std::clamp(finite_or(pbr.roughnessFactor, 1.0f), 0.0f, 1.0f);
    m.metallic_roughness_texture =
        slot(ctx, pbr.metallicRoughnessTexture, pw + ".metallicRoughnessTexture");
    const auto& nt = g.normalTexture;
    m.normal_texture =
        make_slot(ctx, nt.index, nt.texCoord, finite_or(nt.scale, 1.0f),
                  find_extension(nt.extensions, "KHR_texture_transform"), where + ".normalTexture");
    const auto& ot = g.occlusionTexture;
    m.occlusion_texture = make_slot(ctx, ot.index, ot.texCoord, finite_or(ot.strength, 1.0f),
                                    find_extension(ot.extensions, "KHR_texture_transform"),
                                    where + ".occlusionTexture");
    m.emissive_texture = slot(ctx, g.emissiveTexture, where + ".emissiveTexture");
    float strength = 1.0f;
    apply_extensions(ctx, g, where, m, &strength);
    m.emission = vec3_or(g.emissiveFactor, Vec3(0.0f)) * strength;
    if (g.alphaMode == "MASK")
        m.alpha_mode = AlphaMode::Mask;
    else if (g.alphaMode == "BLEND")
        m.alpha_mode = AlphaMode::Blend;
    else if (g.alphaMode != "OPAQUE" && !g.alphaMode.empty())
        ctx.warning(where + ".alphaMode: unknown mode '" + g.alphaMode + "'; using OPAQUE");
    m.alpha_cutoff = finite_or(g.alphaCutoff, 0.5f);
    m.double_sided = g.doubleSided;
    m.two_sided_emission = g.doubleSided;  // a double-sided surface shows its emission both ways
    return m;
}

}  // namespace

int normal_map_uv_set(const MaterialDesc& m) {
    if (m.normal_texture.present()) return m.normal_texture.texcoord;
    if (m.clearcoat_normal_texture.present()) return m.clearcoat_normal_texture.texcoord;
    return -1;
}

MaterialId material_id(Context& ctx, int index, const std::string& where) {
    if (index >= 0 && static_cast<size_t>(index) < ctx.model.materials.size()) {
        MaterialId& cached = ctx.material_ids[static_cast<size_t>(index)];
        if (cached == Context::kUnset)
            cached = ctx.scene.add_material(convert_material(ctx, index));
        return cached;
    }
    if (index != -1)
        ctx.warning(where + ": material " + std::to_string(index) + " does not exist; using " +
                    "the glTF default material");
    if (ctx.default_material < 0)
        ctx.default_material = ctx.scene.add_material(gltf_default_material());
    return ctx.default_material;
}

}  // namespace ptcr::gltf
