// The eight demonstration scenes of PTCR 2.0 (docs/history.md#demonstration-scenes), rebuilt
// with assets we can ship: procedural meshes (a displaced "blob" and torus knots stand in for
// the Stanford bunny, the teapot and the XYZ RGB dragon) and procedural normal maps, lit by our
// physically based sky and sun instead of the seed's ad-hoc sky and its hotel photograph.
// Here are the three whose meshes are large and procedural; the other five are data
// (assets/scenes/seed-*.json, docs/scenes.md).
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

}  // namespace ptcr
