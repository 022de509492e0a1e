// Wavefront OBJ + MTL import into a SceneDesc, through tinyobjloader 2.0rc10.
//
// Debian ships tinyobjloader as a compiled library (libtinyobjloader.so exports tinyobj::LoadObj
// and tinyobj::LoadMtl), so the importer only includes the header: defining
// TINYOBJLOADER_IMPLEMENTATION would duplicate the library.
//
// tinyobjloader parses, triangulates (quads by the shorter diagonal, n-gons by ear clipping),
// resolves negative indices and records smoothing groups and per-face materials. The importer
// adds what it does not do:
// - a cheap pre-scan of the text: it finds coordinates that tinyobjloader silently reads as 0
//   (NaN, Inf, non-numeric text), the line of every `v` statement, and the mtllib statements;
// - tinyobjloader aborts the whole file on one face with a zero or non-numeric index. Then the
//   offending f/l/p statements are commented out in memory (line numbers unchanged) and the
//   file is parsed once more;
// - MTL files are read by our own MaterialReader, so each material knows its file (texture
//   paths are relative to it) and which statements it really had: tinyobjloader fills defaults
//   (Kd 0.6 with map_Kd, Ni 1, Ns 1) that cannot be told from given values;
// - index and value checks, vertex de-duplication, normal generation, material mapping.
//
// The importer's parts are listed in engine/loaders/obj_internal.h; this file drives them.
#include "engine/loaders/obj_loader.h"
#include "engine/memory_budget.h"

#include <filesystem>
#include <istream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/loaders/obj_internal.h"
#include "engine/loaders/text_util.h"

namespace ptcr {

using namespace obj;
using text::FileText;
using text::plural;
namespace fs = std::filesystem;

namespace {

/// What tinyobjloader read from the OBJ text and the MTL files it named.
struct ParsedObj {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::unique_ptr<MtlReader> reader;
};

/// Parses the text; when tinyobjloader rejects an element line, comments the bad ones out and
/// retries once. Returns false (with an error) when the file cannot be parsed.
bool parse_obj(const std::string& path, FileText& text, const ObjScan& scan, ParsedObj& p,
               Diagnostics& diag) {
    bool ok = false;
    for (int attempt = 0; attempt < 2 && !ok; ++attempt) {
        p.attrib = tinyobj::attrib_t();
        p.shapes.clear();
        p.materials.clear();
        p.warn.clear();
        p.err.clear();
        p.reader = std::make_unique<MtlReader>(path, scan.mtllibs);
        MemoryBuf buf(text.data(), text.size());
        std::istream in(&buf);
        ok = tinyobj::LoadObj(&p.attrib, &p.shapes, &p.materials, &p.warn, &p.err, &in,
                              p.reader.get(),
                              /*triangulate=*/true, /*default_vcols_fallback=*/false);
        if (!ok && attempt == 0) {
            text.make_writable();
            const Sanitized fix = comment_out_bad_elements(text.data(), text.size());
            if (fix.commented == 0 && fix.blanked == 0) break;
            if (fix.commented)
                diag.warning({path, fix.first_line},
                             plural(fix.commented, "face/line/point statement",
                                    "face/line/point statements") +
                                 " with a zero or non-numeric index skipped");
        }
    }
    if (!ok) {
        std::string msg = p.err.substr(0, p.err.find('\n'));
        diag.error({path, line_in_message(msg)},
                   "cannot parse: " + (msg.empty() ? "tinyobjloader failed" : msg));
    }
    return ok;
}

/// Adds the materials in tinyobjloader's order, so its material ids index scene.materials.
void add_materials(ParsedObj& p, TextureCache& textures, SceneDesc& scene, Diagnostics& diag) {
    std::vector<tinyobj::material_t>& materials = p.materials;
    for (size_t i = 0; i < materials.size(); ++i) {
        MtlInfo fallback;
        const MtlInfo& info = i < p.reader->info.size() ? p.reader->info[i] : fallback;
        if (materials[i].name.empty()) materials[i].name = "material " + std::to_string(i);
        MtlInfo named = info;
        named.name = materials[i].name;
        scene.add_material(convert_material(materials[i], named, textures, diag));
    }
}

/// A shape's faces grouped by material, in order of first use.
struct MaterialBuckets {
    std::vector<int> order;  ///< material ids (-1 = none) in order of first use
    bool single = true;      ///< one material for all faces: no lists are made
    /// When not single: the faces of each material.
    std::map<int, std::vector<uint32_t>> faces;
};

/// Buckets the faces of `mesh` by material (an id out of range counts as none).
MaterialBuckets bucket_by_material(const tinyobj::mesh_t& mesh, size_t num_materials) {
    MaterialBuckets b;
    const size_t nf = mesh.num_face_vertices.size();
    auto material_of = [&](size_t f) {
        int mat = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
        return (mat < 0 || static_cast<size_t>(mat) >= num_materials) ? -1 : mat;
    };
    const int first_mat = material_of(0);
    for (size_t f = 1; f < nf && b.single; ++f) b.single = material_of(f) == first_mat;
    if (b.single) {
        b.order.push_back(first_mat);
    } else {
        for (size_t f = 0; f < nf; ++f) {
            const int mat = material_of(f);
            auto [it, inserted] = b.faces.try_emplace(mat);
            if (inserted) b.order.push_back(mat);
            it->second.push_back(static_cast<uint32_t>(f));
        }
    }
    return b;
}

/// Builds the meshes and objects: one per (shape, material), in the file's order.
class ObjectBuilder {
  public:
    ObjectBuilder(const ParsedObj& p, const AttribValidity& valid, SceneDesc& scene)
        : p_(p), valid_(valid), scene_(scene), stem_(scene.name) {}

    /// Adds the objects of one shape (its mesh triangulated first if needed).
    void add_shape(tinyobj::shape_t& shape);

    BuildStats stats;
    size_t lines_points = 0;  ///< line and point elements, which are ignored

  private:
    void add_object(const tinyobj::shape_t& shape, int mat, MeshDesc md);

    const ParsedObj& p_;
    const AttribValidity& valid_;
    SceneDesc& scene_;
    const std::string stem_;
    MeshScratch scratch_;
    std::map<std::string, int> name_count_;
};

void ObjectBuilder::add_shape(tinyobj::shape_t& shape) {
    lines_points += shape.lines.num_line_vertices.size() + shape.points.indices.size();
    tinyobj::mesh_t& mesh = shape.mesh;
    ensure_triangles(mesh);
    if (mesh.num_face_vertices.empty()) return;
    MaterialBuckets b = bucket_by_material(mesh, p_.materials.size());
    for (int mat : b.order) {
        MeshDesc md = build_mesh(p_.attrib, mesh, b.single ? nullptr : &b.faces[mat], valid_,
                                 scratch_, stats);
        if (!b.single) b.faces[mat] = {};
        if (md.indices.empty()) continue;
        add_object(shape, mat, std::move(md));
    }
}

/// Adds `md` and its object, named shape/material (" #2", " #3", ... when the name is taken).
void ObjectBuilder::add_object(const tinyobj::shape_t& shape, int mat, MeshDesc md) {
    std::string name =
        (shape.name.empty() ? stem_ : shape.name) + "/" +
        (mat >= 0 ? p_.materials[static_cast<size_t>(mat)].name : std::string("default"));
    if (int n = name_count_[name]++; n > 0) name += " #" + std::to_string(n + 1);
    md.name = name;
    ObjectDesc o;
    o.name = name;
    o.shape = ShapeKind::Mesh;
    o.mesh = scene_.add_mesh(std::move(md));
    o.material = mat;
    scene_.add_object(std::move(o));
}

/// Imports the file into r (the body of load_obj, which adds the handling of exceptions).
void import_obj(const std::string& path, uint64_t memory_budget, LoadResult& r) {
    Diagnostics& diag = r.diagnostics;
    const FileLoc file_loc{path, 0};
    FileText text;
    if (!text.open(path)) {
        diag.error(file_loc, "cannot read the file");
        return;
    }
    ObjScan scan = scan_obj(text.data(), text.size());
    // Refuse before parsing what would not fit: the parser's copy and ours (face corners are
    // indexed three times: positions, normals, UVs).
    if (auto e = check_memory(scan.v_lines.size() * kLoadBytesPerVertex + scan.faces * 3 * 16, memory_budget,
                              "loading " + std::to_string(scan.v_lines.size()) + " vertices and " +
                                  std::to_string(scan.faces) + " faces")) {
        diag.error(file_loc, *e);
        return;
    }
    ParsedObj p;
    if (!parse_obj(path, text, scan, p, diag)) return;
    diag.append(p.reader->diag);

    // tinyobjloader's warnings, summarised; index problems are reported from our own checks.
    const size_t dropped = report_parser_warnings(p.warn, path, diag);

    // Attribute values tinyobjloader accepted but that are unusable.
    AttribValidity valid = check_attributes(p.attrib, scan);
    report_attribute_problems(valid, scan, path, diag);

    SceneDesc scene;
    scene.name = fs::path(path).stem().string();
    TextureCache textures(scene, diag);
    add_materials(p, textures, scene, diag);

    ObjectBuilder objects(p, valid, scene);
    for (tinyobj::shape_t& shape : p.shapes) objects.add_shape(shape);
    objects.stats.bad_index_faces += dropped;
    report_build_problems(objects.stats, objects.lines_points, text.data(), text.size(), path,
                          diag);

    // An OBJ without faces cannot be rendered; say what was there instead.
    if (scene.objects.empty()) {
        diag.error(file_loc, no_faces_reason(scan, p.attrib));
        return;
    }
    r.scene = std::move(scene);
}

}  // namespace

LoadResult load_obj(const std::string& path, uint64_t memory_budget) {
    LoadResult r;
    const FileLoc file_loc{path, 0};
    try {
        import_obj(path, memory_budget, r);
    } catch (const std::bad_alloc&) {
        r.diagnostics.error(file_loc, "out of memory while loading");
        r.scene.reset();
    } catch (const std::exception& e) {
        r.diagnostics.error(file_loc, std::string("cannot load: ") + e.what());
        r.scene.reset();
    } catch (...) {
        r.diagnostics.error(file_loc, "cannot load: unexpected failure");
        r.scene.reset();
    }
    return r;
}

}  // namespace ptcr
