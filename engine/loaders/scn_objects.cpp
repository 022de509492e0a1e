// `.scn` objects: the first section's lines become primitives and meshes
// (engine/loaders/scn_translator.h). What the seed's object types, P, A and scale meant is
// docs/history.md#geometry and docs/history.md#transforms; the mesh search is
// docs/history.md#meshes-and-the-msh-format.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include "engine/loaders/scn_loader.h"
#include "engine/loaders/scn_translator.h"
#include "engine/loaders/text_util.h"
#include "engine/mesh_shapes.h"
#include "engine/scene_loader.h"

namespace ptcr::scn {

namespace {

namespace fs = std::filesystem;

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

bool known_type(const std::string& type) {
    return type == "poly" || type == "quad" || type == "sphere" || type == "voxel" ||
           type == "mesh";
}

}  // namespace

void Translator::object(const ObjectStatement& st) {
    here_ = st.loc;
    std::optional<ObjectHeader> h = object_header(st);
    if (!h) return;  // reported; its block (if any) is skipped with it
    const std::string& type = h->type;
    if (type == "mesh") {
        if (!st.has_close) {
            error("mesh object needs its file name inline: 'mesh P=... {NAME}'");
            return;
        }
        if (h->scale != 0.0) mesh_object(text::trim_space(st.body), *h);
        return;
    }
    const size_t need = (type == "poly" || type == "quad") ? 9 : 4;
    MeshDesc acc;
    acc.name = h->proto.obj.name;
    if (st.has_close) {
        // Inline body: one primitive.
        std::vector<double> v;
        if (!text::parse_number_list(st.body, need, v)) {
            error(type + " needs " + std::to_string(need) + " comma-separated numbers in '{...}'");
            return;
        }
        if (h->scale != 0.0) add_primitive(*h, v, h->proto.obj.name, acc);
    } else if (!st.opens_block) {
        error("unexpected text after '{' (a block starts at the end of the line)");
        return;
    } else {
        block_primitives(st, *h, need, acc);
    }
    if (!acc.positions.empty()) {
        // Quads and polys scale their corners by P.w and then move by P.xyz: the object
        // transform is T(P) * S(P.w) over the raw (already rotated) corners. A is recorded by
        // the seed but not re-applied to them (docs/history.md#transforms).
        PendingObject o = h->proto;
        o.obj.shape = ShapeKind::Mesh;
        o.obj.mesh = scene_.add_mesh(std::move(acc));
        o.obj.transform = translation_matrix(h->pos) * scale_matrix(Vec3d(h->scale));
        objects_.push_back(std::move(o));
    }
}

/// Reads the words before '{'. A missing P.w stays 0, as in the seed; the other fields default
/// to mat=0 bvh=1 lig=0 fog=0. Nothing (reported) when the object cannot be built.
std::optional<ObjectHeader> Translator::object_header(const ObjectStatement& st) {
    if (st.type.empty()) {
        error("object line without a type");
        return std::nullopt;
    }
    if (!known_type(st.type)) {
        error("unknown object type '" + st.type +
              "' (expected poly, quad, sphere, voxel or mesh)");
        return std::nullopt;
    }
    ObjectHeader h;
    h.type = st.type;
    h.proto.line = here_.line;
    std::vector<double> p4, a3{0.0, 0.0, 0.0};
    bool have_p = false;
    for (const Field& f : st.fields) {
        int iv = 0;
        if (f.key == "P") {
            const std::string& val = f.value;
            std::string v4 = std::count(val.begin(), val.end(), ',') == 2 ? val + ",0" : val;
            if (!text::parse_number_list(v4, 4, p4)) {
                error("bad position 'P=" + val + "' (expected P=x,y,z,scale)");
                return std::nullopt;
            }
            have_p = true;
        } else if (f.key == "A") {
            if (!text::parse_number_list(f.value, 3, a3))
                error("bad angles 'A=" + f.value + "' (expected A=x,y,z in radians)");
        } else if (f.key == "mat" && text::parse_int(f.value, iv)) {
            h.proto.seed_material = iv;
        } else if ((f.key == "bvh" || f.key == "lig") && text::parse_int(f.value, iv)) {
            // Acceleration and importance-sampling hints: every emitter is light-sampled here.
        } else if (f.key == "fog" && text::parse_int(f.value, iv)) {
            h.proto.fog = iv != 0;
        } else {
            error("unknown or malformed object field '" + f.text + "'");
        }
    }
    if (!have_p) {
        error("object without 'P=x,y,z,scale'");
        return std::nullopt;
    }
    if (!st.has_brace) {
        error("object line without '{'");
        return std::nullopt;
    }
    h.pos = Vec3d(p4[0], p4[1], p4[2]);
    h.scale = p4[3];
    // A degenerate object still has its block read, so its lines are checked.
    if (!(h.scale != 0.0))
        warning("object scale P.w is 0 (a degenerate object in PTCR 2.0): skipped");
    h.angles = Vec3d(a3[0], a3[1], a3[2]);
    h.proto.obj.name = h.type + " (line " + std::to_string(here_.line) + ")";
    return h;
}

/// One primitive per block line. As in the seed, a line with fewer numbers than a primitive
/// needs keeps the previous line's values for the rest (with a warning here).
void Translator::block_primitives(const ObjectStatement& st, const ObjectHeader& h, size_t need,
                                  MeshDesc& acc) {
    const std::string& type = h.type;
    std::vector<double> prev(need, 0.0);
    int count = 0;
    for (const BlockLine& bl : st.block) {
        here_ = bl.loc;
        std::vector<std::string> parts = text::split(bl.text, ',');
        if (parts.size() > need) {
            error("too many numbers for a " + type + " (expected " + std::to_string(need) + ")");
            continue;
        }
        bool ok = true;
        for (size_t k = 0; k < parts.size(); ++k) ok = ok && text::parse_double(parts[k], prev[k]);
        if (!ok) {
            error("malformed " + type + " line '" + bl.text + "'");
            continue;
        }
        if (parts.size() < need)
            warning("only " + std::to_string(parts.size()) + " of " + std::to_string(need) +
                    " numbers: the rest carry over from the previous line, as in PTCR 2.0");
        if (h.scale != 0.0)
            add_primitive(h, prev, h.proto.obj.name + " #" + std::to_string(count), acc);
        ++count;
    }
    if (!st.block_closed) diag_.error(st.loc, "block opened with '{' is not closed by a '}' line");
}

/// Quads and polys go into `acc` (the object's mesh); spheres and voxels become objects of
/// their own.
void Translator::add_primitive(const ObjectHeader& h, const std::vector<double>& v,
                               const std::string& name, MeshDesc& acc) {
    if (h.type == "quad") {
        // Corners A, B, C span a parallelogram (U = B - A, V = C - A): the fourth is B + C - A.
        Vec3 a = to_vec3(v, 0), b = to_vec3(v, 3), c = to_vec3(v, 6);
        if (glm::length(glm::cross(b - a, c - a)) <= 0.0f) {
            warning("degenerate quad (zero area): skipped");
            return;
        }
        append_mesh(acc, make_quad_from_corners(a, b, b + c - a, c));
    } else if (h.type == "poly") {
        MeshDesc t;
        t.positions = {to_vec3(v, 0), to_vec3(v, 3), to_vec3(v, 6)};
        t.indices = {0, 1, 2};
        append_mesh(acc, t);
    } else {
        // Spheres and voxels scale only their radius or half-side by P.w; their centre is
        // Q + P, not multiplied by P.w. Voxels are always axis-aligned cubes, so no rotation.
        double r = v[3] * h.scale;
        if (!(std::fabs(r) > 0.0)) {
            warning(h.type + " with zero radius / half-side: skipped");
            return;
        }
        PendingObject o = h.proto;
        o.obj.name = name;
        o.obj.shape = h.type == "sphere" ? ShapeKind::Sphere : ShapeKind::Box;
        Vec3d centre = Vec3d(v[0], v[1], v[2]) + h.pos;
        o.obj.transform = translation_matrix(centre) * scale_matrix(Vec3d(std::fabs(r)));
        objects_.push_back(std::move(o));
    }
}

/// `body`: the trimmed text between the braces, the mesh's name. A name is loaded once.
void Translator::mesh_object(const std::string& body, const ObjectHeader& h) {
    if (body.empty() || body.find_first_of(" \t") != std::string::npos) {
        error("bad mesh name '" + body + "' (one word, resolved like PTCR 2.0's load_mesh)");
        return;
    }
    MeshId id = -1;
    auto cached = mesh_cache_.find(body);
    if (cached != mesh_cache_.end()) {
        id = cached->second;
    } else {
        std::optional<MeshDesc> m = load_mesh_file(body);
        if (!m) return;
        m->name = body;
        id = scene_.add_mesh(std::move(*m));
        mesh_cache_[body] = id;
    }
    // The seed rotated a mesh by A when loading it, then scaled by P.w and moved by P.xyz at
    // hit time: world = T(P) * S(P.w) * R(A) (uniform scale commutes with the rotation).
    PendingObject o = h.proto;
    o.obj.name = body;
    o.obj.shape = ShapeKind::Mesh;
    o.obj.mesh = id;
    o.obj.transform =
        translation_matrix(h.pos) * scale_matrix(Vec3d(h.scale)) * seed_rotation(h.angles);
    objects_.push_back(std::move(o));
}

/// The seed's mesh search: a name without a folder gets objects/ in front, then NAME.msh, else
/// NAME.obj. It resolved against its working directory (the parent of scenes/); here: the
/// .scn's folder, then its parent, then the bare name next to the .scn.
std::optional<MeshDesc> Translator::load_mesh_file(const std::string& name) {
    fs::path n(name);
    fs::path prefixed = n.has_parent_path() ? n : fs::path("objects") / n;
    const fs::path stems[] = {dir_ / prefixed, dir_ / ".." / prefixed, dir_ / n};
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
            const std::string resolved = p.lexically_normal().string();
            if (p.extension() == ".msh") return load_msh_mesh(name, resolved);
            return load_obj_mesh(name, resolved);
        }
    }
    error("mesh '" + name + "' not found (looked for objects/" + name +
          ".msh/.obj next to the .scn file, one folder up, and beside it)");
    return std::nullopt;
}

/// Every message of load_msh, warnings included, is an error at the object's line.
std::optional<MeshDesc> Translator::load_msh_mesh(const std::string& name,
                                                  const std::string& resolved) {
    Diagnostics md;
    std::optional<MeshDesc> m = load_msh(resolved, md);
    for (const Diagnostic& d : md.all()) diag_.error(here_, "mesh '" + name + "': " + d.message);
    return m;
}

/// An OBJ through the project's importer, its objects merged into one mesh in world space:
/// the seed kept only positions and faces and ignored the OBJ's materials. Its errors and
/// warnings are repeated at the object's line (its notes are dropped).
std::optional<MeshDesc> Translator::load_obj_mesh(const std::string& name,
                                                  const std::string& resolved) {
    LoadResult sub = load_scene(resolved);
    for (const Diagnostic& d : sub.diagnostics.all()) {
        if (d.severity == Severity::Info) continue;
        std::string msg = "mesh '" + name + "': " + format_diagnostic(d);
        if (d.severity == Severity::Error)
            diag_.error(here_, msg);
        else
            diag_.warning(here_, msg);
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

}  // namespace ptcr::scn
