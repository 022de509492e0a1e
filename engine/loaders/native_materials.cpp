// Native scene format, reading images, textures and materials (texture slots included).
#include <string>
#include <vector>

#include "engine/image.h"
#include "engine/loaders/native_scene_internal.h"

namespace ptcr::native {

namespace {

void read_slot(Reader& rd, const json& o, const std::string& p, const char* key, TextureSlot& s,
               size_t textures) {
    const json* v = Reader::member(o, key);
    if (!v) return;
    std::string kp = child(p, key);
    if (!rd.is_object(*v, kp)) return;
    static const char* const known[] = {"texture", "texcoord", "scale", "transform"};
    rd.check_keys(*v, kp, known);
    rd.get_index(*v, kp, "texture", s.texture, textures, "texture");
    rd.get_int(*v, kp, "texcoord", s.texcoord, 0, 1);
    rd.get(*v, kp, "scale", s.scale);
    if (const json* t = Reader::member(*v, "transform")) {
        std::string tp = child(kp, "transform");
        if (!rd.is_object(*t, tp)) return;
        static const char* const tknown[] = {"offset", "rotation", "scale"};
        rd.check_keys(*t, tp, tknown);
        rd.get_vec(*t, tp, "offset", s.transform.offset);
        rd.get(*t, tp, "rotation", s.transform.rotation);
        rd.get_vec(*t, tp, "scale", s.transform.scale);
    }
}

}  // namespace

MaterialDesc read_material(Reader& rd, const json& o, const std::string& p, size_t textures) {
    MaterialDesc m;
    static const std::vector<const char*> known_list = [] {
        std::vector<const char*> k = {"name", "alpha_mode", "attenuation_distance"};
        for (const auto& f : kMatFloats) k.push_back(f.key);
        for (const auto& f : kMatVec3s) k.push_back(f.key);
        for (const auto& f : kMatBools) k.push_back(f.key);
        for (const TextureSlotInfo& f : kTextureSlots) k.push_back(f.key);
        return k;
    }();
    rd.check_keys(o, p, known_list);
    rd.get(o, p, "name", m.name);
    for (const auto& f : kMatFloats) rd.get(o, p, f.key, m.*f.field);
    for (const auto& f : kMatVec3s) rd.get_vec(o, p, f.key, m.*f.field);
    for (const auto& f : kMatBools) rd.get(o, p, f.key, m.*f.field);
    for (const TextureSlotInfo& f : kTextureSlots) read_slot(rd, o, p, f.key, m.*f.member, textures);
    int mode = static_cast<int>(m.alpha_mode);
    rd.get_enum(o, p, "alpha_mode", mode, kAlphaModes);
    m.alpha_mode = static_cast<AlphaMode>(mode);
    // JSON has no infinity: the default (no attenuation) is the string "infinity".
    if (const json* v = Reader::member(o, "attenuation_distance")) {
        if (v->is_string() && v->get<std::string>() == "infinity")
            m.attenuation_distance = kInfinity;
        else
            rd.get(o, p, "attenuation_distance", m.attenuation_distance);
    }
    check_medium(rd, o, p, "interior_scattering", m.interior_scattering, "interior_g", m.interior_g);
    return m;
}

std::optional<Image> read_image(Reader& rd, const json& o, const std::string& p,
                                const fs::path& dir) {
    static const char* const known[] = {"name", "file", "data", "missing"};
    rd.check_keys(o, p, known);
    std::string name, file, data;
    rd.get(o, p, "name", name);
    rd.get(o, p, "file", file);
    rd.get(o, p, "data", data);
    ImageLoadResult r;
    if (!file.empty()) {
        name = (dir / fs::path(file)).lexically_normal().string();
        r = load_image_file(name);
    } else if (!data.empty()) {
        const std::string prefix = "data:image/png;base64,";
        std::optional<std::vector<uint8_t>> bytes;
        if (data.rfind(prefix, 0) == 0) bytes = base64_decode(data.substr(prefix.size()));
        if (!bytes) r.error = "not a base64 PNG data URI (data:image/png;base64,...)";
        else r = load_image_memory(bytes->data(), bytes->size(), name);
    } else {
        r.error = "no image data (stored as missing, or neither \"file\" nor \"data\" given)";
    }
    if (!r.image) {
        rd.warning(p, r.error + ": using the missing-texture checkerboard");
        r.image = make_missing_texture_image(name);
    }
    r.image->name = name;
    return r.image;
}

TextureDesc read_texture(Reader& rd, const json& o, const std::string& p, size_t images) {
    static const char* const known[] = {"name", "kind", "image", "wrap_s", "wrap_t", "filter",
                                        "checker_a", "checker_b", "checker_scale"};
    rd.check_keys(o, p, known);
    TextureDesc t;
    rd.get(o, p, "name", t.name);
    int kind = static_cast<int>(t.kind), ws = static_cast<int>(t.wrap_s),
        wt = static_cast<int>(t.wrap_t), f = static_cast<int>(t.filter);
    rd.get_enum(o, p, "kind", kind, kTextureKinds);
    rd.get_enum(o, p, "wrap_s", ws, kWrapModes);
    rd.get_enum(o, p, "wrap_t", wt, kWrapModes);
    rd.get_enum(o, p, "filter", f, kFilterModes);
    t.kind = static_cast<TextureDesc::Kind>(kind);
    t.wrap_s = static_cast<WrapMode>(ws);
    t.wrap_t = static_cast<WrapMode>(wt);
    t.filter = static_cast<FilterMode>(f);
    rd.get_index(o, p, "image", t.image, images, "image");
    rd.get_vec(o, p, "checker_a", t.checker_a);
    rd.get_vec(o, p, "checker_b", t.checker_b);
    rd.get(o, p, "checker_scale", t.checker_scale);
    return t;
}

}  // namespace ptcr::native
