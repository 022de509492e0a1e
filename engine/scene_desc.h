#pragma once
// The scene description: plain, editable data with index handles. Nothing here knows about
// rendering; RenderScene (renderer/) bakes a SceneDesc into read-only, trace-ready form.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/math.h"

namespace ptcr {

/// Index handles into the arrays of a SceneDesc. -1 means "none".
using MeshId = int32_t;
using MaterialId = int32_t;
using CameraId = int32_t;

/// An indexed triangle mesh in object space. `normals` and `uvs` are empty or one per vertex.
struct MeshDesc {
    std::string name;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<Vec2> uvs;
    std::vector<uint32_t> indices;  ///< three per triangle
};

/// The material model of the foundation: Lambertian reflection plus emission. Later material
/// models extend this struct; the baked renderer side uses closed polymorphism over BSDFs.
struct MaterialDesc {
    std::string name;
    Vec3 base_color{0.8f};  ///< diffuse albedo in [0,1] per channel, linear
    Vec3 emission{0.0f};    ///< emitted radiance (W/sr/m^2 per channel), front side only
    bool two_sided_emission = false;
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
    double vfov_deg = 45.0;   ///< vertical field of view
    double aspect = 0.0;      ///< width / height; 0 = not set (the image decides)
    /// Thin lens. aperture_radius > 0 enables depth of field; fstop > 0 overrides it with
    /// radius = focal_length / (2 fstop), focal length from a 24 mm-high sensor and the FOV.
    double aperture_radius = 0.0;
    double fstop = 0.0;
    double focus_distance = 0.0;  ///< 0 = distance from position to target
};

/// Radiance seen where rays escape the scene. Constant for now; maps and skies come later.
struct BackgroundDesc {
    Vec3 color{0.0f};
};

struct RenderSettingsDesc {
    int spp = 64;
    int max_bounces = 16;
    int width = 0;   ///< 0 = decided by the CLI defaults and the camera aspect
    int height = 0;
};

struct SceneDesc {
    std::string name;
    std::vector<MeshDesc> meshes;
    std::vector<MaterialDesc> materials;
    std::vector<ObjectDesc> objects;
    std::vector<CameraDesc> cameras;
    BackgroundDesc background;
    RenderSettingsDesc settings;

    MeshId add_mesh(MeshDesc m);
    MaterialId add_material(MaterialDesc m);
    int add_object(ObjectDesc o);
    CameraId add_camera(CameraDesc c);
};

/// Camera convention helpers: the focal length in scene units (metres) of a 24 mm-high sensor.
double focal_length_for_vfov(double vfov_deg);
/// The thin-lens radius the camera asks for (0 = pinhole).
double effective_aperture_radius(const CameraDesc& c);

}  // namespace ptcr
