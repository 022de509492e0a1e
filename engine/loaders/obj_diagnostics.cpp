// The OBJ importer's summaries of what it skipped or repaired: tinyobjloader's warnings
// (counted, not one per face), unusable attribute values, problems met while building meshes,
// and why a file gave nothing to render (engine/loaders/obj_internal.h).
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine/loaders/obj_internal.h"
#include "engine/loaders/text_util.h"

namespace ptcr::obj {

using text::join;
using text::plural;

size_t report_parser_warnings(const std::string& warn, const std::string& path,
                              Diagnostics& diag) {
    const FileLoc file_loc{path, 0};
    std::set<std::string> unknown_materials;
    size_t degenerate = 0, dropped = 0;
    std::istringstream lines(warn);
    for (std::string msg; std::getline(lines, msg);) {
        if (msg.empty() || msg == ".") continue;
        if (msg.find("Degenerated face") != std::string::npos) {
            ++degenerate;
            continue;
        }
        if (msg.find("Face with invalid vertex index") != std::string::npos) {
            ++dropped;  // a quad tinyobjloader skipped itself
            continue;
        }
        if (msg.find("indices out of bounds") != std::string::npos ||
            msg.find("Failed to load material file") != std::string::npos ||
            msg.find("Material file [") != std::string::npos)
            continue;
        size_t q = msg.find("material [ '");
        if (q != std::string::npos && msg.find("not found in .mtl") != std::string::npos) {
            size_t b = q + 12, e = msg.find("' ]", b);
            unknown_materials.insert(
                msg.substr(b, e == std::string::npos ? std::string::npos : e - b));
            continue;
        }
        diag.warning({path, line_in_message(msg)}, msg);
    }
    if (degenerate)
        diag.warning(file_loc, plural(degenerate, "face", "faces") +
                                   " with fewer than 3 vertices skipped");
    if (!unknown_materials.empty()) {
        std::vector<std::string> names(unknown_materials.begin(), unknown_materials.end());
        diag.warning(file_loc, "usemtl names a material no MTL file defines (" + join(names) +
                                   "); those faces use the default grey diffuse material");
    }
    return dropped;
}

void report_attribute_problems(const AttribValidity& valid, const ObjScan& scan,
                               const std::string& path, Diagnostics& diag) {
    if (valid.bad_positions) {
        int line = 0;
        for (size_t i = 0; i < valid.position.size() && !line; ++i)
            if (!valid.position[i] && i < scan.v_lines.size()) line = scan.v_lines[i];
        diag.warning(
            {path, line},
            plural(valid.bad_positions, "vertex has", "vertices have") +
                " NaN, infinite or non-numeric coordinates; faces using them are skipped");
    }
    if (scan.short_v)
        diag.warning({path, scan.first_short_v_line},
                     plural(scan.short_v, "vertex has", "vertices have") +
                         " fewer than 3 coordinates (missing ones read as 0)");
    if (valid.bad_normals)
        diag.warning({path, scan.bad_vn.empty() ? 0 : scan.bad_vn.front().line},
                     plural(valid.bad_normals, "normal is", "normals are") +
                         " zero, NaN, infinite or non-numeric; generated normals used instead");
    if (valid.bad_texcoords)
        diag.warning(
            {path, scan.bad_vt.empty() ? 0 : scan.bad_vt.front().line},
            plural(valid.bad_texcoords, "texture coordinate is", "texture coordinates are") +
                " NaN, infinite or non-numeric; (0, 0) used instead");
}

void report_build_problems(const BuildStats& stats, size_t lines_points, const char* text,
                           size_t size, const std::string& path, Diagnostics& diag) {
    const FileLoc file_loc{path, 0};
    if (stats.bad_index_faces) {
        int line = first_out_of_range_face_line(text, size);
        diag.warning({path, line}, plural(stats.bad_index_faces, "face", "faces") +
                                       " with out-of-range vertex indices skipped");
    }
    if (stats.bad_position_faces)
        diag.warning(file_loc,
                     plural(stats.bad_position_faces, "face", "faces") +
                         " skipped (vertices with NaN, infinite or non-numeric coordinates)");
    if (stats.bad_normal_refs)
        diag.warning(
            file_loc,
            plural(stats.bad_normal_refs, "face corner", "face corners") +
                " with an out-of-range or unusable normal index; normals generated there");
    if (stats.bad_texcoord_refs)
        diag.warning(
            file_loc,
            plural(stats.bad_texcoord_refs, "face corner", "face corners") +
                " with an out-of-range or unusable texture coordinate index; (0, 0) used");
    if (lines_points)
        diag.info(file_loc, plural(lines_points, "line/point element", "line/point elements") +
                                " ignored (PTCR renders surfaces only)");
}

std::string no_faces_reason(const ObjScan& scan, const tinyobj::attrib_t& attrib) {
    if (scan.statements == 0) return "empty file: no vertices or faces";
    if (attrib.vertices.empty() && scan.faces == 0)
        return "no vertices or faces (is this an OBJ file?)";
    if (scan.faces == 0)
        return "no faces (" + plural(attrib.vertices.size() / 3, "vertex", "vertices") + " only)";
    return "no usable faces: all " + plural(scan.faces, "face was", "faces were") + " skipped";
}

}  // namespace ptcr::obj
