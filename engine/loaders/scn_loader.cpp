// PTCR 2.0 `.scn` import. The grammar is the one of the seed's `scn_load` (inventory §10.1):
// lines starting with '*' advance a section counter (objects, materials, params; the section
// names are ignored), every other line is tried against its section's pattern. Unlike the
// seed, every line that does not match is reported with its line number.
#include "engine/loaders/scn_loader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "engine/mesh_shapes.h"

namespace ptcr {

namespace {

namespace fs = std::filesystem;

/// Refuse text files above this size (a .scn is a few kilobytes; this guards absurd inputs).
constexpr std::uintmax_t kMaxScnBytes = std::uintmax_t(64) << 20;

/// PTCR 2.0's aperture used a 43.2 mm "full-frame" diagonal and radius = f / N; ours uses a
/// 24 mm sensor height and radius = f / (2N). Same blur when N_ours = N_seed * 24 / (2 * 43.2).
constexpr double kFstopScale = 0.024 / (2.0 * 0.0432);

/// Glass absorbs by distance here instead of tinting at every interface: the seed's tint c^2
/// applied twice per pass matches Beer-Lambert over a chord of twice this distance.
constexpr float kGlassAttenuationDistance = 1.0f;

std::string trim(std::string_view s) {
    size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return std::string(s.substr(a, b - a));
}

/// A number as the seed wrote it (%g), for messages.
std::string num_str(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

std::vector<std::string> split(std::string_view s, char sep) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t i = 0; i <= s.size(); ++i) {
        if (i == s.size() || s[i] == sep) {
            out.push_back(trim(s.substr(start, i - start)));
            start = i + 1;
        }
    }
    return out;
}

std::vector<std::string> split_ws(std::string_view s) {
    std::vector<std::string> out;
    std::istringstream in{std::string(s)};
    for (std::string t; in >> t;) out.push_back(t);
    return out;
}

/// A finite number in the whole of `s` (the seed wrote them with %g).
bool parse_double(const std::string& s, double& out) {
    if (s.empty()) return false;
    const char* b = s.data();
    const char* e = b + s.size();
    if (*b == '+') ++b;
    double v = 0.0;  // `out` stays untouched on failure (block lines carry values over)
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e || !std::isfinite(v)) return false;
    out = v;
    return true;
}

bool parse_int(const std::string& s, int& out) {
    if (s.empty()) return false;
    const char* b = s.data();
    const char* e = b + s.size();
    if (*b == '+') ++b;
    auto [p, ec] = std::from_chars(b, e, out);
    return ec == std::errc() && p == e;
}

/// Parses a comma list of exactly `n` numbers.
bool parse_numbers(const std::string& s, size_t n, std::vector<double>& out) {
    std::vector<std::string> parts = split(s, ',');
    if (parts.size() != n) return false;
    out.assign(n, 0.0);
    for (size_t i = 0; i < n; ++i)
        if (!parse_double(parts[i], out[i])) return false;
    return true;
}

Vec3 to_vec3(const std::vector<double>& v, size_t at = 0) {
    return {static_cast<float>(v[at]), static_cast<float>(v[at + 1]),
            static_cast<float>(v[at + 2])};
}

/// GAMMA2 (inventory §12.1: "inputs squared"): the seed squared every colour it read.
Vec3 squared(const Vec3& c) { return c * c; }

/// The seed's Euler rotation (inventory §1.3): "The rotation is Rz(A.x)·Ry(A.y)·Rx(A.z)",
/// angles in radians. Ours are right-handed like the seed's (a camera yaw of +pi/2 turns the
/// view from -Z to -X, as preset 2 says).
Mat4d seed_rotation(const Vec3d& a) {
    return rotation_matrix({0, 0, 1}, glm::degrees(a.x)) *
           rotation_matrix({0, 1, 0}, glm::degrees(a.y)) *
           rotation_matrix({1, 0, 0}, glm::degrees(a.z));
}

/// Appends `src` to `dst` with indices remapped; an attribute survives only if both have it.
void append_mesh(MeshDesc& dst, const MeshDesc& src) {
    bool first = dst.positions.empty();
    auto base = static_cast<uint32_t>(dst.positions.size());
    auto keep = [&](auto& d, const auto& a) {
        bool ok = a.size() == src.positions.size() && (first || !d.empty());
        if (ok)
            d.insert(d.end(), a.begin(), a.end());
        else
            d.clear();
    };
    keep(dst.normals, src.normals);
    keep(dst.uvs, src.uvs);
    dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
    for (uint32_t i : src.indices) dst.indices.push_back(base + i);
}

/// SMOOTH_SHADING (inventory §1.4): "each vertex normal is the sum of the unnormalised face
/// cross products (area-weighted), normalised".
void set_smooth_normals(MeshDesc& m) {
    std::vector<Vec3> n(m.positions.size(), Vec3(0.0f));
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
        Vec3 f = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
        n[a] += f, n[b] += f, n[c] += f;
    }
    for (Vec3& v : n) {
        float l = glm::length(v);
        v = l > 0.0f ? v / l : Vec3(0, 1, 0);
    }
    m.normals = std::move(n);
    m.tangents.clear();
}

/// One object line parsed but not yet resolved (materials come after objects in the file).
struct PendingObject {
    ObjectDesc obj;
    int seed_material = 0;
    int line = 0;
    bool fog = false;  ///< fog=1: the interior holds the global fog
};

class ScnParser {
  public:
    ScnParser(std::string path, Diagnostics& diag) : path_(std::move(path)), diag_(diag) {
        dir_ = fs::path(path_).parent_path();
        scene_.name = fs::path(path_).stem().string();
    }

    std::optional<SceneDesc> run(const std::vector<std::string>& lines);

  private:
    std::string path_;
    fs::path dir_;
    Diagnostics& diag_;
    SceneDesc scene_;
    std::vector<PendingObject> objects_;
    std::map<std::string, MeshId> mesh_cache_;
    std::map<std::string, ImageId> image_cache_;
    int line_ = 0;

    // Params (inventory §5, §4 defaults from scene_opt / camera::reset_opt).
    Vec3d cam_pos_{0.0}, cam_rot_{0.0};
    double fov_ = 90.0, fstop_ = 16.0, foc_t_ = 1.0, exposure_ = 1.0;
    bool bokeh_ = true, autofocus_ = true;
    bool sky_ = true, skybox_on_ = false, fog_ = true;
    std::string skybox_;
    Vec3 ambient_{0.0f}, sky_noon_{0.6f, 0.7f, 1.0f}, sky_dawn_{0.5f, 0.05f, 0.1f};
    Vec3 sun_noon_{30, 25, 12}, sun_dawn_{18, 2, 0}, fog_col_{1.0f};
    Vec3d sun_rot_{0.0};
    double fog_dens_ = -10.0;
    int samples_ = -1, bounces_ = 10;

    FileLoc here() const { return {path_, line_}; }
    void error(const std::string& m) { diag_.error(here(), m); }
    void warning(const std::string& m) { diag_.warning(here(), m); }

    void object_line(const std::string& line, const std::vector<std::string>& lines, size_t& i);
    void add_primitive(const std::string& type, const std::vector<double>& v, const Vec3d& pos,
                       double scale, const std::string& name, MeshDesc& acc, PendingObject& proto);
    void mesh_object(const std::string& body, PendingObject& proto, const Vec3d& pos, double scale,
                     const Vec3d& angles);
    std::optional<MeshDesc> load_mesh_file(const std::string& name, std::string& resolved);
    void material_line(const std::string& line);
    TextureSlot image_slot(const std::string& name, float rep);
    std::optional<std::string> find_texture(const std::string& name) const;
    void param_line(const std::string& line);
    void finish();
};

std::optional<SceneDesc> ScnParser::run(const std::vector<std::string>& lines) {
    int state = -1;
    bool any_section = false;
    for (size_t i = 0; i < lines.size(); ++i) {
        line_ = static_cast<int>(i) + 1;
        std::string line = trim(lines[i]);
        if (line.empty()) continue;
        if (line[0] == '*') {
            // "Every line starting with * increments a state counter ... only their order matters."
            any_section = true;
            if (++state > 2)
                warning("more than three '*' sections: lines after this one are ignored");
            continue;
        }
        switch (state) {
            case -1:
                break;  // "Lines before the first * are ignored."
            case 0:
                object_line(line, lines, i);
                break;
            case 1:
                material_line(line);
                break;
            case 2:
                param_line(line);
                break;
            default:
                break;
        }
    }
    if (!any_section) {
        diag_.error({path_, 0},
                    "no '*' section line: not a PTCR 2.0 .scn file (expected *Objects, "
                    "*Materials, *Params)");
        return std::nullopt;
    }
    finish();
    return std::move(scene_);
}

// --- objects -------------------------------------------------------------------------------

void ScnParser::object_line(const std::string& line, const std::vector<std::string>& lines,
                            size_t& i) {
    size_t brace = line.find('{');
    // A header that opens a block: on an error, its primitive lines are skipped with it, so
    // they are not read as objects.
    const bool opens_block = brace != std::string::npos && trim(line.substr(brace + 1)).empty();
    auto fail = [&](const std::string& message) {
        error(message);
        if (!opens_block) return;
        while (i + 1 < lines.size()) {
            std::string next = trim(lines[i + 1]);
            if (!next.empty() && next[0] == '*') break;
            ++i;
            if (!next.empty() && next[0] == '}') break;
        }
    };
    std::vector<std::string> head = split_ws(line.substr(0, brace));
    if (head.empty()) {
        fail("object line without a type");
        return;
    }
    const std::string type = head[0];
    if (type != "poly" && type != "quad" && type != "sphere" && type != "voxel" && type != "mesh") {
        fail("unknown object type '" + type + "' (expected poly, quad, sphere, voxel or mesh)");
        return;
    }
    // Header keys; "defaults when missing: mat=0 bvh=1 lig=0 fog=0".
    std::vector<double> p4, a3{0.0, 0.0, 0.0};
    bool have_p = false;
    PendingObject proto;
    proto.line = line_;
    for (size_t k = 1; k < head.size(); ++k) {
        const std::string& tok = head[k];
        size_t eq = tok.find('=');
        std::string key = eq == std::string::npos ? tok : tok.substr(0, eq);
        std::string val = eq == std::string::npos ? "" : tok.substr(eq + 1);
        int iv = 0;
        if (key == "P") {
            std::string v4 = std::count(val.begin(), val.end(), ',') == 2 ? val + ",0" : val;
            if (!parse_numbers(v4, 4, p4)) {  // "if omitted it stays 0"
                fail("bad position 'P=" + val + "' (expected P=x,y,z,scale)");
                return;
            }
            have_p = true;
        } else if (key == "A") {
            if (!parse_numbers(val, 3, a3))
                error("bad angles 'A=" + val + "' (expected A=x,y,z in radians)");
        } else if (key == "mat" && parse_int(val, iv)) {
            proto.seed_material = iv;
        } else if ((key == "bvh" || key == "lig") && parse_int(val, iv)) {
            // Acceleration and importance-sampling hints: every emitter is light-sampled here.
        } else if (key == "fog" && parse_int(val, iv)) {
            proto.fog = iv != 0;
        } else {
            error("unknown or malformed object field '" + tok + "'");
        }
    }
    if (!have_p) {
        fail("object without 'P=x,y,z,scale'");
        return;
    }
    if (brace == std::string::npos) {
        error("object line without '{'");
        return;
    }
    Vec3d pos(p4[0], p4[1], p4[2]);
    double scale = p4[3];
    if (!(scale != 0.0)) {
        warning("object scale P.w is 0 (a degenerate object in PTCR 2.0): skipped");
        // Still consume a multi-line block so its lines are not read as objects.
    }
    Vec3d angles(a3[0], a3[1], a3[2]);
    std::string rest = line.substr(brace + 1);
    size_t close = rest.find('}');
    std::string name = type + " (line " + std::to_string(line_) + ")";
    proto.obj.name = name;

    if (type == "mesh") {
        if (close == std::string::npos) {
            fail("mesh object needs its file name inline: 'mesh P=... {NAME}'");
            return;
        }
        if (scale != 0.0) mesh_object(trim(rest.substr(0, close)), proto, pos, scale, angles);
        return;
    }
    const size_t need = (type == "poly" || type == "quad") ? 9 : 4;
    MeshDesc acc;
    acc.name = name;
    if (close != std::string::npos) {
        // Inline body: one primitive.
        std::vector<double> v;
        if (!parse_numbers(rest.substr(0, close), need, v)) {
            error(type + " needs " + std::to_string(need) + " comma-separated numbers in '{...}'");
            return;
        }
        if (scale != 0.0) add_primitive(type, v, pos, scale, name, acc, proto);
    } else {
        if (!trim(rest).empty()) {
            error("unexpected text after '{' (a block starts at the end of the line)");
            return;
        }
        // Block: one primitive per line up to a line starting with '}'. "In blocks, missing
        // numbers carry over from the previous line" (kept, with a warning).
        const int header_line = line_;
        std::vector<double> prev(need, 0.0);
        bool closed = false;
        int count = 0;
        for (++i; i < lines.size(); ++i) {
            line_ = static_cast<int>(i) + 1;
            std::string pl = trim(lines[i]);
            if (!pl.empty() && pl[0] == '}') {
                closed = true;
                break;
            }
            if (pl.empty()) continue;
            if (pl[0] == '*') {
                --i;  // let the section line be seen again
                break;
            }
            std::vector<std::string> parts = split(pl, ',');
            if (parts.size() > need) {
                error("too many numbers for a " + type + " (expected " + std::to_string(need) +
                      ")");
                continue;
            }
            bool ok = true;
            for (size_t k = 0; k < parts.size(); ++k) ok = ok && parse_double(parts[k], prev[k]);
            if (!ok) {
                error("malformed " + type + " line '" + pl + "'");
                continue;
            }
            if (parts.size() < need)
                warning("only " + std::to_string(parts.size()) + " of " + std::to_string(need) +
                        " numbers: the rest carry over from the previous line, as in PTCR 2.0");
            if (scale != 0.0)
                add_primitive(type, prev, pos, scale, name + " #" + std::to_string(count), acc,
                              proto);
            ++count;
        }
        if (!closed) {
            diag_.error({path_, header_line}, "block opened with '{' is not closed by a '}' line");
        }
    }
    if (!acc.positions.empty()) {
        // Quads and polys: "Quads and polys scale their positions by P.w (Q*P.w + P)" -> the
        // object transform is T(P) * S(P.w) over the raw (already rotated) corners. "A" is
        // recorded but not re-applied: "loaded with deform=0".
        PendingObject o = proto;
        o.obj.shape = ShapeKind::Mesh;
        o.obj.mesh = scene_.add_mesh(std::move(acc));
        o.obj.transform = translation_matrix(pos) * scale_matrix(Vec3d(scale));
        objects_.push_back(std::move(o));
    }
}

void ScnParser::add_primitive(const std::string& type, const std::vector<double>& v,
                              const Vec3d& pos, double scale, const std::string& name,
                              MeshDesc& acc, PendingObject& proto) {
    if (type == "quad") {
        // "corners A,B,C -> a parallelogram (U=B-A, V=C-A)": the fourth corner is B + C - A.
        Vec3 a = to_vec3(v, 0), b = to_vec3(v, 3), c = to_vec3(v, 6);
        if (glm::length(glm::cross(b - a, c - a)) <= 0.0f) {
            warning("degenerate quad (zero area): skipped");
            return;
        }
        append_mesh(acc, make_quad_from_corners(a, b, b + c - a, c));
    } else if (type == "poly") {
        MeshDesc t;
        t.positions = {to_vec3(v, 0), to_vec3(v, 3), to_vec3(v, 6)};
        t.indices = {0, 1, 2};
        append_mesh(acc, t);
    } else {
        // Spheres and voxels: "scale only the radius or half-size. Their centre is Q+P, not
        // multiplied by P.w". Voxels are "always an axis-aligned cube", so no rotation.
        double r = v[3] * scale;
        if (!(std::fabs(r) > 0.0)) {
            warning(type + " with zero radius / half-side: skipped");
            return;
        }
        PendingObject o = proto;
        o.obj.name = name;
        o.obj.shape = type == "sphere" ? ShapeKind::Sphere : ShapeKind::Box;
        Vec3d centre = Vec3d(v[0], v[1], v[2]) + pos;
        o.obj.transform = translation_matrix(centre) * scale_matrix(Vec3d(std::fabs(r)));
        objects_.push_back(std::move(o));
    }
}

void ScnParser::mesh_object(const std::string& body, PendingObject& proto, const Vec3d& pos,
                            double scale, const Vec3d& angles) {
    if (body.empty() || body.find_first_of(" \t") != std::string::npos) {
        error("bad mesh name '" + body + "' (one word, resolved like PTCR 2.0's load_mesh)");
        return;
    }
    std::string resolved;
    MeshId id = -1;
    auto cached = mesh_cache_.find(body);
    if (cached != mesh_cache_.end()) {
        id = cached->second;
    } else {
        std::optional<MeshDesc> m = load_mesh_file(body, resolved);
        if (!m) return;
        m->name = body;
        id = scene_.add_mesh(std::move(*m));
        mesh_cache_[body] = id;
    }
    // Meshes: "Meshes are re-rotated by A on load", then move(P): "Q*P.w + P". So
    // world = T(P) * S(P.w) * R(A) (uniform scale commutes with the rotation).
    PendingObject o = proto;
    o.obj.name = body;
    o.obj.shape = ShapeKind::Mesh;
    o.obj.mesh = id;
    o.obj.transform = translation_matrix(pos) * scale_matrix(Vec3d(scale)) * seed_rotation(angles);
    objects_.push_back(std::move(o));
}

/// load_mesh (inventory §1.4): "If the name has no directory, prefix objects/. If <name>.msh
/// exists, call load_MSH. Else, if <name>.obj exists" use it. The seed resolved against the
/// working directory (the parent of scenes/); here: the .scn's folder, then its parent, then
/// the bare name next to the .scn.
std::optional<MeshDesc> ScnParser::load_mesh_file(const std::string& name, std::string& resolved) {
    fs::path n(name);
    std::vector<fs::path> stems;
    fs::path prefixed = n.has_parent_path() ? n : fs::path("objects") / n;
    stems.push_back(dir_ / prefixed);
    stems.push_back(dir_ / ".." / prefixed);
    stems.push_back(dir_ / n);
    std::error_code ec;
    for (const fs::path& s : stems) {
        for (const char* ext : {".msh", ".obj", ""}) {
            fs::path p = s;
            p += ext;
            if (*ext == '\0') {
                std::string e = p.extension().string();
                if (e != ".msh" && e != ".obj") continue;
            }
            if (!fs::is_regular_file(p, ec)) continue;
            resolved = p.lexically_normal().string();
            if (p.extension() == ".msh") {
                Diagnostics md;
                std::optional<MeshDesc> m = load_msh(resolved, md);
                for (const Diagnostic& d : md.all())
                    diag_.error(here(), "mesh '" + name + "': " + d.message);
                return m;
            }
            // OBJ through the project's importer; the seed kept only positions and faces and
            // ignored the OBJ's materials, so the pieces merge into one mesh.
            LoadResult sub = load_scene(resolved);
            for (const Diagnostic& d : sub.diagnostics.all()) {
                if (d.severity == Severity::Info) continue;
                std::string msg = "mesh '" + name + "': " + format_diagnostic(d);
                if (d.severity == Severity::Error)
                    diag_.error(here(), msg);
                else
                    diag_.warning(here(), msg);
            }
            if (!sub.scene) return std::nullopt;
            MeshDesc merged;
            for (const ObjectDesc& o : sub.scene->objects) {
                if (o.shape != ShapeKind::Mesh || o.mesh < 0 ||
                    o.mesh >= static_cast<MeshId>(sub.scene->meshes.size()))
                    continue;
                MeshDesc piece;
                const MeshDesc& src = sub.scene->meshes[static_cast<size_t>(o.mesh)];
                for (const Vec3& q : src.positions)
                    piece.positions.push_back(Vec3(transform_point(o.transform, Vec3d(q))));
                piece.indices = src.indices;
                append_mesh(merged, piece);
            }
            if (merged.indices.empty()) {
                error("mesh '" + name + "' (" + resolved + ") has no triangles");
                return std::nullopt;
            }
            set_smooth_normals(merged);
            return merged;
        }
    }
    error("mesh '" + name + "' not found (looked for objects/" + name +
          ".msh/.obj next to the "
          ".scn file, one folder up, and beside it)");
    return std::nullopt;
}

// --- materials -----------------------------------------------------------------------------

/// The seed's texture search (inventory §2.1): "name, name.jpg/.png/.gif/.tga, then the same
/// under textures/", relative to the .scn folder, then its parent (the seed's working folder).
std::optional<std::string> ScnParser::find_texture(const std::string& name) const {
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

TextureSlot ScnParser::image_slot(const std::string& name, float rep) {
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
    t.filter = FilterMode::Nearest;  // "Nearest-neighbour sampling ... no filtering"
    slot.texture = scene_.add_texture(std::move(t));
    slot.transform.scale = Vec2(rep);  // "rep ("Scale"): UV multiplier for all three textures"
    return slot;
}

void ScnParser::material_line(const std::string& line) {
    std::vector<std::string> toks = split_ws(line);
    if (toks.empty() || toks[0] != "albedo") {
        error(
            "expected a material line 'albedo type=... rgb=... mer=... nor=... scl=... ir=... "
            "tint=... "
            "alpha=... check=...'");
        return;
    }
    // Seed defaults: albedo(rgb=(0.5,0.5,0.5,1), mer=(0,0,1), nor=(0.5,0.5,1), rep=1, ir=1,
    // tint=0, alpha=0, checker=0).
    int type = -1, alpha_flag = 0, check_flag = 0;
    std::string rgb_name = "0", mer_name = "0", nor_name = "0";
    int rgb_solid = -1, mer_solid = -1, nor_solid = -1;
    std::vector<double> rgb{0.5, 0.5, 0.5, 1.0}, mer{0.0, 0.0, 1.0}, tint{0.0, 0.0, 0.0, 0.0};
    double rep = 1.0, ir = 1.0;
    // TEX: NAME,x,y,z[,w],solid.
    auto tex = [&](const std::string& key, const std::string& val, size_t n, std::string& nm,
                   std::vector<double>* v, int& solid) {
        std::vector<std::string> parts = split(val, ',');
        bool ok = parts.size() == n + 2 && !parts[0].empty();
        std::vector<double> nums(n);
        for (size_t k = 0; ok && k < n; ++k) ok = parse_double(parts[k + 1], nums[k]);
        ok = ok && parse_int(parts.back(), solid);
        if (!ok) {
            error("bad '" + key + "=" + val + "' (expected NAME," + std::to_string(n) +
                  " numbers,solid)");
            return;
        }
        nm = parts[0];
        if (v) *v = nums;
    };
    for (size_t k = 1; k < toks.size(); ++k) {
        size_t eq = toks[k].find('=');
        std::string key = eq == std::string::npos ? toks[k] : toks[k].substr(0, eq);
        std::string val = eq == std::string::npos ? "" : toks[k].substr(eq + 1);
        if (key == "type") {
            if (!parse_int(val, type) || type < 0 || type > 4) {
                error("bad material 'type=" + val +
                      "' (0 Mix, 1 GGX, 2 VNDF, 3 Light, 4 Dir. light)");
                type = -2;
            }
        } else if (key == "rgb") {
            tex(key, val, 4, rgb_name, &rgb, rgb_solid);
        } else if (key == "mer") {
            tex(key, val, 3, mer_name, &mer, mer_solid);
        } else if (key == "nor") {
            tex(key, val, 3, nor_name, nullptr, nor_solid);
        } else if (key == "scl") {
            if (!parse_double(val, rep)) error("bad 'scl=" + val + "'");
        } else if (key == "ir") {
            if (!parse_double(val, ir) || ir <= 0.0) {
                error("bad 'ir=" + val + "' (an IOR > 0)");
                ir = 1.0;
            }
        } else if (key == "tint") {
            if (!parse_numbers(val, 4, tint))
                error("bad 'tint=" + val + "' (expected r,g,b,strength)");
        } else if (key == "alpha") {
            if (!parse_int(val, alpha_flag)) error("bad 'alpha=" + val + "'");
        } else if (key == "check") {
            if (!parse_int(val, check_flag)) error("bad 'check=" + val + "'");
        } else {
            error("unknown material field '" + toks[k] + "'");
        }
    }
    // "needs >= 1 conversion": without a type the seed added no material (indices unchanged).
    if (type == -1) {
        error("material line without 'type=': ignored (material indices do not advance)");
        return;
    }
    if (type < 0) type = 0;  // reported above; keep the index sequence intact

    MaterialDesc m;
    m.name = "material " + std::to_string(scene_.materials.size());
    const Vec3 colour = squared(to_vec3(rgb));
    const float opacity = std::clamp(static_cast<float>(rgb[3]), 0.0f, 1.0f);
    const float metal = std::clamp(static_cast<float>(mer[0]), 0.0f, 1.0f);
    const float em = static_cast<float>(mer[1] * mer[1]);  // emission strength, squared (GAMMA2)
    const float rough = std::clamp(static_cast<float>(mer[2]), 0.0f, 1.0f);  // alpha = ro^2 in both
    const Vec3 tint_col = squared(to_vec3(tint));
    const float tint_w = std::clamp(static_cast<float>(tint[3]), 0.0f, 1.0f);
    const float frep = static_cast<float>(rep);
    bool textured_rgb = rgb_name != "0" && rgb_solid != 1;  // "solid ... -> the constant rgb"

    if (type == 3 || type == 4) {
        // "Light": "emission only ... two-sided"; "Dir. light": "multiplied by absdot(N,D)".
        m.base_color = Vec3(0.0f);
        m.emission = colour * em;
        m.two_sided_emission = true;
        m.cosine_emission = type == 4;
        if (tint_w > 0.0f)
            warning("the grazing-angle tint of a light (tint strength " + num_str(tint_w) +
                    ") has no counterpart; ignored");
        if (textured_rgb) {
            m.emissive_texture = image_slot(rgb_name, frep);
            m.emission = Vec3(em);
        }
    } else {
        m.base_color = colour;
        m.metallic = metal;
        m.roughness = rough;
        // mat_mix takes "if mu<eps && ro>1-eps -> pure Lambert fast path, else -> ggx()",
        // whose non-metal lobe is a dielectric specular with F0 = 0.04 (IOR 1.5).
        bool lambert = type == 0 && metal < 1e-4f && rough > 1.0f - 1e-4f;
        m.specular = lambert ? 0.0f : 1.0f;
        m.ior = 1.5f;
        // "emis = rgb·em" on any type: they emit and scatter; ggx flips N to the viewer.
        if (em > 0.0f) {
            m.emission = colour * em;
            m.two_sided_emission = true;
        }
        // Edge tint: the seed blends F toward tint^2 by (1-HoV)*tint.w; our f90 with the
        // strength folded in approximates it.
        if (tint_w > 0.0f) m.edge_tint = glm::mix(Vec3(1.0f), tint_col, tint_w);
        if (type == 0 && opacity < 1.0f) {
            if (alpha_flag) {
                // "when not opaque: a straight pass-through ... alpha cutout / coloured film".
                m.alpha = opacity;
                m.alpha_mode = AlphaMode::Blend;
            } else {
                // Glass: opaque with probability rgb.w, else the rough dielectric.
                m.transmission = 1.0f - opacity;
                m.thickness = 1.0f;  // > 0: a closed volume, not thin-walled
                m.ior = static_cast<float>(ir);
                m.specular = 1.0f;
                m.metallic = 0.0f;
                if (opacity <= 0.0f) {
                    // Clear glass: colour by absorption (white glass absorbs nothing).
                    bool white = colour.x >= 1.0f && colour.y >= 1.0f && colour.z >= 1.0f;
                    m.attenuation_color = colour;
                    m.attenuation_distance = white ? kInfinity : kGlassAttenuationDistance;
                    m.base_color = Vec3(1.0f);
                }  // partly opaque: the base colour tints both the opaque and the glass part
            }
        }
        if (check_flag & 1) {
            // "sign(sin(rep·P.x)·sin(rep·P.y)·sin(rep·P.z)) picks rgb or tint"; world space
            // there, UV space here (a square every pi/rep units -> rep/pi squares per unit).
            TextureDesc t;
            t.name = m.name + " checker";
            t.kind = TextureDesc::Kind::Checker;
            t.checker_a = colour;
            t.checker_b = tint_col;
            t.checker_scale = std::max(std::fabs(frep) / kPi, 1e-3f);
            m.base_color_texture.texture = scene_.add_texture(std::move(t));
            if (m.transmission <= 0.0f) m.base_color = Vec3(1.0f);
            warning(
                "checker: PTCR 2.0's is in world space, ours in texture (UV) space; the pattern "
                "differs");
        } else if (textured_rgb) {
            m.base_color_texture = image_slot(rgb_name, frep);
            if (m.transmission <= 0.0f) m.base_color = Vec3(1.0f);
        }
        if (mer_name != "0" && mer_solid != 1)
            warning("mer texture '" + mer_name +
                    "' (metal, emission, roughness channels) has no counterpart in "
                    "our channel layout; using the constant values");
    }
    if (nor_name != "0" && nor_solid != 1) {
        m.normal_texture = image_slot(nor_name, frep);
        warning("normal map '" + nor_name +
                "': PTCR 2.0 used an arbitrary tangent frame, we use the UV "
                "tangents, so its orientation differs");
    }
    if (check_flag & ~1) warning("unknown bits in 'check=" + std::to_string(check_flag) + "'");
    scene_.add_material(std::move(m));
}

// --- params --------------------------------------------------------------------------------

void ScnParser::param_line(const std::string& line) {
    size_t eq = line.find('=');
    if (eq == std::string::npos) {
        error("expected 'key=value' in the params section");
        return;
    }
    std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    std::vector<double> v;
    double f = 0.0;
    int d = 0;
    auto vec3 = [&](Vec3& out) {
        if (parse_numbers(val, 3, v))
            out = to_vec3(v);
        else
            error("bad '" + key + "=" + val + "' (expected three numbers)");
    };
    auto vec3d = [&](Vec3d& out) {
        if (parse_numbers(val, 3, v))
            out = Vec3d(v[0], v[1], v[2]);
        else
            error("bad '" + key + "=" + val + "' (expected three numbers)");
    };
    auto num = [&](double& out) {
        if (parse_double(val, f))
            out = f;
        else
            error("bad '" + key + "=" + val + "' (expected a number)");
    };
    auto flag = [&](bool& out) {
        if (parse_int(val, d))
            out = d != 0;
        else
            error("bad '" + key + "=" + val + "' (expected 0 or 1)");
    };
    auto integer = [&](int& out, int lo) {
        if (parse_int(val, d) && d >= lo)
            out = d;
        else
            error("bad '" + key + "=" + val + "' (expected an integer >= " + std::to_string(lo) +
                  ")");
    };
    // The seed's keys (inventory §10.1, state 2), grouped by value type.
    const std::pair<const char*, Vec3*> colours[] = {
        {"ambient", &ambient_},   {"sky_noon", &sky_noon_}, {"sky_dawn", &sky_dawn_},
        {"sun_noon", &sun_noon_}, {"sun_dawn", &sun_dawn_}, {"fog_col", &fog_col_}};
    const std::pair<const char*, Vec3d*> vectors[] = {
        {"sun_pos", &sun_rot_}, {"cam_pos", &cam_pos_}, {"cam_rot", &cam_rot_}};
    const std::pair<const char*, double*> numbers[] = {{"fog_dens", &fog_dens_},
                                                       {"cam_fov", &fov_},
                                                       {"cam_fstop", &fstop_},
                                                       {"cam_exp", &exposure_},
                                                       {"cam_foc_t", &foc_t_}};
    const std::pair<const char*, bool*> flags[] = {{"en_fog", &fog_},
                                                   {"en_sky", &sky_},
                                                   {"en_box", &skybox_on_},
                                                   {"cam_blur", &bokeh_},
                                                   {"cam_auto", &autofocus_}};
    // Acceleration, UI and navigation settings: nothing to render.
    const char* const ignored[] = {"en_bvh", "select", "outline", "cam_collision", "cam_speed"};
    if (key == "skybox") {  // "also sets opt.skybox=1"
        skybox_ = val;
        skybox_on_ = true;
        return;
    }
    if (key == "bounces") return integer(bounces_, 0);
    if (key == "samples") return integer(samples_, 1);
    for (const auto& [k, dst] : colours)
        if (key == k) return vec3(*dst);
    for (const auto& [k, dst] : vectors)
        if (key == k) return vec3d(*dst);
    for (const auto& [k, dst] : numbers)
        if (key == k) return num(*dst);
    for (const auto& [k, dst] : flags)
        if (key == k) return flag(*dst);
    for (const char* k : ignored)
        if (key == k) return;
    warning("unknown parameter '" + key + "': ignored");
}

void ScnParser::finish() {
    // Fog (inventory §4): a homogeneous medium of mean free path |fog_dens| and single-
    // scattering albedo fog_col, isotropic, outside objects and inside those with fog=1.
    const FileLoc file{path_, 0};
    if (fog_) {
        const double mfp = std::fabs(fog_dens_);
        if (!(mfp > 0.0) || !std::isfinite(mfp)) {
            diag_.warning(file, "fog_dens=" + num_str(fog_dens_) + " is not a usable mean free path: fog off");
        } else {
            const auto sigma_t = static_cast<float>(1.0 / mfp);
            const Vec3 albedo = glm::clamp(fog_col_, Vec3(0.0f), Vec3(1.0f));
            if (albedo != fog_col_) warning("fog_col clamped to [0, 1] (it is an albedo)");
            scene_.fog.enabled = true;
            scene_.fog.medium.sigma_s = albedo * sigma_t;
            scene_.fog.medium.sigma_a = (Vec3(1.0f) - albedo) * sigma_t;
            scene_.fog.medium.g = 0.0f;
            diag_.info(file, "fog: mean free path " + num_str(mfp) + ", albedo " + num_str(albedo.x) +
                                 "," + num_str(albedo.y) + "," + num_str(albedo.z) + " (isotropic)");
        }
    }
    std::map<int, MaterialId> foggy;  // seed material -> its copy with the fog inside
    const int nmat = static_cast<int>(scene_.materials.size());
    for (PendingObject& p : objects_) {
        int m = p.seed_material;
        if (m < -1 || m >= nmat) {
            diag_.warning({path_, p.line}, "material index " + std::to_string(m) +
                                               " does not exist (" + std::to_string(nmat) +
                                               " materials): using the default material");
            m = -1;
        } else if (m == -1) {
            diag_.warning({path_, p.line},
                          "mat=-1: PTCR 2.0 drew a magenta checker; using the default material");
        }
        p.obj.material = m;
        if (p.fog && scene_.fog.enabled) {
            const MaterialDesc* md = m >= 0 ? &scene_.materials[static_cast<size_t>(m)] : nullptr;
            if (!md || !(md->transmission > 0.0f && md->thickness > 0.0f)) {
                diag_.warning({path_, p.line}, "fog=1 on an object that is not transparent: "
                                               "its interior is never reached, ignored");
            } else if (auto it = foggy.find(m); it != foggy.end()) {
                p.obj.material = it->second;
            } else {
                // The same fog fills the interior, on top of the glass's own absorption.
                MaterialDesc f = *md;
                f.name += " (fog inside)";
                Vec3 sa = scene_.fog.medium.sigma_a;
                if (std::isfinite(f.attenuation_distance) && f.attenuation_distance > 0.0f)
                    sa += -glm::log(glm::max(f.attenuation_color, Vec3(1e-6f))) / f.attenuation_distance;
                f.attenuation_distance = 1.0f;
                f.attenuation_color = glm::exp(-sa);
                f.interior_scattering = scene_.fog.medium.sigma_s;
                f.interior_g = 0.0f;
                p.obj.material = foggy[m] = scene_.add_material(std::move(f));
            }
        }
        scene_.add_object(std::move(p.obj));
    }

    // Camera (inventory §5). "SS(xy) = (x·tfov·asp, −y·tfov, −1)": the camera looks down -Z,
    // +Y up, rotated by the Euler angles (A.x roll, A.y yaw, A.z pitch) and placed at cam_pos.
    CameraDesc cam;
    cam.name = "scn camera";
    Mat4d r = seed_rotation(cam_rot_);
    Vec3d fwd = glm::normalize(transform_vector(r, {0, 0, -1}));
    cam.position = cam_pos_;
    cam.up = glm::normalize(transform_vector(r, {0, 1, 0}));
    cam.vfov_deg = std::clamp(fov_, 0.1, 179.9);  // "vertical FOV in degrees, clamped 0.1–179.9"
    // "The focal plane is z = −foc_t in camera space": the target sits on it.
    double foc = foc_t_ > 0.0 ? foc_t_ : 1.0;
    cam.target = cam.position + fwd * foc;
    cam.focus_distance = foc;
    if (bokeh_ && fstop_ > 0.0) cam.fstop = fstop_ * kFstopScale;
    if (bokeh_ && autofocus_)
        diag_.info(file, "autofocus: PTCR 2.0 refocused every frame; focusing at cam_foc_t=" +
                             num_str(foc));
    if (exposure_ != 1.0 && exposure_ > 0.0)
        diag_.warning(file, "cam_exp=" + num_str(exposure_) +
                                " is not stored in the scene; render with "
                                "--exposure " +
                                num_str(2.0 * std::log2(exposure_)) + " (it was applied squared)");
    scene_.add_camera(std::move(cam));

    // Sky (inventory §4). Sky off -> the ambient colour (black unless set), squared.
    if (!sky_) {
        scene_.background.color = squared(ambient_);
    } else if (skybox_on_ && !skybox_.empty()) {
        // The seed looked its equirectangular skybox up at u = (atan2(z, -x) + pi) / 2pi,
        // v = acos(y) / pi: our convention (docs/lights.md) mirrored in u and turned by 180
        // degrees. Its 8-bit samples were squared; we decode them from sRGB (close to it).
        std::optional<std::string> p = find_texture(skybox_);
        ImageLoadResult img;
        if (p) img = load_image_file(*p);
        if (img.image && img.image->width > 0 && img.image->channels > 0) {
            Image& im = *img.image;
            const auto ch = static_cast<size_t>(im.channels), w = static_cast<size_t>(im.width);
            for (size_t y = 0; y < static_cast<size_t>(im.height); ++y)
                for (size_t x = 0; x < w / 2; ++x)
                    for (size_t c = 0; c < ch; ++c) {
                        size_t i = (y * w + x) * ch + c, j = (y * w + (w - 1 - x)) * ch + c;
                        if (im.is_float()) std::swap(im.f32[i], im.f32[j]);
                        else std::swap(im.u8[i], im.u8[j]);
                    }
            im.name = *p + " (mirrored)";
            scene_.background.kind = BackgroundDesc::Kind::Map;
            scene_.background.color = Vec3(1.0f);
            scene_.background.rotation_deg = 180.0f;
            scene_.background.path = *p;
            scene_.background.image = scene_.add_image(std::move(im));
        } else {
            diag_.warning(file,
                          "skybox '" + skybox_ + "' not found or unreadable: black background");
        }
    } else {
        // The procedural sky becomes the physically based sky and its sun, in the direction
        // sun_pos gave (+Y rotated by its Euler angles). The seed's colour parameters belonged
        // to its ad-hoc model and have no counterpart.
        Vec3d a = glm::normalize(transform_vector(seed_rotation(sun_rot_), {0, 1, 0}));
        scene_.background.kind = BackgroundDesc::Kind::Sky;
        scene_.background.color = Vec3(1.0f);
        scene_.sun.enabled = true;
        scene_.sun.from_sky = true;
        scene_.sun.elevation_deg = static_cast<float>(glm::degrees(std::asin(std::clamp(a.y, -1.0, 1.0))));
        scene_.sun.azimuth_deg = static_cast<float>(glm::degrees(std::atan2(a.x, a.z)));
        if (sky_noon_ != Vec3(0.6f, 0.7f, 1.0f) || sky_dawn_ != Vec3(0.5f, 0.05f, 0.1f) ||
            sun_noon_ != Vec3(30, 25, 12) || sun_dawn_ != Vec3(18, 2, 0))
            diag_.info(file, "sky_noon/sky_dawn/sun_noon/sun_dawn are not used: the sky is the "
                             "physically based daylight model (docs/lights.md)");
    }
    // "Hard cap = opt.bounces ... The loop runs bounces+1 surface interactions": bounces
    // scattering events, our max_bounces.
    scene_.settings.max_bounces = bounces_;
    if (samples_ > 0) {
        scene_.settings.spp = samples_;
        diag_.info(file, "samples=" + std::to_string(samples_) +
                             " was PTCR 2.0's per-frame count (it "
                             "accumulated frames); --spp sets the total");
    }
}

}  // namespace

std::optional<MeshDesc> load_msh(const std::string& path, Diagnostics& diag) {
    const FileLoc loc{path, 0};
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diag.error(loc, "cannot open the .msh file");
        return std::nullopt;
    }
    std::error_code ec;
    std::uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        diag.error(loc, "cannot read the .msh file size");
        return std::nullopt;
    }
    auto read_u32 = [&](uint32_t& v) {
        unsigned char b[4];
        if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
        v = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
        return true;
    };
    uint32_t nv = 0, nf = 0;
    if (size < 8 || !read_u32(nv) || !read_u32(nf)) {
        diag.error(loc, "truncated .msh header (" + std::to_string(size) + " bytes; needs 8)");
        return std::nullopt;
    }
    if (nv > kMaxMshCount || nf > kMaxMshCount) {
        diag.error(loc, "absurd .msh counts (" + std::to_string(nv) + " vertices, " +
                            std::to_string(nf) + " faces; the limit is " +
                            std::to_string(kMaxMshCount) + ")");
        return std::nullopt;
    }
    const uint64_t need = 8 + 12 * uint64_t(nv) + 12 * uint64_t(nf);
    if (size < need) {
        diag.error(loc, "truncated .msh: " + std::to_string(nv) + " vertices and " +
                            std::to_string(nf) + " faces need " + std::to_string(need) +
                            " bytes, the file has " + std::to_string(size));
        return std::nullopt;
    }
    if (nv == 0 || nf == 0) {
        diag.error(loc, "empty .msh (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
                            " faces)");
        return std::nullopt;
    }
    if (size > need)
        diag.warning(loc,
                     std::to_string(size - need) + " trailing bytes after the .msh data ignored");
    MeshDesc m;
    m.name = fs::path(path).stem().string();
    m.positions.resize(nv);
    for (uint32_t i = 0; i < nv; ++i) {
        for (int c = 0; c < 3; ++c) {
            uint32_t bits = 0;
            if (!read_u32(bits)) {
                diag.error(loc, "read error in the .msh vertices");
                return std::nullopt;
            }
            float f = 0.0f;
            std::memcpy(&f, &bits, sizeof f);
            if (!std::isfinite(f)) {
                diag.error(loc, "vertex " + std::to_string(i) + " is not finite");
                return std::nullopt;
            }
            m.positions[i][c] = f;
        }
    }
    m.indices.resize(3 * size_t(nf));
    for (size_t i = 0; i < m.indices.size(); ++i) {
        if (!read_u32(m.indices[i])) {
            diag.error(loc, "read error in the .msh faces");
            return std::nullopt;
        }
        if (m.indices[i] >= nv) {
            diag.error(loc, "face " + std::to_string(i / 3) + " has vertex index " +
                                std::to_string(m.indices[i]) + " (only " + std::to_string(nv) +
                                " vertices)");
            return std::nullopt;
        }
    }
    set_smooth_normals(m);
    return m;
}

LoadResult load_scn(const std::string& path) {
    LoadResult r;
    const FileLoc loc{path, 0};
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        r.diagnostics.error(loc, fs::exists(path, ec) ? "not a regular file" : "no such file");
        return r;
    }
    std::uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        r.diagnostics.error(loc, "cannot read the file size");
        return r;
    }
    if (size == 0) {
        r.diagnostics.error(loc,
                            "empty file: a .scn has *Objects, *Materials and *Params sections");
        return r;
    }
    if (size > kMaxScnBytes) {
        r.diagnostics.error(loc, "file too large for a .scn (" + std::to_string(size) + " bytes)");
        return r;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        r.diagnostics.error(loc, "cannot open the file");
        return r;
    }
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(std::move(l));
    ScnParser parser(path, r.diagnostics);
    r.scene = parser.run(lines);
    return r;
}

}  // namespace ptcr
