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

LoadResult load_obj(const std::string& path) {
    LoadResult r;
    Diagnostics& diag = r.diagnostics;
    const FileLoc file_loc{path, 0};
    try {
        FileText text;
        if (!text.open(path)) {
            diag.error(file_loc, "cannot read the file");
            return r;
        }
        ObjScan scan = scan_obj(text.data(), text.size());

        // Parse; when tinyobjloader rejects an element line, comment the bad ones out and retry.
        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> materials;
        std::string warn, err;
        std::unique_ptr<MtlReader> reader;
        bool ok = false;
        for (int attempt = 0; attempt < 2 && !ok; ++attempt) {
            attrib = tinyobj::attrib_t();
            shapes.clear();
            materials.clear();
            warn.clear();
            err.clear();
            reader = std::make_unique<MtlReader>(path, scan.mtllibs);
            MemoryBuf buf(text.data(), text.size());
            std::istream in(&buf);
            ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, reader.get(),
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
            std::string msg = err.substr(0, err.find('\n'));
            diag.error({path, line_in_message(msg)},
                       "cannot parse: " + (msg.empty() ? "tinyobjloader failed" : msg));
            return r;
        }
        diag.append(reader->diag);

        // tinyobjloader's warnings, summarised; index problems are reported from our own checks.
        const size_t dropped = report_parser_warnings(warn, path, diag);

        // Attribute values tinyobjloader accepted but that are unusable.
        AttribValidity valid = check_attributes(attrib, scan);
        report_attribute_problems(valid, scan, path, diag);

        SceneDesc scene;
        scene.name = fs::path(path).stem().string();

        // Materials, in tinyobjloader's order so its material ids index scene.materials.
        TextureCache textures(scene, diag);
        for (size_t i = 0; i < materials.size(); ++i) {
            MtlInfo fallback;
            const MtlInfo& info = i < reader->info.size() ? reader->info[i] : fallback;
            if (materials[i].name.empty()) materials[i].name = "material " + std::to_string(i);
            MtlInfo named = info;
            named.name = materials[i].name;
            scene.add_material(convert_material(materials[i], named, textures, diag));
        }

        // One object per (shape, material), each with its own mesh.
        MeshScratch scratch;
        BuildStats stats;
        size_t lines_points = 0;
        std::map<std::string, int> name_count;
        const std::string stem = scene.name;
        for (tinyobj::shape_t& shape : shapes) {
            lines_points += shape.lines.num_line_vertices.size() + shape.points.indices.size();
            tinyobj::mesh_t& mesh = shape.mesh;
            ensure_triangles(mesh);
            const size_t nf = mesh.num_face_vertices.size();
            if (nf == 0) continue;
            // Bucket faces by material, in order of first use (no list when there is one).
            std::vector<int> order;
            std::map<int, std::vector<uint32_t>> buckets;
            auto material_of = [&](size_t f) {
                int mat = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
                return (mat < 0 || static_cast<size_t>(mat) >= materials.size()) ? -1 : mat;
            };
            const int first_mat = material_of(0);
            bool single = true;
            for (size_t f = 1; f < nf && single; ++f) single = material_of(f) == first_mat;
            if (single) {
                order.push_back(first_mat);
            } else {
                for (size_t f = 0; f < nf; ++f) {
                    const int mat = material_of(f);
                    auto [it, inserted] = buckets.try_emplace(mat);
                    if (inserted) order.push_back(mat);
                    it->second.push_back(static_cast<uint32_t>(f));
                }
            }
            for (int mat : order) {
                MeshDesc md = build_mesh(attrib, mesh, single ? nullptr : &buckets[mat], valid,
                                         scratch, stats);
                if (!single) buckets[mat] = {};
                if (md.indices.empty()) continue;
                std::string name =
                    (shape.name.empty() ? stem : shape.name) + "/" +
                    (mat >= 0 ? materials[static_cast<size_t>(mat)].name : std::string("default"));
                if (int n = name_count[name]++; n > 0) name += " #" + std::to_string(n + 1);
                md.name = name;
                ObjectDesc o;
                o.name = name;
                o.shape = ShapeKind::Mesh;
                o.mesh = scene.add_mesh(std::move(md));
                o.material = mat;
                scene.add_object(std::move(o));
            }
        }

        stats.bad_index_faces += dropped;
        report_build_problems(stats, lines_points, text.data(), text.size(), path, diag);

        // An OBJ without faces cannot be rendered; say what was there instead.
        if (scene.objects.empty()) {
            diag.error(file_loc, no_faces_reason(scan, attrib));
            return r;
        }
        r.scene = std::move(scene);
    } catch (const std::bad_alloc&) {
        diag.error(file_loc, "out of memory while loading");
        r.scene.reset();
    } catch (const std::exception& e) {
        diag.error(file_loc, std::string("cannot load: ") + e.what());
        r.scene.reset();
    } catch (...) {
        diag.error(file_loc, "cannot load: unexpected failure");
        r.scene.reset();
    }
    return r;
}

}  // namespace ptcr
