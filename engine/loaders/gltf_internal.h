#pragma once
// Internals of the glTF importer, shared by gltf_loader.cpp (files, GLB, extensions, scene
// choice), gltf_scene.cpp (nodes, instances, cameras, lights), gltf_accessor.cpp
// (bounds-checked buffer reads), gltf_mesh.cpp (primitives, generated normals and tangents)
// and gltf_material.cpp (images, textures, materials).
// Not part of the engine's API.
#include <tiny_gltf.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr::gltf {

/// One load in progress: the parsed model, where diagnostics go, and the caches that map
/// glTF indices to SceneDesc ids (each glTF image, texture, material and primitive is
/// converted at most once, on first use).
struct Context {
    Context(const tinygltf::Model& m, std::string path, std::string dir, SceneDesc& s,
            Diagnostics& d)
        : model(m), file(std::move(path)), base_dir(std::move(dir)), scene(s), diag(d) {}

    const tinygltf::Model& model;
    std::string file;      ///< the path as given; every diagnostic names it
    std::string base_dir;  ///< the file's folder: relative URIs resolve against it
    SceneDesc& scene;
    Diagnostics& diag;

    static constexpr int kUnset = -2;  ///< cache entry not converted yet (-1 = failed / none)
    std::vector<ImageId> image_ids;
    std::vector<TextureId> texture_ids;
    std::vector<MaterialId> material_ids;
    std::vector<std::vector<MeshId>> primitive_meshes;  ///< [mesh][primitive]
    MaterialId default_material = -1;

    void error(const std::string& m) { diag.error({file, 0}, m); }
    void warning(const std::string& m) { diag.warning({file, 0}, m); }
    void info(const std::string& m) { diag.info({file, 0}, m); }
};

/// "name[index]", the JSON path of an array element.
std::string json_path(const char* array, int index);

/// obj[key] when obj is a JSON object that has it (tinygltf keeps extensions as JSON values).
inline const tinygltf::Value* member(const tinygltf::Value& obj, const char* key) {
    if (!obj.IsObject() || !obj.Has(key)) return nullptr;
    return &obj.Get(key);
}
inline const tinygltf::Value* find_extension(const tinygltf::ExtensionMap& ext, const char* name) {
    auto it = ext.find(name);
    return it == ext.end() ? nullptr : &it->second;
}
/// An integer member, or `def` when absent or not a number.
inline int integer(const tinygltf::Value& obj, const char* key, int def) {
    const tinygltf::Value* v = member(obj, key);
    return v && v->IsNumber() ? v->GetNumberAsInt() : def;
}

// --- Accessors (gltf_accessor.cpp) -------------------------------------------------------

/// An accessor decoded to floats: `count` elements of `components` values each.
struct FloatData {
    std::vector<float> values;
    size_t count = 0;
    int components = 0;
    const float* at(size_t i) const { return values.data() + i * static_cast<size_t>(components); }
};

/// Upper bound on decoded values per accessor (1 GiB of floats): larger claims are refused
/// before allocating.
inline constexpr size_t kMaxAccessorValues = size_t(1) << 28;

/// Reads accessors[index] (SCALAR or VECn, any component type) as floats, applying the spec's
/// normalization for normalized integers and sparse substitution. Every byte read is checked
/// against its buffer view and buffer first. On failure adds an error naming `where` (a JSON
/// path such as "meshes[0].primitives[1].attributes.NORMAL") and returns nullopt.
std::optional<FloatData> read_floats(Context& ctx, int index, const std::string& where);

/// Reads accessors[index] as unsigned integers (SCALAR, UNSIGNED_BYTE/SHORT/INT), e.g. indices.
std::optional<std::vector<uint32_t>> read_uints(Context& ctx, int index, const std::string& where);

/// The bytes of bufferViews[view] after checking that they lie inside their buffer (for
/// images stored in a buffer view), or nullopt with `*err` set to a message naming `where`.
struct Bytes {
    const uint8_t* data = nullptr;
    size_t size = 0;
};
std::optional<Bytes> buffer_view_bytes(const tinygltf::Model& m, int view, const std::string& where,
                                       std::string* err);

// --- Meshes (gltf_mesh.cpp) --------------------------------------------------------------

/// Converts meshes[mesh].primitives[prim] into a triangle MeshDesc. `tangent_uv_set` >= 0
/// asks for generated tangents from that UV set when the primitive has none (the material
/// has a normal map). Returns nullopt (with an error or warning) when the primitive is
/// skipped: points and lines, bad indices, non-finite or missing positions, unreadable data.
std::optional<MeshDesc> build_primitive(Context& ctx, int mesh, int prim, int tangent_uv_set);

/// Flat normals for a triangle list: unshares vertices (every attribute is copied per corner)
/// so each triangle gets its own face normal, as the glTF spec asks for missing normals.
void generate_flat_normals(MeshDesc& m);

/// Per-vertex tangents from positions, normals and UV set `uv_set` (0: uvs, 1: uvs1), by
/// standard per-triangle accumulation weighted by corner angle and Gram-Schmidt against the
/// normal. Handedness goes in w, with glTF's convention that v grows downwards; a vertex
/// shared by mirrored and unmirrored triangles is split so each side gets its own sign.
/// Needs normals and that UV set; does nothing otherwise.
void generate_tangents(MeshDesc& m, int uv_set);

// --- Scene graph (gltf_scene.cpp) -------------------------------------------------------

/// Walks the node trees under `roots` (their JSON path `roots_path`, for messages) into
/// objects, cameras and lights of ctx.scene, with world transforms parent * child. The walk
/// is iterative; a node reached twice (a cycle or a second parent) is cut with a warning.
void load_nodes(Context& ctx, const std::vector<int>& roots, const std::string& roots_path);

// --- Materials (gltf_material.cpp) -------------------------------------------------------

/// The SceneDesc material for materials[index] (converted on first use, with its textures
/// and images), or the glTF default material for index -1. An invalid index warns (naming
/// `where`) and gives the default material.
MaterialId material_id(Context& ctx, int index, const std::string& where);

/// The UV set a material's normal maps use (normal texture, else clearcoat normal texture),
/// or -1 when it has none: a primitive with this material then needs tangents.
int normal_map_uv_set(const MaterialDesc& m);

/// tinygltf image callback that does not decode: it keeps the encoded bytes of URI images
/// (data URIs and external files) and leaves buffer-view images to be read, bounds-checked,
/// by the importer. Decoding happens in load_image_memory / load_image_file.
bool keep_encoded_image(tinygltf::Image* image, int index, std::string* err, std::string* warn,
                        int req_width, int req_height, const unsigned char* bytes, int size,
                        void* user);

}  // namespace ptcr::gltf
