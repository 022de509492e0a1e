#pragma once
// The semantic half of the PTCR 2.0 `.scn` importer (engine/loaders/scn_loader.h): the
// statements of the tokenizer (engine/loaders/scn_tokenizer.h) become a SceneDesc, every
// problem a diagnostic at its line. Split by topic: scn_loader.cpp (the order of the
// translation, `.msh` files, mesh normals), scn_objects.cpp (objects, primitives, mesh files),
// scn_materials.cpp (materials, textures) and scn_settings.cpp (params, then fog, camera and
// sky once the whole file is read). How PTCR 2.0's values map to ours, and why, is
// docs/history.md. Not part of the engine's API.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/loaders/scn_tokenizer.h"
#include "engine/math.h"
#include "engine/scene_desc.h"

namespace ptcr::scn {

inline Vec3 to_vec3(const std::vector<double>& v, size_t at = 0) {
    return {static_cast<float>(v[at]), static_cast<float>(v[at + 1]),
            static_cast<float>(v[at + 2])};
}

/// PTCR 2.0 worked in gamma 2: it squared every colour it read (docs/history.md#colour).
inline Vec3 squared(const Vec3& c) { return c * c; }

/// PTCR 2.0's Euler rotation Rz(a.x) * Ry(a.y) * Rx(a.z), angles in radians
/// (docs/history.md#transforms). Ours are right-handed like its: a camera yaw of +pi/2 turns
/// the view from -Z to -X, as in its preset 2.
inline Mat4d seed_rotation(const Vec3d& a) {
    return rotation_matrix({0, 0, 1}, glm::degrees(a.x)) *
           rotation_matrix({0, 1, 0}, glm::degrees(a.y)) *
           rotation_matrix({1, 0, 0}, glm::degrees(a.z));
}

/// Area-weighted smooth vertex normals, as PTCR 2.0 computed them for meshes: the sum of the
/// unnormalised face cross products at each vertex, normalised (+Y where that sum is zero).
/// Clears the tangents.
void set_smooth_normals(MeshDesc& m);

/// One object parsed but not yet resolved (materials come after objects in the file).
struct PendingObject {
    ObjectDesc obj;
    int seed_material = 0;
    int line = 0;
    bool fog = false;  ///< fog=1: the interior holds the global fog
};

/// The header of an object line, read and checked.
struct ObjectHeader {
    std::string type;    ///< poly, quad, sphere, voxel or mesh
    Vec3d pos{0.0};      ///< P.xyz
    double scale = 0.0;  ///< P.w; 0 makes a degenerate object, which is skipped
    Vec3d angles{0.0};   ///< A, Euler angles in radians
    PendingObject proto;  ///< name, material, fog flag and line, shared by its primitives
};

/// A `NAME,numbers...,solid` texture field of a material line (NAME "0" = no texture).
struct SeedTexture {
    std::string name = "0";
    int solid = -1;  ///< 1: use the constant values even with a NAME
    std::vector<double> values;
};

/// A material line's values as PTCR 2.0 stored them, with its defaults
/// (albedo(rgb=(0.5,0.5,0.5,1), mer=(0,0,1), nor=(0.5,0.5,1), rep=1, ir=1, tint=0, alpha=0,
/// checker=0)). type -1 = missing, -2 = malformed.
struct SeedMaterial {
    int type = -1;
    int alpha_flag = 0, check_flag = 0;
    SeedTexture rgb{"0", -1, {0.5, 0.5, 0.5, 1.0}};  ///< colour and opacity
    SeedTexture mer{"0", -1, {0.0, 0.0, 1.0}};       ///< metalness, emission, roughness
    SeedTexture nor;                                 ///< normal map (its values are not used)
    std::vector<double> tint{0.0, 0.0, 0.0, 0.0};    ///< edge tint colour, strength
    double rep = 1.0, ir = 1.0;                      ///< texture scale, IOR
};

/// A SeedMaterial's values in our units (colours squared, factors clamped to [0, 1]).
struct MaterialInputs {
    Vec3 colour{0.0f}, tint_colour{0.0f};
    float opacity = 1.0f, metal = 0.0f, emission = 0.0f, rough = 1.0f, tint_strength = 0.0f;
    float rep = 1.0f;
    bool textured_rgb = false;  ///< the colour comes from an image
};

/// The params section's values, with PTCR 2.0's defaults (its scene_opt and camera reset)
/// for every key a file leaves out.
struct SeedParams {
    Vec3d cam_pos{0.0}, cam_rot{0.0};
    double fov = 90.0, fstop = 16.0, foc_t = 1.0, exposure = 1.0;
    bool bokeh = true, autofocus = true;
    bool sky = true, skybox_on = false, fog = true;
    std::string skybox;
    Vec3 ambient{0.0f}, sky_noon{0.6f, 0.7f, 1.0f}, sky_dawn{0.5f, 0.05f, 0.1f};
    Vec3 sun_noon{30, 25, 12}, sun_dawn{18, 2, 0}, fog_col{1.0f};
    Vec3d sun_rot{0.0};
    double fog_dens = -10.0;
    int samples = -1, bounces = 10;
};

/// Translates one file's statements. Meshes and images are loaded relative to the file's folder.
class Translator {
  public:
    Translator(std::string path, Diagnostics& diag);

    /// The scene, also when some statements had errors; nothing (with an error) when the file
    /// has no section line.
    std::optional<SceneDesc> run(const Tokens& tokens);

  private:
    std::string path_;
    std::filesystem::path dir_;
    Diagnostics& diag_;
    SceneDesc scene_;
    std::vector<PendingObject> objects_;
    std::map<std::string, MeshId> mesh_cache_;
    std::map<std::string, ImageId> image_cache_;
    SeedParams params_;
    FileLoc here_;  ///< where error() and warning() point: the statement being translated

    void error(const std::string& m) { diag_.error(here_, m); }
    void warning(const std::string& m) { diag_.warning(here_, m); }

    // Objects (scn_objects.cpp).
    void object(const ObjectStatement& st);
    std::optional<ObjectHeader> object_header(const ObjectStatement& st);
    void block_primitives(const ObjectStatement& st, const ObjectHeader& h, size_t need,
                          MeshDesc& acc);
    void add_primitive(const ObjectHeader& h, const std::vector<double>& v,
                       const std::string& name, MeshDesc& acc);
    void mesh_object(const std::string& body, const ObjectHeader& h);
    std::optional<MeshDesc> load_mesh_file(const std::string& name);
    std::optional<MeshDesc> load_msh_mesh(const std::string& name, const std::string& resolved);
    std::optional<MeshDesc> load_obj_mesh(const std::string& name, const std::string& resolved);

    // Materials (scn_materials.cpp).
    void material(const MaterialStatement& st);
    void material_field(const Field& f, SeedMaterial& seed);
    void texture_field(const Field& f, size_t numbers, SeedTexture& tex, bool keep_values);
    void light_material(const SeedMaterial& seed, const MaterialInputs& in, MaterialDesc& m);
    void surface_material(const SeedMaterial& seed, const MaterialInputs& in, MaterialDesc& m);
    void transparency(const SeedMaterial& seed, const MaterialInputs& in, MaterialDesc& m);
    void base_color_texture(const SeedMaterial& seed, const MaterialInputs& in, MaterialDesc& m);
    TextureSlot image_slot(const std::string& name, float rep);
    std::optional<std::string> find_texture(const std::string& name) const;

    // Params and what is resolved once the whole file is read (scn_settings.cpp).
    void param(const ParamStatement& st);
    void finish();
    void add_fog();
    void add_objects();
    MaterialId foggy_material(int m, std::map<int, MaterialId>& foggy, int line);
    void add_camera();
    void add_background();
    void add_skybox();
    void add_sky();
    void add_settings();
};

}  // namespace ptcr::scn
