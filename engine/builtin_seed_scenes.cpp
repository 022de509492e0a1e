// The eight demonstration scenes of PTCR 2.0 (docs/seed inventory §11), rebuilt with assets we
// can ship: procedural meshes (a displaced "blob" and torus knots stand in for the Stanford
// bunny, the teapot and the XYZ RGB dragon) and procedural normal maps, lit by our physically
// based sky and sun instead of the seed's ad-hoc sky and its hotel photograph.
#include <cmath>

#include "engine/builtin_helpers.h"
#include "engine/builtin_scenes.h"
#include "engine/loaders/gltf_internal.h"  // generate_tangents
#include "engine/mesh_shapes.h"
#include "engine/procedural.h"

namespace ptcr {

namespace {

using builtin::shape_object;

MaterialDesc pbr(std::string name, Vec3 color, float metallic, float roughness) {
    MaterialDesc m;
    m.name = std::move(name);
    m.base_color = color;
    m.metallic = metallic;
    m.roughness = roughness;
    m.specular = 1.0f;  // a dielectric specular layer, as glTF
    return m;
}

MaterialDesc glass(std::string name, Vec3 tint, float roughness, float ior) {
    MaterialDesc m = pbr(std::move(name), tint, 0.0f, roughness);
    m.transmission = 1.0f;
    m.thickness = 1.0f;  // a closed volume: refracts in and out
    m.ior = ior;
    return m;
}

// A normal-mapped texture slot over a procedural height field, repeated `repeat` times.
TextureSlot normal_map(SceneDesc& s, const std::string& name, NormalPattern pattern, float repeat,
                       float strength) {
    ImageId img = s.add_image(make_normal_map_image(name, pattern, 256, strength));
    TextureDesc t;
    t.name = name;
    t.image = img;
    TextureSlot slot;
    slot.texture = s.add_texture(t);
    slot.transform.scale = Vec2(repeat);
    return slot;
}

// The ground: a square of half-size `half` at height y, with UVs and tangents for normal maps.
MeshId ground_mesh(SceneDesc& s, float half, float y) {
    MeshDesc m = make_quad_from_corners({-half, y, -half}, {-half, y, half}, {half, y, half}, {half, y, -half});
    m.name = "ground";
    gltf::generate_tangents(m, 0);
    return s.add_mesh(std::move(m));
}

void sky_and_sun(SceneDesc& s, float elevation, float azimuth, float turbidity = 3.0f) {
    s.background.kind = BackgroundDesc::Kind::Sky;
    s.background.color = Vec3(1.0f);
    s.background.turbidity = turbidity;
    s.sun.enabled = true;
    s.sun.elevation_deg = elevation;
    s.sun.azimuth_deg = azimuth;
}

void fog(SceneDesc& s, float mean_free_path, float albedo = 1.0f) {
    s.fog.enabled = true;
    s.fog.medium.sigma_s = Vec3(albedo / mean_free_path);
    s.fog.medium.sigma_a = Vec3((1.0f - albedo) / mean_free_path);
}

// Fog inside a box (an index-matched boundary, crossed without refraction): unlike global fog,
// it lets sky and sun light reach the scene from outside.
void fog_volume(SceneDesc& s, Vec3d center, Vec3d half, float mean_free_path, float g = 0.0f) {
    MaterialDesc m;
    m.name = "fog volume";
    m.base_color = Vec3(1.0f);
    m.transmission = 1.0f;
    m.thickness = 1.0f;
    m.roughness = 0.0f;
    m.ior = 1.0f;
    m.interior_scattering = Vec3(1.0f / mean_free_path);
    m.interior_g = g;
    s.add_object(shape_object("fog volume", ShapeKind::Box, s.add_material(m), compose_trs(center, {0, 0, 0}, half)));
}

// The seed's bunny and teapot stand-ins: a displaced blob in green glass (IOR 1.2) at height
// `blob_y` and a half-metal blue torus knot beside it.
void add_glass_blob_and_knot(SceneDesc& s, double blob_y, int blob_rings, int knot_segments, int knot_sides) {
    MaterialId green = s.add_material(glass("green glass", {0.7f, 0.9f, 0.7f}, 0.0f, 1.2f));
    MaterialId blue = s.add_material(pbr("blue", {0.1f, 0.28f, 0.8f}, 0.5f, 0.1f));
    s.add_object(shape_object("glass blob", ShapeKind::Mesh, green, compose_trs({-0.44, blob_y, -1.0}, {0, 0, 0}, Vec3d(0.25)),
                        s.add_mesh(make_blob_mesh(blob_rings, blob_rings * 3 / 2, 0.18f, 7))));
    s.add_object(shape_object("metal knot", ShapeKind::Mesh, blue, compose_trs({0.7, 0.33, -1.0}, {90, 0, 0}, Vec3d(0.6)),
                        s.add_mesh(make_torus_knot_mesh(2, 3, 0.28f, 0.07f, knot_segments, knot_sides))));
}

CameraDesc camera(Vec3d pos, Vec3d target, double vfov, double fstop = 0.0, double focus = 0.0) {
    CameraDesc c;
    c.name = "seed camera";
    c.position = pos;
    c.target = target;
    c.vfov_deg = vfov;
    c.fstop = fstop;
    c.focus_distance = focus;
    c.aspect = 16.0 / 9.0;
    return c;
}

}  // namespace

SceneDesc make_seed_outdoor_scene() {
    SceneDesc s;
    s.name = "seed-outdoor";
    MaterialDesc carpet = pbr("carpet", {0.8f, 0.2f, 0.2f}, 0.0f, 1.0f);
    carpet.specular = 0.0f;
    carpet.normal_texture = normal_map(s, "carpet bumps", NormalPattern::Bumps, 10.0f, 0.4f);
    MaterialId floor = s.add_material(carpet);
    s.add_object(shape_object("ground", ShapeKind::Mesh, floor, Mat4d(1.0), ground_mesh(s, 10.0f, 0.0f)));
    add_glass_blob_and_knot(s, 0.3, 256, 512, 32);  // the blob is the large mesh: about 200k triangles
    sky_and_sun(s, 35.0f, 120.0f);
    // Shallow depth of field focused on the glass blob (the seed's f/1, focus 1.556).
    s.add_camera(camera({0.1, 0.6, 0.8}, {-0.2, 0.3, -1.0}, 70.0, 1.4, 1.85));
    s.settings.max_bounces = 10;
    return s;
}

SceneDesc make_seed_sun_slit_scene() {
    SceneDesc s;
    s.name = "seed-sun-slit";
    MaterialId white = s.add_material(diffuse_material("white", Vec3(0.8f)));
    MaterialId iron = s.add_material(pbr("iron mirror", {0.7f, 0.7f, 0.9f}, 1.0f, 0.0f));
    MaterialId lamp = s.add_material(diffuse_material("lamp", Vec3(0.0f), Vec3(5.0f), true));
    auto quad = [&](const char* name, MaterialId m, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
        s.add_object(shape_object(name, ShapeKind::Mesh, m, Mat4d(1.0), s.add_mesh(make_quad_from_corners(a, b, c, d))));
    };
    // The room x in [-1, 3], y in [0, 2], z in [-1, 1]; the x = 3 wall is 1.5 high, leaving a
    // slit under the ceiling through which the sun shines into thin fog.
    quad("floor", white, {-1, 0, -1}, {-1, 0, 1}, {3, 0, 1}, {3, 0, -1});
    quad("ceiling", white, {-1, 2, -1}, {3, 2, -1}, {3, 2, 1}, {-1, 2, 1});
    quad("back wall", white, {-1, 0, -1}, {3, 0, -1}, {3, 2, -1}, {-1, 2, -1});
    quad("front wall", white, {-1, 0, 1}, {-1, 2, 1}, {3, 2, 1}, {3, 0, 1});
    quad("left wall", white, {-1, 0, -1}, {-1, 2, -1}, {-1, 2, 1}, {-1, 0, 1});
    quad("slit wall", white, {3, 0, -1}, {3, 0, 1}, {3, 1.5f, 1}, {3, 1.5f, -1});
    // A tilted mirror standing at the origin and a small glowing cube under the ceiling.
    quad("mirror", iron, {-0.5f, 0, -0.9f}, {0.5f, 0, -0.9f}, {0.5f, 1.2f, -0.5f}, {-0.5f, 1.2f, -0.5f});
    s.add_object(shape_object("lamp cube", ShapeKind::Box, lamp, compose_trs({0, 1.85, 0}, {0, 0, 0}, Vec3d(0.1))));
    sky_and_sun(s, 33.0f, 90.0f);  // from +X: through the slit
    fog_volume(s, {1.0, 1.0, 0.0}, {1.998, 0.998, 0.998}, 20.0f, 0.3f);  // the room's air
    s.add_camera(camera({2.5, 1.0, 0.0}, {-1.0, 0.9, 0.0}, 90.0));
    s.settings.max_bounces = 10;
    return s;
}

SceneDesc make_seed_sphere_chart_scene() {
    SceneDesc s;
    s.name = "seed-sphere-chart";
    for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j) {
            // Metal grows along x, roughness along y (the seed's 11x11 chart).
            MaterialId m = s.add_material(pbr("metal " + std::to_string(i) + " rough " + std::to_string(j),
                                              {0.8f, 0.1f, 0.1f}, 0.1f * static_cast<float>(i),
                                              0.1f * static_cast<float>(j)));
            s.add_object(shape_object("sphere", ShapeKind::Sphere, m,
                                compose_trs({i - 5.0, j - 5.0, -3.0}, {0, 0, 0}, Vec3d(0.5))));
        }
    sky_and_sun(s, 17.0f, 0.0f);  // low, from behind the camera
    s.add_camera(camera({0, 0, 10}, {0, 0, -3}, 47.0));
    s.cameras[0].aspect = 1.0;
    return s;
}

SceneDesc make_seed_water_scene() {
    SceneDesc s;
    s.name = "seed-water";
    MaterialDesc sand = pbr("yellow ground", {0.5f, 0.3f, 0.02f}, 0.0f, 1.0f);
    sand.specular = 0.0f;
    sand.normal_texture = normal_map(s, "ground bumps", NormalPattern::Bumps, 10.0f, 0.4f);
    MaterialId ground = s.add_material(sand);
    MaterialDesc water = glass("water", {0.9f, 1.0f, 1.0f}, 0.0f, 1.333f);
    water.normal_texture = normal_map(s, "water waves", NormalPattern::Waves, 20.0f, 0.6f);
    water.attenuation_color = Vec3(0.6f, 0.85f, 0.8f);
    water.attenuation_distance = 2.0f;
    water.interior_scattering = Vec3(0.4f);  // fog inside the water, as the seed's fog flag
    MaterialId w = s.add_material(water);
    s.add_object(shape_object("ground", ShapeKind::Mesh, ground, Mat4d(1.0), ground_mesh(s, 50.0f, 0.0f)));
    add_glass_blob_and_knot(s, 0.22, 128, 384, 24);
    // The water: a box whose top is 0.2 above the ground, so the objects stand partly in it.
    MeshDesc box = make_box_mesh();
    gltf::generate_tangents(box, 0);
    s.add_object(shape_object("water", ShapeKind::Mesh, w, compose_trs({0, -0.9, -1.5}, {0, 0, 0}, {3.0, 1.1, 2.5}),
                        s.add_mesh(std::move(box))));
    sky_and_sun(s, 72.0f, 0.0f);  // (the seed's faint global fog, mean free path 100, is left out)
    s.add_camera(camera({0.1, 0.9, 0.8}, {0.0, 0.2, -1.0}, 70.0));
    s.settings.max_bounces = 12;
    return s;
}

SceneDesc make_seed_cornell_spheres_scene() {
    SceneDesc s = make_cornell_box();
    s.name = "seed-cornell-spheres";
    std::erase_if(s.objects, [](const ObjectDesc& o) { return o.name.find("block") != std::string::npos; });
    MaterialId white = s.objects.front().material;
    MaterialId clear = s.add_material(glass("clear glass", Vec3(0.95f), 0.1f, 1.5f));
    MaterialId mirror = s.add_material(pbr("metal", Vec3(0.9f), 1.0f, 0.1f));
    const double r = 0.1;
    s.add_object(shape_object("white sphere", ShapeKind::Sphere, white, compose_trs({0.42, r, 0.38}, {0, 0, 0}, Vec3d(r))));
    s.add_object(shape_object("glass sphere", ShapeKind::Sphere, clear, compose_trs({0.278, r, 0.18}, {0, 0, 0}, Vec3d(r))));
    s.add_object(shape_object("metal sphere", ShapeKind::Sphere, mirror, compose_trs({0.13, r, 0.36}, {0, 0, 0}, Vec3d(r))));
    fog(s, 8.0f);  // light fog, as the seed's (its mean free path 2 in a 0.55 m box)
    return s;
}

SceneDesc make_seed_nested_scene() {
    SceneDesc s;
    s.name = "seed-nested";
    MaterialDesc gnd = pbr("glossy ground", {0.8f, 0.4f, 0.3f}, 0.0f, 0.0f);  // smooth coat over diffuse
    MaterialId ground = s.add_material(gnd);
    MaterialId bluish = s.add_material(glass("bluish glass", {0.85f, 0.9f, 1.0f}, 0.2f, 1.2f));
    MaterialId pinkish = s.add_material(glass("pinkish glass", {1.0f, 0.85f, 0.9f}, 0.2f, 1.2f));
    MaterialId red = s.add_material(pbr("red metal", {0.9f, 0.15f, 0.1f}, 1.0f, 0.1f));
    MaterialId blue = s.add_material(pbr("blue metal", {0.15f, 0.3f, 0.9f}, 1.0f, 0.1f));
    s.add_object(shape_object("ground", ShapeKind::Quad, ground, scale_matrix({100, 1, 100})));
    // A glass sphere holding a metal cube, on a glass cube holding a metal sphere.
    s.add_object(shape_object("glass sphere", ShapeKind::Sphere, bluish, compose_trs({0, 3.001, -3}, {0, 0, 0}, Vec3d(1.0))));
    s.add_object(shape_object("red cube", ShapeKind::Box, red, compose_trs({0, 3.001, -3}, {20, 30, 0}, Vec3d(0.576))));
    s.add_object(shape_object("glass cube", ShapeKind::Box, pinkish, compose_trs({0, 1.001, -3}, {0, 0, 0}, Vec3d(1.0))));
    s.add_object(shape_object("blue sphere", ShapeKind::Sphere, blue, compose_trs({0, 1.001, -3}, {0, 0, 0}, Vec3d(0.999))));
    sky_and_sun(s, 30.7f, -68.8f);  // (the seed's faint global fog is left out)
    s.add_camera(camera({0, 1.7, 1}, {0, 2.0, -3}, 70.0, 2.8, 4.0));
    s.settings.max_bounces = 16;
    return s;
}

SceneDesc make_seed_glow_fog_scene() {
    SceneDesc s;
    s.name = "seed-glow-fog";
    MaterialId ground = s.add_material(diffuse_material("ground", Vec3(0.5f)));
    MaterialId glow = s.add_material(diffuse_material("glowing", {0.63f, 0.28f, 0.0f}, Vec3(0.63f, 0.28f, 0.0f) * 25.0f, true));
    s.add_object(shape_object("ground", ShapeKind::Quad, ground, scale_matrix({20, 1, 20})));
    // The large emissive mesh (about 400k triangles): a (3, 5) torus knot.
    s.add_object(shape_object("glowing knot", ShapeKind::Mesh, glow, compose_trs({0, 0.9, -0.5}, {0, -38, 0}, Vec3d(0.8)),
                        s.add_mesh(make_torus_knot_mesh(3, 5, 0.6f, 0.09f, 3072, 64))));
    sky_and_sun(s, 40.0f, 30.0f);
    fog_volume(s, {0, 1.5, 0}, {4.0, 1.49, 4.0}, 1.0f);  // dense fog around the knot and the camera
    s.add_camera(camera({0.2, 1.1, 1.2}, {0, 0.9, -0.5}, 70.0));
    s.settings.max_bounces = 12;
    return s;
}

SceneDesc make_seed_rgb_shafts_scene() {
    SceneDesc s;
    s.name = "seed-rgb-shafts";
    MaterialId ball = s.add_material(glass("glass ball", Vec3(0.95f), 0.0f, 1.5f));
    s.add_object(shape_object("glass ball", ShapeKind::Sphere, ball, compose_trs({0, 0, -0.1}, {0, 0, 0}, Vec3d(0.03))));
    const Vec3 colors[3] = {{1089, 0, 0}, {0, 1089, 0}, {0, 0, 1089}};
    const Vec3d where[3] = {{-0.05, 0.09, -0.1}, {0, 0.1, -0.1}, {0.05, 0.09, -0.1}};
    const char* names[3] = {"red light", "green light", "blue light"};
    for (int i = 0; i < 3; ++i) {
        MaterialId m = s.add_material(diffuse_material(names[i], Vec3(0.0f), colors[i]));
        s.add_object(shape_object(names[i], ShapeKind::Sphere, m, compose_trs(where[i], {0, 0, 0}, Vec3d(0.01))));
    }
    fog(s, 1.0f);  // no sky: the lights shine through the ball into fog
    CameraDesc c = camera({0, 0, 0}, {0, 0.04, -0.1}, 70.0);
    s.add_camera(c);
    s.settings.max_bounces = 20;
    return s;
}

}  // namespace ptcr
