#pragma once
// The scene description: plain, editable data with index handles. Nothing here knows about
// rendering; RenderScene (renderer/) bakes a SceneDesc into read-only, trace-ready form.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/cow_list.h"

#include "engine/image.h"
#include "engine/math.h"

namespace ptcr {

/// Index handles into the arrays of a SceneDesc. -1 means "none".
using MeshId = int32_t;
using MaterialId = int32_t;
using CameraId = int32_t;
using ImageId = int32_t;
using TextureId = int32_t;

/// Where an imported mesh came from, so that a saved scene can refer to the model file instead
/// of storing the mesh inline. An empty `file` means the mesh was authored in the scene.
struct MeshSource {
    std::string file;  ///< absolute, normalized path of the .gltf/.glb/.obj file
    int scene = -1;    ///< the glTF scene option it was loaded with (-1 = the file's default)
    int index = -1;    ///< position among the meshes that loading the file produces
};

/// An indexed triangle mesh in object space. Every attribute array is empty or has one entry
/// per vertex. UV origin is the top-left of the image (glTF convention: v grows downwards).
struct MeshDesc {
    std::string name;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<Vec4> tangents;  ///< xyz tangent, w = bitangent sign (glTF TANGENT)
    std::vector<Vec2> uvs;       ///< TEXCOORD_0
    std::vector<Vec2> uvs1;      ///< TEXCOORD_1
    std::vector<Vec4> colors;    ///< COLOR_0, linear RGBA
    std::vector<uint32_t> indices;  ///< three per triangle
    MeshSource source;
};

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };
enum class FilterMode { Nearest, Linear };

/// A texture: an image (or a procedural pattern) with its sampler state.
struct TextureDesc {
    enum class Kind { Image, Checker };
    std::string name;
    Kind kind = Kind::Image;
    ImageId image = -1;
    WrapMode wrap_s = WrapMode::Repeat, wrap_t = WrapMode::Repeat;
    FilterMode filter = FilterMode::Linear;
    /// Checker: `checker_scale` squares per unit UV, alternating these two linear colours.
    Vec3 checker_a{0.9f}, checker_b{0.1f};
    float checker_scale = 8.0f;
    bool operator==(const TextureDesc&) const = default;
};

/// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv.
struct TextureTransform {
    Vec2 offset{0.0f};
    float rotation = 0.0f;  ///< radians, counter-clockwise in UV space
    Vec2 scale{1.0f};
};

/// A material's use of a texture: which texture, which UV set, and how UVs are transformed.
struct TextureSlot {
    TextureId texture = -1;  ///< -1 = none
    int texcoord = 0;        ///< 0 or 1
    TextureTransform transform;
    float scale = 1.0f;      ///< normal map scale / occlusion strength
    bool present() const { return texture >= 0; }
};

enum class AlphaMode { Opaque, Mask, Blend };

/// The material model: glTF 2.0 metallic-roughness with the KHR extensions PTCR renders. All
/// factors multiply their textures. Colours are linear. Units: emission in W/sr/m^2.
/// The defaults here describe a plain Lambertian surface (no specular layer); the glTF loader
/// applies glTF's own defaults (metallic 1, specular 1) explicitly.
struct MaterialDesc {
    std::string name;
    Vec3 base_color{0.8f};  ///< linear RGB (glTF baseColorFactor.rgb)
    Vec3 emission{0.0f};    ///< emissive factor x emissive strength (front side only)
    bool two_sided_emission = false;
    /// Emitted radiance falls off with |cos| to the surface normal (PTCR 2.0's "Dir. light":
    /// brightest head-on); false = a Lambertian (uniform radiance) emitter.
    bool cosine_emission = false;
    /// Colour of metals at grazing angles (Schlick f90; PTCR 2.0's edge tint). 1 = glTF.
    Vec3 edge_tint{1.0f};

    float alpha = 1.0f;  ///< baseColorFactor.a
    TextureSlot base_color_texture;  ///< sRGB; RGB multiplies base_color, A multiplies alpha
    float metallic = 0.0f, roughness = 1.0f;
    TextureSlot metallic_roughness_texture;  ///< linear; G = roughness, B = metallic
    TextureSlot normal_texture;              ///< linear tangent-space normal; slot.scale
    TextureSlot occlusion_texture;           ///< kept for export; path tracing computes occlusion
    TextureSlot emissive_texture;            ///< sRGB; multiplies emission
    AlphaMode alpha_mode = AlphaMode::Opaque;
    float alpha_cutoff = 0.5f;
    bool double_sided = false;
    bool unlit = false;  ///< KHR_materials_unlit: base colour is emitted radiance, no shading

    float ior = 1.5f;  ///< KHR_materials_ior
    float specular = 0.0f;             ///< KHR_materials_specular specularFactor (glTF default 1)
    Vec3 specular_color{1.0f};         ///< specularColorFactor
    TextureSlot specular_texture;      ///< A channel, linear
    TextureSlot specular_color_texture;  ///< RGB, sRGB

    float transmission = 0.0f;  ///< KHR_materials_transmission
    TextureSlot transmission_texture;  ///< R channel
    float thickness = 0.0f;     ///< KHR_materials_volume; 0 = thin-walled
    TextureSlot thickness_texture;     ///< G channel
    float attenuation_distance = kInfinity;
    Vec3 attenuation_color{1.0f};
    /// Interior scattering (PTCR extension, e.g. murky water): sigma_s per unit length and a
    /// Henyey-Greenstein g. Absorption comes from attenuation_distance/attenuation_color.
    /// Only closed, volumetric (thickness > 0) objects have an interior.
    Vec3 interior_scattering{0.0f};
    float interior_g = 0.0f;

    float clearcoat = 0.0f;  ///< KHR_materials_clearcoat
    TextureSlot clearcoat_texture;            ///< R
    float clearcoat_roughness = 0.0f;
    TextureSlot clearcoat_roughness_texture;  ///< G
    TextureSlot clearcoat_normal_texture;

    Vec3 sheen_color{0.0f};  ///< KHR_materials_sheen
    TextureSlot sheen_color_texture;      ///< RGB, sRGB
    float sheen_roughness = 0.0f;
    TextureSlot sheen_roughness_texture;  ///< A
};

/// Punctual lights (KHR_lights_punctual). Directional lights are deltas; SceneDesc::sun is the
/// sun with an angular size.
struct LightDesc {
    enum class Kind { Point, Spot, Directional };
    std::string name;
    Kind kind = Kind::Point;
    Vec3 color{1.0f};
    float intensity = 1.0f;  ///< candela (point, spot) or lux (directional)
    float range = 0.0f;      ///< 0 = infinite
    float inner_cone = 0.0f, outer_cone = 0.7853982f;  ///< spot, radians
    Mat4d transform{1.0};    ///< world from light: position, and -Z is the direction
};

/// What an object is made of. Analytic spheres are the unit sphere at the origin in object
/// space; quads and boxes are convenience shapes turned into triangles when baked.
enum class ShapeKind {
    Mesh,    ///< `mesh` indexes SceneDesc::meshes
    Sphere,  ///< unit sphere centred at the origin (radius 1)
    Quad,    ///< the square [-1,1]^2 in the XZ plane, normal +Y
    Box,     ///< the cube [-1,1]^3, normals outward
};

struct ObjectDesc {
    std::string name;
    ShapeKind shape = ShapeKind::Mesh;
    MeshId mesh = -1;
    MaterialId material = -1;  ///< -1 uses a default grey diffuse material
    Mat4d transform{1.0};      ///< world from object: any affine transform
    bool visible = true;
};

struct CameraDesc {
    std::string name;
    Vec3d position{0, 0, 5};
    Vec3d target{0, 0, 0};
    Vec3d up{0, 1, 0};
    bool orthographic = false;
    double ortho_height = 2.0;  ///< orthographic: height of the view in scene units
    double vfov_deg = 45.0;   ///< vertical field of view
    double aspect = 0.0;      ///< width / height; 0 = not set (the image decides)
    /// Thin lens. aperture_radius > 0 enables depth of field; fstop > 0 overrides it with
    /// radius = focal_length / (2 fstop), focal length from a 24 mm-high sensor and the FOV.
    double aperture_radius = 0.0;
    double fstop = 0.0;
    double focus_distance = 0.0;  ///< 0 = distance from position to target
};

/// Radiance seen where rays escape the scene.
struct BackgroundDesc {
    enum class Kind {
        Constant,  ///< `color` in every direction
        Map,       ///< an equirectangular HDR image (`image`), scaled by `intensity`
        Sky,       ///< an analytic daylight sky lit by the sun direction (SceneDesc::sun)
    };
    Kind kind = Kind::Constant;
    Vec3 color{0.0f};          ///< Constant: radiance. Map and Sky: a tint multiplying them.
    ImageId image = -1;        ///< Map: linear RGB, equirectangular lat-long, +Y up (docs/lights.md)
    std::string path;          ///< Map: the file it came from (saved relative to the scene file)
    float intensity = 1.0f;    ///< Map and Sky: radiance scale
    float rotation_deg = 0.0f; ///< Map and Sky: rotation about +Y
    float turbidity = 3.0f;    ///< Sky: atmospheric turbidity (1 clear ... 10 hazy)
    Vec3 ground_albedo{0.3f};  ///< Sky: ground reflectance below the horizon
    bool operator==(const BackgroundDesc&) const = default;
};

/// The sun: a distant disk of finite angular size (soft, correct penumbrae), sampled as a cone.
/// Direction convention: elevation above the XZ plane; azimuth measured from +Z towards +X.
struct SunDesc {
    bool enabled = false;
    float elevation_deg = 45.0f;
    float azimuth_deg = 0.0f;
    float angular_diameter_deg = 0.53f;  ///< 0 = a delta (hard-shadow) directional light
    Vec3 color{1.0f};                    ///< linear RGB tint
    /// Irradiance on a surface facing the sun, W/m^2 per RGB channel unit of `color`.
    float irradiance = 3.0f;
    /// With a Sky background: colour and irradiance follow the sky model's sun (turbidity and
    /// elevation), and `color`/`irradiance` become a tint and a scale.
    bool from_sky = true;
    bool operator==(const SunDesc&) const = default;
};

/// A homogeneous participating medium. Coefficients are per scene unit of length.
struct MediumDesc {
    Vec3 sigma_a{0.0f};  ///< absorption
    Vec3 sigma_s{0.0f};  ///< scattering
    float g = 0.0f;      ///< Henyey-Greenstein asymmetry in (-1, 1)
    bool active() const { return max_component(sigma_a + sigma_s) > 0.0f; }
};

/// Global fog: the medium filling all space outside closed objects with their own interior.
struct FogDesc {
    bool enabled = false;
    MediumDesc medium;
};

enum class SamplerKind { Independent, Sobol };

struct RenderSettingsDesc {
    int spp = 64;
    int max_bounces = 16;
    /// Scattering events before Russian roulette may end a path; -1: never (renderer/integrator).
    int roulette_depth = 5;
    SamplerKind sampler = SamplerKind::Sobol;
    int width = 0;   ///< 0 = decided by the CLI defaults and the camera aspect
    int height = 0;
};

struct SceneDesc {
    std::string name;
    CowList<MeshDesc> meshes;  ///< shared between copies until written (engine/cow_list.h)
    std::vector<MaterialDesc> materials;
    std::vector<ObjectDesc> objects;
    std::vector<CameraDesc> cameras;
    CowList<Image> images;     ///< shared between copies until written
    std::vector<TextureDesc> textures;
    std::vector<LightDesc> lights;
    BackgroundDesc background;
    SunDesc sun;
    FogDesc fog;
    RenderSettingsDesc settings;

    MeshId add_mesh(MeshDesc m);
    MaterialId add_material(MaterialDesc m);
    int add_object(ObjectDesc o);
    CameraId add_camera(CameraDesc c);
    ImageId add_image(Image i);
    TextureId add_texture(TextureDesc t);
};

/// A plain Lambertian material with optional emission.
MaterialDesc diffuse_material(std::string name, Vec3 base_color, Vec3 emission = Vec3(0.0f),
                              bool two_sided_emission = false);

/// Camera convention helpers: the focal length in scene units (metres) of a 24 mm-high sensor.
double focal_length_for_vfov(double vfov_deg);
/// The thin-lens radius the camera asks for (0 = pinhole).
double effective_aperture_radius(const CameraDesc& c);
/// Unit world direction towards the sun (elevation above XZ, azimuth from +Z towards +X).
Vec3 sun_direction(const SunDesc& sun);

}  // namespace ptcr
