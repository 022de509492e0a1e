#pragma once
// Internals of the OBJ + MTL importer (engine/loaders/obj_loader.h), shared by obj_loader.cpp
// (parsing through tinyobjloader, objects per material), obj_text.cpp (tinyobjloader's
// stream source and message lines; the generic text helpers are engine/loaders/text_util.h),
// obj_scan.cpp (the pre-scan and repair of the OBJ text), obj_mtl.cpp
// (MTL files), obj_mesh.cpp (attribute checks, vertex welding, generated normals),
// obj_textures.cpp (images, packed images, textures), obj_material.cpp (the MTL -> PBR
// mapping) and obj_diagnostics.cpp (summaries of what was skipped or repaired). Not part of the
// engine's API.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/loaders/obj_text.h"
#include "engine/scene_desc.h"

namespace ptcr::obj {

// --- Pre-scan of the OBJ text (obj_scan.cpp) ---------------------------------------------

struct MtllibStatement {
    int line = 0;
    std::vector<std::string> names;
};

struct BadAttr {
    uint32_t ordinal;  ///< 0-based index among statements of its kind
    int line;
};

struct ObjScan {
    std::vector<int> v_lines;                    ///< line of each `v` statement
    std::vector<BadAttr> bad_v, bad_vn, bad_vt;  ///< non-numeric text (nan, inf, garbage)
    size_t short_v = 0;  ///< `v` with fewer than 3 coordinates (tinyobjloader uses 0)
    int first_short_v_line = 0;
    size_t faces = 0, statements = 0;
    std::vector<MtllibStatement> mtllibs;
};

/// Coordinates tinyobjloader would silently read as 0, the line of every `v` statement, and
/// the mtllib statements.
ObjScan scan_obj(const char* text, size_t size);

/// What comment_out_bad_elements changed.
struct Sanitized {
    size_t blanked = 0;    ///< trailing comments removed from f/l/p statements
    size_t commented = 0;  ///< statements commented out
    int first_line = 0;    ///< of the first statement commented out
};

/// Makes the text acceptable to tinyobjloader after it rejected an element line: trailing
/// comments on f/l/p statements are blanked (it reads "#" as a zero index), and statements with
/// a zero or non-numeric index are commented out. Edits in place keep every line number.
Sanitized comment_out_bad_elements(char* base, size_t size);

/// The first f statement with an index outside the data read so far (diagnostics only: run
/// when the mesh build found such faces).
int first_out_of_range_face_line(const char* text, size_t size);

// --- MTL files (obj_mtl.cpp) -------------------------------------------------------------

struct MtlStatement {
    int line = 0;
    std::string rest;  ///< the text after the keyword, trimmed
};

/// What the MTL text said for one material (tinyobjloader's material_t has only values).
struct MtlInfo {
    std::string file;  ///< the MTL path
    std::string name;
    int line = 0;                                    ///< line of `newmtl`
    std::map<std::string, MtlStatement> statements;  ///< the last statement of each keyword

    const MtlStatement* find(const char* key) const {
        auto it = statements.find(key);
        return it == statements.end() ? nullptr : &it->second;
    }
    bool has(const char* key) const { return find(key) != nullptr; }
    int line_of(const char* key) const {
        const MtlStatement* s = find(key);
        return s ? s->line : line;
    }
};

/// Splits an MTL text into materials exactly as tinyobjloader's LoadMtl does: a material is
/// stored when the next `newmtl` starts and it has a name, and the last one always.
std::vector<MtlInfo> scan_mtl(const std::string& text, const std::string& file);

/// Loads MTL files for tinyobjloader, relative to the OBJ file, recording where each material
/// came from. All names of one mtllib statement are loaded (tinyobjloader stops at the first
/// that loads), each file once.
class MtlReader : public tinyobj::MaterialReader {
  public:
    MtlReader(std::string obj_path, const std::vector<MtllibStatement>& mtllibs);

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* map, std::string* warn, std::string* err) override;

    std::vector<MtlInfo> info;  ///< parallel to the materials vector
    Diagnostics diag;

  private:
    bool load(const std::string& name, int line, std::vector<tinyobj::material_t>* materials,
              std::map<std::string, int>* map);

    std::string obj_path_;
    std::filesystem::path obj_dir_;
    const std::vector<MtllibStatement>& mtllibs_;
    size_t next_statement_ = 0;
    std::set<std::string> attempted_, loaded_;
};

// --- Meshes (obj_mesh.cpp) ---------------------------------------------------------------

inline float clamp01(float x) { return std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f; }

/// Which attribute values are usable (finite, numeric text, non-zero normals).
struct AttribValidity {
    std::vector<uint8_t> position, normal, texcoord;
    size_t bad_positions = 0, bad_normals = 0, bad_texcoords = 0;
};

/// Marks the values tinyobjloader read that are unusable (non-finite, zero normals, or text
/// the pre-scan found non-numeric).
AttribValidity check_attributes(const tinyobj::attrib_t& a, const ObjScan& scan);

/// Problems met while building meshes, summed over the file.
struct BuildStats {
    size_t bad_index_faces = 0;     ///< position index out of range: face skipped
    size_t bad_position_faces = 0;  ///< a vertex with NaN/Inf/non-numeric coordinates: skipped
    size_t bad_normal_refs = 0;     ///< normal index out of range or unusable: generated
    size_t bad_texcoord_refs = 0;   ///< texcoord index out of range or unusable: (0, 0)
};

/// Scratch shared by all meshes of a file: heads of per-position chains (vertices that use a
/// position; smoothing slots at a position), indexed by OBJ position and reset after each mesh
/// by visiting only the entries used, so a file with many small meshes stays linear.
struct MeshScratch {
    std::vector<int32_t> vertex_head, slot_head;
};

/// Builds the mesh of the triangles `faces` of `m` (null: all of them; tinyobjloader's output
/// is already triangulated, see ensure_triangles).
///
/// Vertices are de-duplicated per (position, normal, texcoord) index triple. Missing normals
/// are generated, area-weighted (the sum of the unnormalised face cross products), from the
/// faces that share the OBJ position, respecting smoothing groups as tinyobjloader exposes them
/// (per-face ids, 0 = `s off` or no `s` statement): when every face of the mesh is 0 the whole
/// mesh is smoothed (files without `s` statements, such as scans, expect smooth shading);
/// otherwise faces of group g > 0 are smoothed with the faces of group g, and faces of group 0
/// are flat. Faces sharing a position but not its index (such as the Cornell box's walls) are
/// never smoothed together.
///
/// Memory is kept lean on purpose: on the project's VM, first-touch page faults cost more than
/// the arithmetic for an 871k-triangle mesh.
MeshDesc build_mesh(const tinyobj::attrib_t& a, const tinyobj::mesh_t& m,
                    const std::vector<uint32_t>* faces, const AttribValidity& ok,
                    MeshScratch& scratch, BuildStats& stats);

/// tinyobjloader's output with every face a triangle (it triangulates already; this is only a
/// guard so the mesh builder can assume three corners per face).
void ensure_triangles(tinyobj::mesh_t& m);

// --- Textures (obj_textures.cpp) ---------------------------------------------------------

/// Which channel of `img` holds a scalar map: the -imfchan option when given (r, g, b, m =
/// matte/alpha, l = luminance: -1), else alpha for alpha maps that have one, else red.
int scalar_channel(const Image& img, const std::string& statement, char imfchan, bool alpha_map);

/// The sources of a packed image: each output channel from (image, channel), or a constant.
struct PackSource {
    const Image* image = nullptr;
    int channel = 0;    ///< -1 = luminance
    bool srgb = false;  ///< float source into an sRGB slot
    uint8_t constant = 255;
};
struct PackRequest {
    std::string name;
    int channels = 3;
    PackSource src[4];
};

/// Images and textures of the scene, each file loaded once.
class TextureCache {
  public:
    TextureCache(SceneDesc& scene, Diagnostics& diag) : scene_(scene), diag_(diag) {}

    /// The image for a texture statement of `mtl` (path relative to the MTL file). A file that
    /// cannot be found or decoded becomes the missing-texture placeholder, with a warning.
    ImageId image(const std::string& written, const MtlInfo& mtl, int line,
                  bool* loaded = nullptr);
    TextureId texture(ImageId image, WrapMode wrap);
    /// A packed image (metallic-roughness, colour + alpha), made once per name. The request's
    /// images are read before the new one is added.
    ImageId packed(const PackRequest& req);

    const Image& get(ImageId id) const { return scene_.images[static_cast<size_t>(id)]; }

    /// Drops an image that turned out to be unneeded, when nothing else can refer to it yet
    /// (it is the newest image and has no texture).
    void discard(ImageId id);

    /// Texture paths are relative to the MTL file. Windows separators are accepted, and a path
    /// that does not exist is retried as a bare file name next to the MTL file (models are often
    /// exported with absolute paths of another machine).
    static std::string resolve(std::string written, const std::string& mtl_file);

  private:
    SceneDesc& scene_;
    Diagnostics& diag_;
    std::map<std::string, ImageId> images_, composites_;
    std::set<ImageId> loaded_;
    std::map<std::pair<ImageId, int>, TextureId> textures_;
};

/// Whether an image looks like a tangent-space normal map: mostly blue (z up), red and green
/// around the middle, not grey. Sampled on a grid of at most 64 x 64 pixels.
bool looks_like_normal_map(const Image& img);

// --- Materials (obj_material.cpp) --------------------------------------------------------

/// Converts one tinyobjloader material (the mapping is described at the definition).
MaterialDesc convert_material(const tinyobj::material_t& tm, const MtlInfo& info,
                              TextureCache& tex, Diagnostics& diag);

// --- Diagnostics (obj_diagnostics.cpp): each a summary, not one message per face ----------

/// tinyobjloader's warnings, summarised (index problems are reported from our own checks).
/// Returns how many faces it dropped itself (quads with an invalid vertex index).
size_t report_parser_warnings(const std::string& warn, const std::string& path,
                              Diagnostics& diag);

/// Attribute values tinyobjloader accepted but that are unusable.
void report_attribute_problems(const AttribValidity& valid, const ObjScan& scan,
                               const std::string& path, Diagnostics& diag);

/// What the mesh build skipped or repaired, and the line and point elements ignored. `text` is
/// the OBJ text, searched for the first out-of-range face only when there is one.
void report_build_problems(const BuildStats& stats, size_t lines_points, const char* text,
                           size_t size, const std::string& path, Diagnostics& diag);

/// Why a file gave no objects to render: what was there instead.
std::string no_faces_reason(const ObjScan& scan, const tinyobj::attrib_t& attrib);

}  // namespace ptcr::obj
