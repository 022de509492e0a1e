#pragma once
// Internals of the native scene format (engine/loaders/native_scene.h), shared by
// native_scene.cpp (loading: file checks, JSON parse errors, the top level), native_json.cpp
// (paths, lines, checked values), native_materials.cpp (images, textures, materials),
// native_objects.cpp (meshes, model files and mesh references, objects, cameras),
// native_environment.cpp (lights, background, sun, fog, settings), native_base64.cpp and
// native_writer.cpp (saving). Not part of the engine's API.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/loaders/native_json.h"
#include "engine/material_slots.h"
#include "engine/scene_desc.h"

namespace ptcr::native {

namespace fs = std::filesystem;

inline constexpr int kVersion = 1;

// --- Field tables, shared by the reader and the writer so the two cannot drift apart ------

struct MatFloat { const char* key; float MaterialDesc::*field; };
struct MatVec3 { const char* key; Vec3 MaterialDesc::*field; };
struct MatBool { const char* key; bool MaterialDesc::*field; };

inline constexpr MatFloat kMatFloats[] = {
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
inline constexpr MatVec3 kMatVec3s[] = {
    {"base_color", &MaterialDesc::base_color},
    {"emission", &MaterialDesc::emission},
    {"edge_tint", &MaterialDesc::edge_tint},
    {"specular_color", &MaterialDesc::specular_color},
    {"attenuation_color", &MaterialDesc::attenuation_color},
    {"sheen_color", &MaterialDesc::sheen_color},
    {"interior_scattering", &MaterialDesc::interior_scattering},
};
inline constexpr MatBool kMatBools[] = {
    {"two_sided_emission", &MaterialDesc::two_sided_emission},
    {"cosine_emission", &MaterialDesc::cosine_emission},
    {"double_sided", &MaterialDesc::double_sided},
    {"unlit", &MaterialDesc::unlit},
};

inline constexpr const char* kAlphaModes[] = {"opaque", "mask", "blend"};
inline constexpr const char* kShapes[] = {"mesh", "sphere", "quad", "box"};
inline constexpr const char* kLightKinds[] = {"point", "spot", "directional"};
inline constexpr const char* kTextureKinds[] = {"image", "checker"};
inline constexpr const char* kWrapModes[] = {"repeat", "clamp_to_edge", "mirrored_repeat"};
inline constexpr const char* kFilterModes[] = {"nearest", "linear"};
inline constexpr const char* kSamplers[] = {"independent", "sobol"};
inline constexpr const char* kBackgroundKinds[] = {"constant", "map", "sky"};

// --- Base64 (images without a file are embedded as PNG data URIs) -----------------------

std::string base64_encode(const std::vector<uint8_t>& in);
std::optional<std::vector<uint8_t>> base64_decode(const std::string& in);

// --- Reading: each part of the file (`p` is the JSON path of `o`; `dir` the file's folder) --

std::optional<Image> read_image(Reader& rd, const json& o, const std::string& p,
                                const fs::path& dir);
TextureDesc read_texture(Reader& rd, const json& o, const std::string& p, size_t images);
MaterialDesc read_material(Reader& rd, const json& o, const std::string& p, size_t textures);

/// An inline mesh (flat arrays of positions, normals, ..., indices).
std::optional<MeshDesc> read_mesh(Reader& rd, const json& o, const std::string& p);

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
                                            const fs::path& dir, ModelCache& cache);

/// A whole model file ({"file", "scene"}) imported with its own objects, cameras and lights.
std::optional<SceneDesc> import_model(Reader& rd, const json& o, const std::string& p,
                                      const fs::path& dir);

/// Appends an imported model's contents to `dst`, shifting every index handle.
void merge_scene(SceneDesc& dst, SceneDesc src);

/// `mesh_ids` maps the file's mesh indices to SceneDesc meshes (-1: a whole model file).
ObjectDesc read_object(Reader& rd, const json& o, const std::string& p,
                       const std::vector<MeshId>& mesh_ids, size_t materials);
CameraDesc read_camera(Reader& rd, const json& o, const std::string& p);
LightDesc read_light(Reader& rd, const json& o, const std::string& p);

/// "background" {kind, color, path, intensity, rotation_deg, turbidity, ground_albedo} and
/// "sun" {enabled, elevation_deg, azimuth_deg, angular_diameter_deg, color, irradiance,
/// from_sky} (docs/lights.md). A map's path is relative to the scene file.
void read_background_and_sun(Reader& rd, const json& root, const fs::path& dir, SceneDesc& s);

/// "fog" {enabled, sigma_a, sigma_s, g} and "settings" {spp, max_bounces, width, height,
/// sampler}.
void read_fog_and_settings(Reader& rd, const json& root, SceneDesc& s);

// The writer (save_native_scene) is native_writer.cpp; it shares only the tables above.

}  // namespace ptcr::native
