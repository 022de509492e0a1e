#include "engine/loaders/native_scene.h"

#include <stb_image_write.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/background.h"
#include "engine/loaders/gltf_loader.h"
#include "engine/loaders/obj_loader.h"

namespace ptcr {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;  // the writer keeps keys in a readable order

constexpr int kVersion = 1;

// --- Field tables, shared by the reader and the writer so the two cannot drift apart ------

struct MatFloat { const char* key; float MaterialDesc::*field; };
struct MatVec3 { const char* key; Vec3 MaterialDesc::*field; };
struct MatBool { const char* key; bool MaterialDesc::*field; };
struct MatSlot { const char* key; TextureSlot MaterialDesc::*field; };

const MatFloat kMatFloats[] = {
    {"alpha", &MaterialDesc::alpha},
    {"metallic", &MaterialDesc::metallic},
    {"roughness", &MaterialDesc::roughness},
    {"alpha_cutoff", &MaterialDesc::alpha_cutoff},
    {"ior", &MaterialDesc::ior},
    {"specular", &MaterialDesc::specular},
    {"transmission", &MaterialDesc::transmission},
    {"thickness", &MaterialDesc::thickness},
    {"clearcoat", &MaterialDesc::clearcoat},
    {"clearcoat_roughness", &MaterialDesc::clearcoat_roughness},
    {"sheen_roughness", &MaterialDesc::sheen_roughness},
    {"interior_g", &MaterialDesc::interior_g},
};
const MatVec3 kMatVec3s[] = {
    {"base_color", &MaterialDesc::base_color},
    {"emission", &MaterialDesc::emission},
    {"edge_tint", &MaterialDesc::edge_tint},
    {"specular_color", &MaterialDesc::specular_color},
    {"attenuation_color", &MaterialDesc::attenuation_color},
    {"sheen_color", &MaterialDesc::sheen_color},
    {"interior_scattering", &MaterialDesc::interior_scattering},
};
const MatBool kMatBools[] = {
    {"two_sided_emission", &MaterialDesc::two_sided_emission},
    {"cosine_emission", &MaterialDesc::cosine_emission},
    {"double_sided", &MaterialDesc::double_sided},
    {"unlit", &MaterialDesc::unlit},
};
const MatSlot kMatSlots[] = {
    {"base_color_texture", &MaterialDesc::base_color_texture},
    {"metallic_roughness_texture", &MaterialDesc::metallic_roughness_texture},
    {"normal_texture", &MaterialDesc::normal_texture},
    {"occlusion_texture", &MaterialDesc::occlusion_texture},
    {"emissive_texture", &MaterialDesc::emissive_texture},
    {"specular_texture", &MaterialDesc::specular_texture},
    {"specular_color_texture", &MaterialDesc::specular_color_texture},
    {"transmission_texture", &MaterialDesc::transmission_texture},
    {"thickness_texture", &MaterialDesc::thickness_texture},
    {"clearcoat_texture", &MaterialDesc::clearcoat_texture},
    {"clearcoat_roughness_texture", &MaterialDesc::clearcoat_roughness_texture},
    {"clearcoat_normal_texture", &MaterialDesc::clearcoat_normal_texture},
    {"sheen_color_texture", &MaterialDesc::sheen_color_texture},
    {"sheen_roughness_texture", &MaterialDesc::sheen_roughness_texture},
};

const char* const kAlphaModes[] = {"opaque", "mask", "blend"};
const char* const kShapes[] = {"mesh", "sphere", "quad", "box"};
const char* const kLightKinds[] = {"point", "spot", "directional"};
const char* const kTextureKinds[] = {"image", "checker"};
const char* const kWrapModes[] = {"repeat", "clamp_to_edge", "mirrored_repeat"};
const char* const kFilterModes[] = {"nearest", "linear"};
const char* const kSamplers[] = {"independent", "sobol"};
const char* const kBackgroundKinds[] = {"constant", "map", "sky"};

// --- Base64 (images without a file are embedded as PNG data URIs) -----------------------

const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64_encode(const std::vector<uint8_t>& in) {
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    for (size_t i = 0; i < in.size(); i += 3) {
        uint32_t v = uint32_t(in[i]) << 16;
        if (i + 1 < in.size()) v |= uint32_t(in[i + 1]) << 8;
        if (i + 2 < in.size()) v |= in[i + 2];
        out += kB64[(v >> 18) & 63];
        out += kB64[(v >> 12) & 63];
        out += i + 1 < in.size() ? kB64[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? kB64[v & 63] : '=';
    }
    return out;
}

std::optional<std::vector<uint8_t>> base64_decode(const std::string& in) {
    std::vector<uint8_t> out;
    uint32_t acc = 0;
    int bits = 0;
    for (char c : in) {
        if (c == '=') break;
        const char* p = std::char_traits<char>::find(kB64, 64, c);
        if (!p) return std::nullopt;
        acc = (acc << 6) | static_cast<uint32_t>(p - kB64);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<uint8_t>((acc >> bits) & 0xFF));
        }
    }
    return out;
}

// --- Lines of keys ----------------------------------------------------------------------

std::string child(const std::string& ptr, const std::string& key) { return ptr + "/" + key; }
std::string child(const std::string& ptr, size_t index) {
    return ptr + "/" + std::to_string(index);
}

/// "/objects/3/material" -> "objects[3].material", for messages.
std::string display(const std::string& ptr) {
    std::string out;
    size_t i = 0;
    while (i < ptr.size()) {
        size_t j = ptr.find('/', i + 1);
        std::string seg = ptr.substr(i + 1, j == std::string::npos ? std::string::npos : j - i - 1);
        bool numeric = !seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos;
        out += numeric ? "[" + seg + "]" : (out.empty() ? "" : ".") + seg;
        if (j == std::string::npos) break;
        i = j;
    }
    return out.empty() ? "(top level)" : out;
}

/// Maps JSON paths to 1-based lines: the line of each object key, and of each array element
/// that is itself an object or array. nlohmann reports no positions for valid documents, so
/// this re-scans the (already validated) text. Iterative: nesting depth cannot overflow it.
class LineMap {
  public:
    explicit LineMap(const std::string& text) {
        struct Frame { std::string ptr; bool array; size_t index; std::string key; };
        std::vector<Frame> stack;
        int line = 1;
        size_t i = 0, n = text.size();
        auto read_string = [&]() {  // at the opening quote; keys keep their escapes raw
            std::string s;
            for (++i; i < n && text[i] != '"'; ++i) {
                if (text[i] == '\\' && i + 1 < n) s += text[i++];
                s += text[i];
            }
            ++i;
            return s;
        };
        while (i < n) {
            char c = text[i];
            if (c == '\n') { ++line; ++i; continue; }
            if (c == ' ' || c == '\t' || c == '\r' || c == ':') { ++i; continue; }
            if (c == ',') {
                if (!stack.empty() && stack.back().array) ++stack.back().index;
                ++i;
                continue;
            }
            if (c == '}' || c == ']') {
                if (!stack.empty()) stack.pop_back();
                ++i;
                continue;
            }
            Frame* top = stack.empty() ? nullptr : &stack.back();
            if (top && !top->array && top->key.empty() && c == '"') {  // a key
                top->key = read_string();
                lines_[child(top->ptr, top->key)] = line;
                continue;
            }
            std::string ptr;  // the path of the value starting here
            if (top) ptr = top->array ? child(top->ptr, top->index) : child(top->ptr, top->key);
            if (top && !top->array) top->key.clear();  // next string in this object is a key
            if (c == '{' || c == '[') {
                if (top && top->array) lines_[ptr] = line;
                stack.push_back({ptr, c == '[', 0, {}});
                ++i;
            } else if (c == '"') {
                read_string();
            } else {
                const std::string_view ends(",]} \t\r\n");
                while (i < n && ends.find(text[i]) == std::string_view::npos) ++i;
            }
        }
    }
    /// The line of `ptr`, else of its nearest recorded ancestor, else 0.
    int line(std::string ptr) const {
        for (;;) {
            auto it = lines_.find(ptr);
            if (it != lines_.end()) return it->second;
            size_t slash = ptr.rfind('/');
            if (slash == std::string::npos || ptr.empty()) return 0;
            ptr.resize(slash);
        }
    }

  private:
    std::map<std::string, int> lines_;
};

// --- Reader -----------------------------------------------------------------------------

class Reader {
  public:
    Reader(std::string file, const std::string& text, Diagnostics& d)
        : file_(std::move(file)), lines_(text), diag_(d) {}

    FileLoc at(const std::string& ptr) const { return {file_, lines_.line(ptr)}; }
    void error(const std::string& ptr, const std::string& msg) {
        diag_.error(at(ptr), display(ptr) + ": " + msg);
    }
    void warning(const std::string& ptr, const std::string& msg) {
        diag_.warning(at(ptr), display(ptr) + ": " + msg);
    }
    const std::string& file() const { return file_; }
    Diagnostics& diag() { return diag_; }

    /// Warns about every key of `obj` not in `known` (typos would otherwise pass silently).
    template <size_t N>
    void check_keys(const json& obj, const std::string& ptr, const char* const (&known)[N]) {
        for (const auto& [key, value] : obj.items()) {
            bool ok = false;
            for (const char* k : known) ok = ok || key == k;
            if (!ok) warning(child(ptr, key), "unknown key '" + key + "' (ignored)");
        }
    }
    bool is_object(const json& j, const std::string& ptr) {
        if (j.is_object()) return true;
        error(ptr, std::string("expected an object, found ") + j.type_name());
        return false;
    }
    /// obj[key] or null when absent.
    static const json* member(const json& obj, const char* key) {
        auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }

    bool number(const json& v, const std::string& p, double& out) {
        if (!v.is_number()) {
            error(p, std::string("expected a number, found ") + v.type_name());
            return false;
        }
        out = v.get<double>();
        if (!std::isfinite(out)) {
            error(p, "not a finite number");
            return false;
        }
        return true;
    }
    bool number_f(const json& v, const std::string& p, float& out) {
        double d = 0.0;
        if (!number(v, p, d)) return false;
        if (std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max())) {
            error(p, "number out of range (" + v.dump() + ")");
            return false;
        }
        out = static_cast<float>(d);
        return true;
    }
    void get(const json& o, const std::string& p, const char* key, float& out) {
        if (const json* v = member(o, key)) number_f(*v, child(p, key), out);
    }
    void get(const json& o, const std::string& p, const char* key, double& out) {
        if (const json* v = member(o, key)) number(*v, child(p, key), out);
    }
    void get(const json& o, const std::string& p, const char* key, bool& out) {
        const json* v = member(o, key);
        if (!v) return;
        if (v->is_boolean()) out = v->get<bool>();
        else error(child(p, key), std::string("expected true or false, found ") + v->type_name());
    }
    void get(const json& o, const std::string& p, const char* key, std::string& out) {
        const json* v = member(o, key);
        if (!v) return;
        if (v->is_string()) out = v->get<std::string>();
        else error(child(p, key), std::string("expected a string, found ") + v->type_name());
    }
    void get_int(const json& o, const std::string& p, const char* key, int& out, int lo, int hi) {
        const json* v = member(o, key);
        if (!v) return;
        std::string kp = child(p, key);
        double d = 0.0;
        if (!number(*v, kp, d)) return;
        if (d != std::floor(d)) return error(kp, "expected an integer, found " + v->dump());
        if (d < lo || d > hi)
            return error(kp, v->dump() + " is out of range [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "]");
        out = static_cast<int>(d);
    }
    /// An index into an array of `count` entries (`what` names it), or -1 for none.
    void get_index(const json& o, const std::string& p, const char* key, int& out, size_t count,
                   const char* what) {
        const json* v = member(o, key);
        if (!v) return;
        std::string kp = child(p, key);
        double d = 0.0;
        if (!number(*v, kp, d)) return;
        if (d != std::floor(d) || d < -1.0 || d >= static_cast<double>(count))
            return error(kp, "index " + v->dump() + " out of range: there " +
                                 (count == 1 ? "is 1 " : "are " + std::to_string(count) + " ") +
                                 what + (count == 1 ? "" : "s") + " (-1 means none)");
        out = static_cast<int>(d);
    }
    template <size_t N>
    void get_enum(const json& o, const std::string& p, const char* key, int& out,
                  const char* const (&names)[N]) {
        const json* v = member(o, key);
        if (!v) return;
        std::string list;
        for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
        if (v->is_string())
            for (size_t i = 0; i < N; ++i)
                if (v->get<std::string>() == names[i]) {
                    out = static_cast<int>(i);
                    return;
                }
        error(child(p, key), "expected one of " + list + ", found " + v->dump());
    }
    /// A fixed-size array of numbers (vectors).
    template <typename T, int N>
    void get_vec(const json& o, const std::string& p, const char* key, glm::vec<N, T>& out) {
        const json* v = member(o, key);
        if (!v) return;
        std::string kp = child(p, key);
        if (!v->is_array() || v->size() != static_cast<size_t>(N))
            return error(kp, "expected an array of " + std::to_string(N) + " numbers");
        glm::vec<N, T> r(T(0));
        for (int i = 0; i < N; ++i) {
            double d = 0.0;
            if (!number((*v)[static_cast<size_t>(i)], kp, d)) return;
            if constexpr (std::is_same_v<T, float>) {
                if (std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max()))
                    return error(kp, "number out of range");
            }
            r[i] = static_cast<T>(d);
        }
        out = r;
    }
    /// A flat array of floats whose length is a multiple of `components`.
    bool float_array(const json& o, const std::string& p, const char* key, int components,
                     std::vector<float>& out) {
        const json* v = member(o, key);
        if (!v) return true;
        std::string kp = child(p, key);
        if (!v->is_array() || v->size() % static_cast<size_t>(components) != 0) {
            error(kp, "expected a flat array of numbers, " + std::to_string(components) +
                          " per vertex");
            return false;
        }
        out.resize(v->size());
        for (size_t i = 0; i < v->size(); ++i) {
            const json& e = (*v)[i];
            double d = e.is_number() ? e.get<double>() : std::nan("");
            if (!std::isfinite(d) ||
                std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max())) {
                error(kp, "element " + std::to_string(i) + " is not a finite number (" +
                              e.dump() + ")");
                return false;
            }
            out[i] = static_cast<float>(d);
        }
        return true;
    }
    /// A transform: 16 numbers (column-major) or {translation, rotation_deg, scale}.
    void get_transform(const json& o, const std::string& p, const char* key, Mat4d& out) {
        const json* v = member(o, key);
        if (!v) return;
        std::string kp = child(p, key);
        if (v->is_object()) {
            Vec3d t(0.0), r(0.0), s(1.0);
            get_vec(*v, kp, "translation", t);
            get_vec(*v, kp, "rotation_deg", r);
            get_vec(*v, kp, "scale", s);
            static const char* const known[] = {"translation", "rotation_deg", "scale"};
            check_keys(*v, kp, known);
            out = compose_trs(t, r, s);
            return;
        }
        if (!v->is_array() || v->size() != 16)
            return error(kp, "expected 16 numbers (column-major) or "
                             "{translation, rotation_deg, scale}");
        Mat4d m(1.0);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                double d = 0.0;
                if (!number((*v)[static_cast<size_t>(c * 4 + r)], kp, d)) return;
                m[c][r] = d;
            }
        out = m;
    }

  private:
    std::string file_;
    LineMap lines_;
    Diagnostics& diag_;
};

/// An array member of the top level (absent = empty), or null after an error.
const json* top_array(Reader& rd, const json& root, const char* key) {
    static const json kEmpty = json::array();
    const json* v = Reader::member(root, key);
    if (!v) return &kEmpty;
    if (!v->is_array()) {
        rd.error(child("", key), std::string("expected an array, found ") + v->type_name());
        return nullptr;
    }
    return v;
}

/// Medium coefficients must be >= 0 and the Henyey-Greenstein g inside (-1, 1).
void check_medium(Reader& rd, const json& o, const std::string& p, const char* sigma_key,
                  const Vec3& sigma, const char* g_key, float g) {
    if (Reader::member(o, sigma_key) && !(std::fmin(sigma.x, std::fmin(sigma.y, sigma.z)) >= 0.0f))
        rd.error(child(p, sigma_key), "medium coefficients must be >= 0 (per unit length)");
    if (Reader::member(o, g_key) && !(std::fabs(g) < 1.0f))
        rd.error(child(p, g_key), "the phase asymmetry g must be in (-1, 1)");
}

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

MaterialDesc read_material(Reader& rd, const json& o, const std::string& p, size_t textures) {
    MaterialDesc m;
    static const std::vector<const char*> known_list = [] {
        std::vector<const char*> k = {"name", "alpha_mode", "attenuation_distance"};
        for (const auto& f : kMatFloats) k.push_back(f.key);
        for (const auto& f : kMatVec3s) k.push_back(f.key);
        for (const auto& f : kMatBools) k.push_back(f.key);
        for (const auto& f : kMatSlots) k.push_back(f.key);
        return k;
    }();
    for (const auto& [key, value] : o.items()) {
        bool ok = false;
        for (const char* k : known_list) ok = ok || key == k;
        if (!ok) rd.warning(child(p, key), "unknown key '" + key + "' (ignored)");
    }
    rd.get(o, p, "name", m.name);
    for (const auto& f : kMatFloats) rd.get(o, p, f.key, m.*f.field);
    for (const auto& f : kMatVec3s) rd.get_vec(o, p, f.key, m.*f.field);
    for (const auto& f : kMatBools) rd.get(o, p, f.key, m.*f.field);
    for (const auto& f : kMatSlots) read_slot(rd, o, p, f.key, m.*f.field, textures);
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

std::optional<MeshDesc> read_mesh(Reader& rd, const json& o, const std::string& p) {
    static const char* const known[] = {"name", "positions", "normals", "tangents", "uvs",
                                        "uvs1", "colors", "indices"};
    rd.check_keys(o, p, known);
    MeshDesc m;
    rd.get(o, p, "name", m.name);
    std::vector<float> pos, nrm, tan, uv, uv1, col;
    bool ok = rd.float_array(o, p, "positions", 3, pos) & rd.float_array(o, p, "normals", 3, nrm) &
              rd.float_array(o, p, "tangents", 4, tan) & rd.float_array(o, p, "uvs", 2, uv) &
              rd.float_array(o, p, "uvs1", 2, uv1) & rd.float_array(o, p, "colors", 4, col);
    if (!ok) return std::nullopt;
    size_t n = pos.size() / 3;
    auto check = [&](const char* key, const std::vector<float>& a, size_t comps) {
        if (a.empty() || a.size() / comps == n) return true;
        rd.error(child(p, key), std::to_string(a.size() / comps) + " values for " +
                                    std::to_string(n) + " vertices");
        return false;
    };
    if (!(check("normals", nrm, 3) & check("tangents", tan, 4) & check("uvs", uv, 2) &
          check("uvs1", uv1, 2) & check("colors", col, 4)))
        return std::nullopt;
    for (size_t i = 0; i < n; ++i) {
        m.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
        if (!nrm.empty()) m.normals.emplace_back(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
        if (!tan.empty())
            m.tangents.emplace_back(tan[4 * i], tan[4 * i + 1], tan[4 * i + 2], tan[4 * i + 3]);
        if (!uv.empty()) m.uvs.emplace_back(uv[2 * i], uv[2 * i + 1]);
        if (!uv1.empty()) m.uvs1.emplace_back(uv1[2 * i], uv1[2 * i + 1]);
        if (!col.empty())
            m.colors.emplace_back(col[4 * i], col[4 * i + 1], col[4 * i + 2], col[4 * i + 3]);
    }
    if (const json* v = Reader::member(o, "indices")) {
        std::string kp = child(p, "indices");
        if (!v->is_array() || v->size() % 3 != 0) {
            rd.error(kp, "expected a flat array of vertex indices, three per triangle");
            return std::nullopt;
        }
        m.indices.reserve(v->size());
        for (size_t i = 0; i < v->size(); ++i) {
            const json& e = (*v)[i];
            if (!e.is_number_unsigned() || e.get<uint64_t>() >= n) {
                rd.error(kp, "element " + std::to_string(i) + " (" + e.dump() +
                                 ") is not a vertex index below " + std::to_string(n));
                return std::nullopt;
            }
            m.indices.push_back(static_cast<uint32_t>(e.get<uint64_t>()));
        }
    }
    return m;
}

/// Appends an imported model's contents to `dst`, shifting every index handle.
void merge_scene(SceneDesc& dst, SceneDesc src) {
    auto shift = [](int32_t id, size_t offset) {
        return id < 0 ? id : id + static_cast<int32_t>(offset);
    };
    size_t img0 = dst.images.size(), tex0 = dst.textures.size(), mat0 = dst.materials.size(),
           mesh0 = dst.meshes.size();
    dst.images.append(std::move(src.images));
    for (TextureDesc& t : src.textures) {
        t.image = shift(t.image, img0);
        dst.textures.push_back(std::move(t));
    }
    for (MaterialDesc& m : src.materials) {
        for (const auto& f : kMatSlots) (m.*f.field).texture = shift((m.*f.field).texture, tex0);
        dst.materials.push_back(std::move(m));
    }
    dst.meshes.append(std::move(src.meshes));
    for (ObjectDesc& o : src.objects) {
        o.mesh = shift(o.mesh, mesh0);
        o.material = shift(o.material, mat0);
        dst.objects.push_back(std::move(o));
    }
    for (CameraDesc& c : src.cameras) dst.cameras.push_back(std::move(c));
    for (LightDesc& l : src.lights) dst.lights.push_back(std::move(l));
}

std::optional<SceneDesc> import_model(Reader& rd, const json& o, const std::string& p,
                                      const fs::path& dir) {
    static const char* const known[] = {"file", "scene"};
    rd.check_keys(o, p, known);
    std::string file;
    rd.get(o, p, "file", file);
    int scene = -1;
    rd.get_int(o, p, "scene", scene, -1, std::numeric_limits<int>::max());
    fs::path full = (dir / fs::path(file)).lexically_normal();
    std::string ext = full.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::error_code ec;
    std::string fp = child(p, "file");
    if (ext != ".gltf" && ext != ".glb" && ext != ".obj") {
        rd.error(fp, "model file '" + file + "' is not .gltf, .glb or .obj");
        return std::nullopt;
    }
    if (!fs::is_regular_file(full, ec)) {
        rd.error(fp, "model file '" + full.string() + "' not found");
        return std::nullopt;
    }
    if (ext == ".obj" && scene >= 0) rd.warning(child(p, "scene"), "OBJ files have no scenes");
    LoadResult r = ext == ".obj" ? load_obj(full.string()) : load_gltf(full.string(), {scene});
    rd.diag().append(r.diagnostics);
    if (!r.scene) {
        rd.error(fp, "cannot import model file '" + file + "'");
        return std::nullopt;
    }
    tag_mesh_sources(*r.scene, full.string(), ext == ".obj" ? -1 : scene);
    return std::move(r.scene);
}

/// Model files loaded for mesh references, each parsed once per scene load.
struct ModelCache {
    struct Entry {
        std::string file;
        int scene;
        std::optional<SceneDesc> model;  ///< empty when the file could not be imported
        std::vector<bool> taken;         ///< meshes already moved out (later references copy)
    };
    std::vector<Entry> entries;
};

/// A reference to one mesh of a model file, as saved for imported meshes:
/// {"name": ..., "file": "models/x.glb", "scene": 0, "mesh": 3}.
std::optional<MeshDesc> read_mesh_reference(Reader& rd, const json& o, const std::string& p,
                                            const fs::path& dir, ModelCache& cache) {
    static const char* const known[] = {"name", "file", "scene", "mesh"};
    rd.check_keys(o, p, known);
    int index = -1;
    rd.get_int(o, p, "mesh", index, 0, std::numeric_limits<int>::max());
    if (index < 0) return std::nullopt;  // get_int reported the bad value
    std::string file;
    rd.get(o, p, "file", file);
    int scene = -1;
    rd.get_int(o, p, "scene", scene, -1, std::numeric_limits<int>::max());
    std::string key = (dir / fs::path(file)).lexically_normal().string();
    ModelCache::Entry* e = nullptr;
    for (auto& c : cache.entries)
        if (c.file == key && c.scene == scene) e = &c;
    if (!e) {
        json ref = json::object({{"file", o.at("file")}});
        if (scene >= 0) ref["scene"] = scene;
        cache.entries.push_back({key, scene, import_model(rd, ref, p, dir), {}});
        e = &cache.entries.back();
        if (e->model) e->taken.assign(e->model->meshes.size(), false);
    }
    if (!e->model) return std::nullopt;  // import_model reported why
    auto n = e->model->meshes.size();
    if (static_cast<size_t>(index) >= n) {
        rd.error(child(p, "mesh"), "model file '" + file + "' has " + std::to_string(n) +
                                        " meshes, not " + std::to_string(index + 1) +
                                        " (did it change since the scene was saved?)");
        return std::nullopt;
    }
    auto i = static_cast<size_t>(index);
    MeshDesc m = e->taken[i] ? e->model->meshes[i] : std::move(e->model->meshes[i]);
    e->taken[i] = true;
    if (Reader::member(o, "name")) rd.get(o, p, "name", m.name);
    return m;
}

ObjectDesc read_object(Reader& rd, const json& o, const std::string& p,
                       const std::vector<MeshId>& mesh_ids, size_t materials) {
    static const char* const known[] = {"name", "shape", "mesh", "material", "transform",
                                        "visible"};
    rd.check_keys(o, p, known);
    ObjectDesc ob;
    rd.get(o, p, "name", ob.name);
    int shape = static_cast<int>(ob.shape);
    rd.get_enum(o, p, "shape", shape, kShapes);
    ob.shape = static_cast<ShapeKind>(shape);
    int mesh = -1;
    rd.get_index(o, p, "mesh", mesh, mesh_ids.size(), "mesh");
    if (mesh >= 0) {
        ob.mesh = mesh_ids[static_cast<size_t>(mesh)];
        if (ob.mesh < 0)
            rd.error(child(p, "mesh"), "mesh " + std::to_string(mesh) +
                                           " is a model file: its own objects are imported");
    }
    if (ob.shape == ShapeKind::Mesh && ob.mesh < 0 && !Reader::member(o, "mesh"))
        rd.error(p, "shape \"mesh\" needs a \"mesh\" index");
    rd.get_index(o, p, "material", ob.material, materials, "material");
    rd.get_transform(o, p, "transform", ob.transform);
    rd.get(o, p, "visible", ob.visible);
    return ob;
}

CameraDesc read_camera(Reader& rd, const json& o, const std::string& p) {
    static const char* const known[] = {"name", "position", "target", "up", "orthographic",
                                        "ortho_height", "vfov_deg", "aspect", "aperture_radius",
                                        "fstop", "focus_distance"};
    rd.check_keys(o, p, known);
    CameraDesc c;
    rd.get(o, p, "name", c.name);
    rd.get_vec(o, p, "position", c.position);
    rd.get_vec(o, p, "target", c.target);
    rd.get_vec(o, p, "up", c.up);
    rd.get(o, p, "orthographic", c.orthographic);
    rd.get(o, p, "ortho_height", c.ortho_height);
    rd.get(o, p, "vfov_deg", c.vfov_deg);
    rd.get(o, p, "aspect", c.aspect);
    rd.get(o, p, "aperture_radius", c.aperture_radius);
    rd.get(o, p, "fstop", c.fstop);
    rd.get(o, p, "focus_distance", c.focus_distance);
    return c;
}

LightDesc read_light(Reader& rd, const json& o, const std::string& p) {
    static const char* const known[] = {"name", "kind", "color", "intensity", "range",
                                        "inner_cone", "outer_cone", "transform"};
    rd.check_keys(o, p, known);
    LightDesc l;
    rd.get(o, p, "name", l.name);
    int kind = static_cast<int>(l.kind);
    rd.get_enum(o, p, "kind", kind, kLightKinds);
    l.kind = static_cast<LightDesc::Kind>(kind);
    rd.get_vec(o, p, "color", l.color);
    rd.get(o, p, "intensity", l.intensity);
    rd.get(o, p, "range", l.range);
    rd.get(o, p, "inner_cone", l.inner_cone);
    rd.get(o, p, "outer_cone", l.outer_cone);
    rd.get_transform(o, p, "transform", l.transform);
    return l;
}

/// "background" {kind, color, path, intensity, rotation_deg, turbidity, ground_albedo} and
/// "sun" {enabled, elevation_deg, azimuth_deg, angular_diameter_deg, color, irradiance,
/// from_sky} (docs/lights.md). A map's path is relative to the scene file.
void read_background_and_sun(Reader& rd, const json& root, const fs::path& dir, SceneDesc& s) {
    auto non_negative = [&](const json& o, const std::string& p, const char* key, float& v) {
        float x = v;
        rd.get(o, p, key, x);
        if (x < 0.0f) rd.error(child(p, key), "must not be negative");
        else v = x;
    };
    BackgroundDesc& b = s.background;
    const json* bg = Reader::member(root, "background");
    if (bg && rd.is_object(*bg, "/background")) {
        const std::string p = "/background";
        static const char* const bknown[] = {"kind", "color", "path", "intensity", "rotation_deg",
                                             "turbidity", "ground_albedo"};
        rd.check_keys(*bg, p, bknown);
        int kind = static_cast<int>(b.kind);
        rd.get_enum(*bg, p, "kind", kind, kBackgroundKinds);
        b.kind = static_cast<BackgroundDesc::Kind>(kind);
        if (b.kind != BackgroundDesc::Kind::Constant) b.color = Vec3(1.0f);  // tint
        rd.get_vec(*bg, p, "color", b.color);
        non_negative(*bg, p, "intensity", b.intensity);
        rd.get(*bg, p, "rotation_deg", b.rotation_deg);
        float t = b.turbidity;
        rd.get(*bg, p, "turbidity", t);
        if (!(t >= 1.0f && t <= 20.0f)) rd.warning(child(p, "turbidity"), "outside [1, 20]: clamped");
        b.turbidity = std::clamp(t, 1.0f, 20.0f);
        rd.get_vec(*bg, p, "ground_albedo", b.ground_albedo);
        std::string path;
        rd.get(*bg, p, "path", path);
        if (b.kind == BackgroundDesc::Kind::Map) {
            if (path.empty()) {
                rd.warning(p, "kind \"map\" needs a \"path\": using a constant background");
                b.kind = BackgroundDesc::Kind::Constant;
            } else {
                set_background_map(s, (dir / fs::path(path)).lexically_normal().string(), rd.diag(),
                                   rd.at(child(p, "path")));
            }
        }
    }
    const json* sun = Reader::member(root, "sun");
    if (sun && rd.is_object(*sun, "/sun")) {
        const std::string p = "/sun";
        static const char* const known[] = {"enabled", "elevation_deg", "azimuth_deg", "angular_diameter_deg",
                                            "color", "irradiance", "from_sky"};
        rd.check_keys(*sun, p, known);
        SunDesc& u = s.sun;
        u.enabled = true;
        rd.get(*sun, p, "enabled", u.enabled);
        rd.get(*sun, p, "elevation_deg", u.elevation_deg);
        rd.get(*sun, p, "azimuth_deg", u.azimuth_deg);
        non_negative(*sun, p, "angular_diameter_deg", u.angular_diameter_deg);
        if (u.angular_diameter_deg > 180.0f) {
            rd.warning(child(p, "angular_diameter_deg"), "more than 180 degrees: clamped");
            u.angular_diameter_deg = 180.0f;
        }
        rd.get_vec(*sun, p, "color", u.color);
        non_negative(*sun, p, "irradiance", u.irradiance);
        rd.get(*sun, p, "from_sky", u.from_sky);
    }
}

std::optional<SceneDesc> read_scene(Reader& rd, const json& root, const fs::path& dir) {
    if (!root.is_object()) {
        rd.error("", std::string("expected a JSON object, found ") + root.type_name());
        return std::nullopt;
    }
    static const char* const known[] = {"ptcr", "name", "meshes", "materials", "textures",
                                        "images", "objects", "cameras", "lights", "background",
                                        "sun", "fog", "settings"};
    const json* version = Reader::member(root, "ptcr");
    if (!version) {
        rd.error("", "not a PTCR scene file (no \"ptcr\": 1 version key)");
        return std::nullopt;
    }
    if (!version->is_number_integer() || version->get<int64_t>() != kVersion) {
        rd.error("/ptcr",
                 "unsupported format version " + version->dump() + " (this build reads 1)");
        return std::nullopt;
    }
    rd.check_keys(root, "", known);
    SceneDesc s;
    rd.get(root, "", "name", s.name);
    const json* images = top_array(rd, root, "images");
    const json* textures = top_array(rd, root, "textures");
    const json* materials = top_array(rd, root, "materials");
    const json* meshes = top_array(rd, root, "meshes");
    const json* objects = top_array(rd, root, "objects");
    const json* cameras = top_array(rd, root, "cameras");
    const json* lights = top_array(rd, root, "lights");
    if (!images || !textures || !materials || !meshes || !objects || !cameras || !lights)
        return std::nullopt;
    // Inline entries first, in file order, so their indices are the file's indices; imported
    // model contents are appended after them.
    for (size_t i = 0; i < images->size(); ++i) {
        std::string p = child("/images", i);
        if (!rd.is_object((*images)[i], p)) continue;
        if (auto img = read_image(rd, (*images)[i], p, dir)) s.images.push_back(std::move(*img));
    }
    for (size_t i = 0; i < textures->size(); ++i) {
        std::string p = child("/textures", i);
        if (rd.is_object((*textures)[i], p))
            s.textures.push_back(read_texture(rd, (*textures)[i], p, images->size()));
    }
    for (size_t i = 0; i < materials->size(); ++i) {
        std::string p = child("/materials", i);
        if (rd.is_object((*materials)[i], p))
            s.materials.push_back(read_material(rd, (*materials)[i], p, textures->size()));
    }
    std::vector<MeshId> mesh_ids(meshes->size(), -1);
    std::vector<size_t> model_entries;
    ModelCache models;
    for (size_t i = 0; i < meshes->size(); ++i) {
        std::string p = child("/meshes", i);
        const json& e = (*meshes)[i];
        if (!rd.is_object(e, p)) continue;
        if (Reader::member(e, "file") && Reader::member(e, "mesh")) {
            if (auto m = read_mesh_reference(rd, e, p, dir, models)) {
                mesh_ids[i] = static_cast<MeshId>(s.meshes.size());
                s.meshes.push_back(std::move(*m));
            }
        } else if (Reader::member(e, "file")) {
            model_entries.push_back(i);
        } else if (auto m = read_mesh(rd, e, p)) {
            mesh_ids[i] = static_cast<MeshId>(s.meshes.size());
            s.meshes.push_back(std::move(*m));
        }
    }
    for (size_t i = 0; i < objects->size(); ++i) {
        std::string p = child("/objects", i);
        if (rd.is_object((*objects)[i], p))
            s.objects.push_back(read_object(rd, (*objects)[i], p, mesh_ids, materials->size()));
    }
    for (size_t i = 0; i < cameras->size(); ++i) {
        std::string p = child("/cameras", i);
        if (rd.is_object((*cameras)[i], p)) s.cameras.push_back(read_camera(rd, (*cameras)[i], p));
    }
    for (size_t i = 0; i < lights->size(); ++i) {
        std::string p = child("/lights", i);
        if (rd.is_object((*lights)[i], p)) s.lights.push_back(read_light(rd, (*lights)[i], p));
    }
    for (size_t i : model_entries)
        if (auto m = import_model(rd, (*meshes)[i], child("/meshes", i), dir))
            merge_scene(s, std::move(*m));
    read_background_and_sun(rd, root, dir, s);
    const json* fog = Reader::member(root, "fog");
    if (fog && rd.is_object(*fog, "/fog")) {
        static const char* const fknown[] = {"enabled", "sigma_a", "sigma_s", "g"};
        rd.check_keys(*fog, "/fog", fknown);
        rd.get(*fog, "/fog", "enabled", s.fog.enabled);
        rd.get_vec(*fog, "/fog", "sigma_a", s.fog.medium.sigma_a);
        rd.get_vec(*fog, "/fog", "sigma_s", s.fog.medium.sigma_s);
        rd.get(*fog, "/fog", "g", s.fog.medium.g);
        check_medium(rd, *fog, "/fog", "sigma_a", s.fog.medium.sigma_a, "g", s.fog.medium.g);
        check_medium(rd, *fog, "/fog", "sigma_s", s.fog.medium.sigma_s, "g", 0.0f);
    }
    const json* st = Reader::member(root, "settings");
    if (st && rd.is_object(*st, "/settings")) {
        static const char* const sknown[] = {"spp", "max_bounces", "width", "height", "sampler"};
        rd.check_keys(*st, "/settings", sknown);
        rd.get_int(*st, "/settings", "spp", s.settings.spp, 1, 1 << 24);
        rd.get_int(*st, "/settings", "max_bounces", s.settings.max_bounces, 0, 1 << 16);
        int sampler = static_cast<int>(s.settings.sampler);
        rd.get_enum(*st, "/settings", "sampler", sampler, kSamplers);
        s.settings.sampler = static_cast<SamplerKind>(sampler);
        rd.get_int(*st, "/settings", "width", s.settings.width, 0, 1 << 16);
        rd.get_int(*st, "/settings", "height", s.settings.height, 0, 1 << 16);
    }
    if (rd.diag().has_errors()) return std::nullopt;
    return s;
}

// --- Writer -----------------------------------------------------------------------------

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
    for (const auto& f : kMatSlots) {
        const TextureSlot& s = m.*f.field;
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
        fs::path abs = fs::absolute(fs::path(m.source.file), ec).lexically_normal();
        fs::path rel = abs.lexically_relative(dir);
        o["file"] = (rel.empty() ? abs : rel).generic_string();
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
    fs::path file(img.name);
    if (!img.name.empty() && fs::is_regular_file(file, ec)) {
        fs::path abs = fs::absolute(file, ec).lexically_normal();
        fs::path rel = abs.lexically_relative(dir);
        o["file"] = (rel.empty() ? abs : rel).generic_string();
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
    if (b.kind == BackgroundDesc::Kind::Map) {
        std::error_code ec;
        fs::path abs = fs::absolute(fs::path(b.path), ec).lexically_normal();
        fs::path rel = abs.lexically_relative(dir);
        bg["path"] = (rel.empty() ? abs : rel).generic_string();
    }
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

/// The 1-based line of byte offset `pos` (nlohmann counts bytes from 1).
int line_of(const std::string& text, size_t pos) {
    size_t end = std::min(pos > 0 ? pos - 1 : 0, text.size());
    auto last = text.begin() + static_cast<std::ptrdiff_t>(end);
    return 1 + static_cast<int>(std::count(text.begin(), last, '\n'));
}

}  // namespace

LoadResult load_native_scene(const std::string& path) {
    LoadResult r;
    try {
        std::error_code ec;
        if (fs::is_directory(path, ec)) {
            r.diagnostics.error({path, 0}, "is a directory, not a scene file");
            return r;
        }
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            r.diagnostics.error({path, 0}, "cannot open file");
            return r;
        }
        std::stringstream buf;
        buf << in.rdbuf();
        std::string text = buf.str();
        if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
            r.diagnostics.error({path, 1}, "empty file (expected a JSON object with \"ptcr\": 1)");
            return r;
        }
        // A scene is a few levels deep; refuse absurd nesting before anything walks it (path
        // bookkeeping grows with depth, so a hostile file would otherwise cost quadratic time).
        {
            constexpr int kMaxDepth = 256;
            int depth = 0, line = 1;
            bool in_string = false;
            for (size_t i = 0; i < text.size(); ++i) {
                char c = text[i];
                if (c == '\n') ++line;
                if (in_string) {
                    if (c == '\\') ++i;
                    else if (c == '"') in_string = false;
                    continue;
                }
                if (c == '"') in_string = true;
                else if (c == '{' || c == '[') {
                    if (++depth > kMaxDepth) {
                        r.diagnostics.error({path, line}, "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
                        return r;
                    }
                } else if (c == '}' || c == ']') {
                    --depth;
                }
            }
        }
        json root;
        try {
            root = json::parse(text);
        } catch (const json::parse_error& e) {
            // Strip nlohmann's "[json.exception.parse_error.101] parse error at line L, column
            // C: " prefix: the line goes into the location.
            std::string msg = e.what();
            size_t colon = msg.find("column");
            colon = colon == std::string::npos ? std::string::npos : msg.find(": ", colon);
            if (colon != std::string::npos) msg = msg.substr(colon + 2);
            r.diagnostics.error({path, line_of(text, e.byte)}, "invalid JSON: " + msg);
            return r;
        } catch (const json::out_of_range& e) {
            // A number too large for a double ("number overflow parsing '1e999'") carries no
            // position: find the token in the text for its line.
            std::string msg = e.what();
            size_t q = msg.find("parsing '");
            int line = 0;
            if (q != std::string::npos) {
                std::string token = msg.substr(q + 9, msg.rfind('\'') - q - 9);
                size_t at = token.empty() ? std::string::npos : text.find(token);
                if (at != std::string::npos) line = line_of(text, at + 1);
            }
            size_t bracket = msg.find("] ");
            if (bracket != std::string::npos) msg = msg.substr(bracket + 2);
            r.diagnostics.error({path, line}, "not a finite number: " + msg);
            return r;
        }
        Reader rd(path, text, r.diagnostics);
        fs::path dir = fs::absolute(fs::path(path), ec).parent_path();
        r.scene = read_scene(rd, root, dir);
    } catch (const std::exception& e) {
        r.scene.reset();
        r.diagnostics.error({path, 0}, std::string("cannot load scene: ") + e.what());
    }
    return r;
}

std::optional<std::string> save_native_scene(const SceneDesc& scene, const std::string& path,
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
