// The native scene format's writer: the scene as readable JSON (keys in a fixed order, floats
// in their shortest exact form, number arrays packed), saved atomically.
#include <stb_image_write.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "engine/loaders/native_scene.h"
#include "engine/loaders/native_scene_internal.h"

namespace ptcr {

using namespace native;

namespace {

using ojson = nlohmann::ordered_json;  // the writer keeps keys in a readable order

/// A float as the double with the shortest decimal form that still converts back to exactly
/// this float ("0.725" rather than "0.7250000238418579"), for readable files.
ojson fnum(float f) {
    if (!std::isfinite(f)) return ojson(static_cast<double>(f));  // written as null: loud on load
    char buf[32];
    auto res = std::to_chars(buf, buf + sizeof(buf), f);
    double d = std::strtod(std::string(buf, res.ptr).c_str(), nullptr);
    return ojson(static_cast<float>(d) == f ? d : static_cast<double>(f));
}
template <int N>
ojson fvec(const glm::vec<N, float>& v) {
    ojson a = ojson::array();
    for (int i = 0; i < N; ++i) a.push_back(fnum(v[i]));
    return a;
}
ojson dvec(const Vec3d& v) { return ojson::array({v.x, v.y, v.z}); }
ojson matrix(const Mat4d& m) {
    ojson a = ojson::array();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) a.push_back(m[c][r]);
    return a;
}

/// How a file the scene refers to is stored: relative to the saved file's folder `dir`
/// (absolute when it has no relative form, e.g. on another drive), with '/' separators.
std::string stored_path(const std::string& file, const fs::path& dir) {
    std::error_code ec;
    fs::path abs = fs::absolute(fs::path(file), ec).lexically_normal();
    fs::path rel = abs.lexically_relative(dir);
    return (rel.empty() ? abs : rel).generic_string();
}

ojson write_slot(const TextureSlot& s) {
    ojson o;
    o["texture"] = s.texture;
    o["texcoord"] = s.texcoord;
    o["scale"] = fnum(s.scale);
    const TextureTransform def;
    if (s.transform.offset != def.offset || s.transform.rotation != def.rotation ||
        s.transform.scale != def.scale)
        o["transform"] = {{"offset", fvec(s.transform.offset)},
                          {"rotation", fnum(s.transform.rotation)},
                          {"scale", fvec(s.transform.scale)}};
    return o;
}

ojson write_material(const MaterialDesc& m) {
    ojson o;
    o["name"] = m.name;
    for (const auto& f : kMatVec3s) o[f.key] = fvec(m.*f.field);
    for (const auto& f : kMatFloats) o[f.key] = fnum(m.*f.field);
    for (const auto& f : kMatBools) o[f.key] = m.*f.field;
    o["alpha_mode"] = kAlphaModes[static_cast<int>(m.alpha_mode)];
    o["attenuation_distance"] =
        m.attenuation_distance == kInfinity ? ojson("infinity") : fnum(m.attenuation_distance);
    // Only the slots in use (or with non-default settings): most materials have none.
    const TextureSlot def;
    for (const TextureSlotInfo& f : kTextureSlots) {
        const TextureSlot& s = m.*f.member;
        if (s.present() || s.texcoord != def.texcoord || s.scale != def.scale ||
            s.transform.offset != def.transform.offset ||
            s.transform.rotation != def.transform.rotation ||
            s.transform.scale != def.transform.scale)
            o[f.key] = write_slot(s);
    }
    return o;
}

template <int N>
ojson flat(const std::vector<glm::vec<N, float>>& v) {
    ojson a = ojson::array();
    for (const auto& e : v)
        for (int i = 0; i < N; ++i) a.push_back(fnum(e[i]));
    return a;
}

ojson write_mesh(const MeshDesc& m, const fs::path& dir) {
    ojson o;
    o["name"] = m.name;
    std::error_code ec;
    if (!m.source.file.empty() && m.source.index >= 0 && fs::is_regular_file(m.source.file, ec)) {
        // An imported mesh whose model file is still there: refer to it instead of copying it.
        o["file"] = stored_path(m.source.file, dir);
        if (m.source.scene >= 0) o["scene"] = m.source.scene;
        o["mesh"] = m.source.index;
        return o;
    }
    o["positions"] = flat(m.positions);
    if (!m.normals.empty()) o["normals"] = flat(m.normals);
    if (!m.tangents.empty()) o["tangents"] = flat(m.tangents);
    if (!m.uvs.empty()) o["uvs"] = flat(m.uvs);
    if (!m.uvs1.empty()) o["uvs1"] = flat(m.uvs1);
    if (!m.colors.empty()) o["colors"] = flat(m.colors);
    o["indices"] = m.indices;
    return o;
}

void png_sink(void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(ctx);
    const auto* b = static_cast<const uint8_t*>(data);
    out->insert(out->end(), b, b + size);
}

ojson write_image(const Image& img, const fs::path& dir, std::string& warnings) {
    ojson o;
    std::error_code ec;
    if (!img.name.empty() && fs::is_regular_file(fs::path(img.name), ec)) {
        o["file"] = stored_path(img.name, dir);
        return o;
    }
    o["name"] = img.name;
    size_t expect = static_cast<size_t>(img.width) * static_cast<size_t>(img.height) *
                    static_cast<size_t>(img.channels);
    if (!img.is_float() && img.channels >= 1 && img.channels <= 4 && img.u8.size() == expect &&
        expect > 0) {
        std::vector<uint8_t> png;
        if (stbi_write_png_to_func(png_sink, &png, img.width, img.height, img.channels,
                                   img.u8.data(), img.width * img.channels)) {
            o["data"] = "data:image/png;base64," + base64_encode(png);
            return o;
        }
    }
    warnings += "image '" + img.name + "' has no file and cannot be embedded as PNG " +
                "(float or empty): stored as missing\n";
    o["missing"] = true;
    return o;
}

/// The image that only the background map uses, when it is the last one (so that leaving it
/// out of "images" shifts no texture's index), or -1.
int background_only_image(const SceneDesc& s) {
    const int bi = s.background.image;
    if (s.background.kind != BackgroundDesc::Kind::Map || bi < 0 || bi + 1 != int(s.images.size())) return -1;
    for (const TextureDesc& t : s.textures)
        if (t.image == bi) return -1;
    return bi;
}

void write_background_and_sun(ojson& root, const SceneDesc& s, const fs::path& dir) {
    const BackgroundDesc& b = s.background;
    ojson bg;
    bg["kind"] = kBackgroundKinds[static_cast<int>(b.kind)];
    bg["color"] = fvec(b.color);
    if (b.kind == BackgroundDesc::Kind::Map) bg["path"] = stored_path(b.path, dir);
    bg["intensity"] = fnum(b.intensity);
    bg["rotation_deg"] = fnum(b.rotation_deg);
    bg["turbidity"] = fnum(b.turbidity);
    bg["ground_albedo"] = fvec(b.ground_albedo);
    root["background"] = std::move(bg);
    const SunDesc& u = s.sun;
    root["sun"] = {{"enabled", u.enabled},
                   {"elevation_deg", fnum(u.elevation_deg)},
                   {"azimuth_deg", fnum(u.azimuth_deg)},
                   {"angular_diameter_deg", fnum(u.angular_diameter_deg)},
                   {"color", fvec(u.color)},
                   {"irradiance", fnum(u.irradiance)},
                   {"from_sky", u.from_sky}};
}

ojson write_scene(const SceneDesc& s, const fs::path& dir, std::string& warnings) {
    ojson root;
    root["ptcr"] = kVersion;
    root["name"] = s.name;
    root["settings"] = {{"spp", s.settings.spp},
                        {"max_bounces", s.settings.max_bounces},
                        {"roulette_depth", s.settings.roulette_depth},
                        {"sampler", kSamplers[static_cast<int>(s.settings.sampler)]},
                        {"width", s.settings.width},
                        {"height", s.settings.height}};
    write_background_and_sun(root, s, dir);
    root["fog"] = {{"enabled", s.fog.enabled},
                   {"sigma_a", fvec(s.fog.medium.sigma_a)},
                   {"sigma_s", fvec(s.fog.medium.sigma_s)},
                   {"g", fnum(s.fog.medium.g)}};
    ojson& cams = root["cameras"] = ojson::array();
    for (const CameraDesc& c : s.cameras)
        cams.push_back({{"name", c.name},
                        {"position", dvec(c.position)},
                        {"target", dvec(c.target)},
                        {"up", dvec(c.up)},
                        {"orthographic", c.orthographic},
                        {"ortho_height", c.ortho_height},
                        {"vfov_deg", c.vfov_deg},
                        {"aspect", c.aspect},
                        {"aperture_radius", c.aperture_radius},
                        {"fstop", c.fstop},
                        {"focus_distance", c.focus_distance}});
    ojson& lights = root["lights"] = ojson::array();
    for (const LightDesc& l : s.lights)
        lights.push_back({{"name", l.name},
                          {"kind", kLightKinds[static_cast<int>(l.kind)]},
                          {"color", fvec(l.color)},
                          {"intensity", fnum(l.intensity)},
                          {"range", fnum(l.range)},
                          {"inner_cone", fnum(l.inner_cone)},
                          {"outer_cone", fnum(l.outer_cone)},
                          {"transform", matrix(l.transform)}});
    ojson& objs = root["objects"] = ojson::array();
    for (const ObjectDesc& o : s.objects) {
        ojson j;
        j["name"] = o.name;
        j["shape"] = kShapes[static_cast<int>(o.shape)];
        if (o.mesh >= 0 || o.shape == ShapeKind::Mesh) j["mesh"] = o.mesh;
        j["material"] = o.material;
        j["transform"] = matrix(o.transform);
        j["visible"] = o.visible;
        objs.push_back(std::move(j));
    }
    ojson& mats = root["materials"] = ojson::array();
    for (const MaterialDesc& m : s.materials) mats.push_back(write_material(m));
    ojson& texs = root["textures"] = ojson::array();
    for (const TextureDesc& t : s.textures)
        texs.push_back({{"name", t.name},
                        {"kind", kTextureKinds[static_cast<int>(t.kind)]},
                        {"image", t.image},
                        {"wrap_s", kWrapModes[static_cast<int>(t.wrap_s)]},
                        {"wrap_t", kWrapModes[static_cast<int>(t.wrap_t)]},
                        {"filter", kFilterModes[static_cast<int>(t.filter)]},
                        {"checker_a", fvec(t.checker_a)},
                        {"checker_b", fvec(t.checker_b)},
                        {"checker_scale", fnum(t.checker_scale)}});
    ojson& imgs = root["images"] = ojson::array();
    const int env_image = background_only_image(s);  // saved as background.path instead
    for (size_t i = 0; i < s.images.size(); ++i)
        if (int(i) != env_image) imgs.push_back(write_image(s.images[i], dir, warnings));
    ojson& meshes = root["meshes"] = ojson::array();
    for (const MeshDesc& m : s.meshes) meshes.push_back(write_mesh(m, dir));
    return root;
}

std::string dump_value(const ojson& j) {
    return j.dump(-1, ' ', false, ojson::error_handler_t::replace);
}

/// Pretty printer: nlohmann's indented dump puts every array element on its own line, which
/// makes meshes unreadable; here arrays of numbers are packed, 12 values a line.
void pretty(const ojson& j, std::string& out, int indent, bool& non_finite) {
    std::string pad(static_cast<size_t>(indent) + 2, ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        size_t i = 0;
        for (auto it = j.begin(); it != j.end(); ++it, ++i) {
            out += pad + dump_value(ojson(it.key())) + ": ";
            pretty(it.value(), out, indent + 2, non_finite);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<size_t>(indent), ' ') + "}";
    } else if (j.is_array() && !j.empty()) {
        bool scalars = true;
        for (const auto& e : j) scalars = scalars && e.is_primitive();
        if (scalars && j.size() <= 16) {
            out += "[";
            for (size_t i = 0; i < j.size(); ++i) {
            out += i ? ", " : "";
            pretty(j[i], out, indent + 2, non_finite);
        }
            out += "]";
            return;
        }
        out += "[\n";
        for (size_t i = 0; i < j.size(); ++i) {
            bool line_start = !scalars || i % 12 == 0;
            if (line_start) out += pad;
            pretty(j[i], out, indent + 2, non_finite);
            bool last = i + 1 == j.size();
            out += last ? "\n" : (!scalars || i % 12 == 11) ? ",\n" : ", ";
        }
        out += std::string(static_cast<size_t>(indent), ' ') + "]";
    } else {
        // NaN and infinities would be dumped as null: the caller refuses to save them.
        non_finite = non_finite || j.is_null() ||
                     (j.is_number_float() && !std::isfinite(j.get<double>()));
        out += dump_value(j);
    }
}

}  // namespace

Failure save_native_scene(const SceneDesc& scene, const std::string& path,
                                             std::string* warnings) {
    std::string tmp = path + ".tmp";
    try {
        std::error_code ec;
        fs::path dir = fs::absolute(fs::path(path), ec).parent_path().lexically_normal();
        std::string notes;
        std::string text;
        bool non_finite = false;  // set by NaN and infinite numbers
        pretty(write_scene(scene, dir, notes), text, 0, non_finite);
        if (non_finite)
            return path + ": not saved: the scene holds a NaN or infinite number, which JSON "
                          "cannot store";
        text += "\n";
        if (warnings) *warnings += notes;
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            if (!out) return path + ": cannot write (cannot create " + tmp + ")";
            out.write(text.data(), static_cast<std::streamsize>(text.size()));
            out.close();
            if (!out) {
                fs::remove(tmp, ec);
                return path + ": cannot write (write to " + tmp + " failed)";
            }
        }
        // rename() replaces the target in one step: readers see the old file or the new one.
        fs::rename(tmp, path, ec);
        if (ec) {
            std::error_code ignored;
            fs::remove(tmp, ignored);
            return path + ": cannot write (" + ec.message() + ")";
        }
        return std::nullopt;
    } catch (const std::exception& e) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        return path + ": cannot write (" + e.what() + ")";
    }
}

}  // namespace ptcr
