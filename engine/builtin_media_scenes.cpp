// Built-in scenes that show participating media (docs/media.md).
#include "engine/builtin_helpers.h"
#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"

namespace ptcr {

using builtin::shape_object;

SceneDesc make_fog_shafts_scene() {
    SceneDesc s;
    s.name = "fog-shafts";
    MaterialId grey = s.add_material(diffuse_material("grey", Vec3(0.6f)));
    MaterialId dark = s.add_material(diffuse_material("slats", Vec3(0.15f)));
    MaterialId lamp = s.add_material(diffuse_material("lamp", Vec3(0.0f), Vec3(160.0f, 145.0f, 120.0f)));
    s.add_object(shape_object("floor", ShapeKind::Quad, grey, scale_matrix({6, 1, 6})));
    s.add_object(shape_object("back wall", ShapeKind::Quad, grey, compose_trs({0, 3, -3}, {90, 0, 0}, {6, 1, 3})));
    // A slab at height 3.2 with slits between seven slats; a small, bright lamp high above
    // shines through the slits.
    for (int i = 0; i < 7; ++i) {
        double x = -3.0 + 1.0 * i;
        s.add_object(shape_object("slat " + std::to_string(i), ShapeKind::Box, dark,
                                  compose_trs({x, 3.2, 0.0}, {0, 0, 0}, {0.36, 0.05, 3.0})));
    }
    s.add_object(shape_object("lamp", ShapeKind::Quad, lamp, compose_trs({0.8, 8.0, -0.5}, {180, 0, 0}, {0.6, 1, 0.6})));
    // A fog-free bubble around the lamp (an index-matched box with a clear interior): no fog
    // right next to the lamp, where it would be lit far more brightly than anything in view.
    MaterialDesc bubble;
    bubble.name = "fog-free bubble";
    bubble.base_color = Vec3(1.0f);
    bubble.transmission = 1.0f;
    bubble.thickness = 1.0f;
    bubble.roughness = 0.0f;
    bubble.ior = 1.0f;
    s.add_object(shape_object("fog-free bubble", ShapeKind::Box, s.add_material(bubble),
                              compose_trs({0.0, 6.5, 0.0}, {0, 0, 0}, {4.0, 3.0, 4.0})));
    s.fog.enabled = true;
    s.fog.medium.sigma_s = Vec3(0.08f);
    s.fog.medium.sigma_a = Vec3(0.01f);
    s.fog.medium.g = 0.4f;
    CameraDesc cam;
    cam.name = "front";
    cam.position = {0.0, 1.6, 7.5};
    cam.target = {0.0, 1.6, 0.0};
    cam.vfov_deg = 45;
    cam.aspect = 4.0 / 3.0;
    s.add_camera(cam);
    s.settings.max_bounces = 8;
    return s;
}

SceneDesc make_murky_glass_scene() {
    SceneDesc s;
    s.name = "murky-glass";
    MaterialId floor = s.add_material(diffuse_material("floor", Vec3(0.7f)));
    MaterialDesc water;
    water.name = "murky water";
    water.base_color = Vec3(1.0f);
    water.transmission = 1.0f;
    water.thickness = 1.0f;
    water.roughness = 0.3f;  // rough boundaries let light sampling reach the interior
    water.specular = 1.0f;
    water.ior = 1.33f;
    water.attenuation_color = Vec3(0.55f, 0.8f, 0.7f);  // KHR_materials_volume absorption
    water.attenuation_distance = 1.0f;
    water.interior_scattering = Vec3(1.5f, 2.0f, 2.5f);  // scatters blue more than red
    water.interior_g = 0.5f;
    MaterialId w = s.add_material(water);
    MaterialDesc milk = water;
    milk.name = "milky glass";
    milk.ior = 1.5f;
    milk.attenuation_distance = kInfinity;  // no absorption: white, scatters only
    milk.interior_scattering = Vec3(4.0f);
    milk.interior_g = 0.0f;
    milk.roughness = 0.3f;  // frosted
    MaterialId m = s.add_material(milk);
    MaterialDesc clear = milk;
    clear.name = "clear glass";
    clear.interior_scattering = Vec3(0.0f);
    clear.roughness = 0.0f;
    MaterialId c = s.add_material(clear);
    MaterialId lamp = s.add_material(diffuse_material("lamp", Vec3(0.0f), Vec3(12.0f)));
    s.add_object(shape_object("floor", ShapeKind::Quad, floor, scale_matrix({8, 1, 8})));
    s.add_object(shape_object("water cube", ShapeKind::Box, w, compose_trs({-1.3, 0.801, 0}, {0, 25, 0}, Vec3d(0.8))));
    s.add_object(shape_object("milky sphere", ShapeKind::Sphere, m, compose_trs({0.5, 0.7, 0.6}, {0, 0, 0}, Vec3d(0.7))));
    s.add_object(shape_object("clear sphere", ShapeKind::Sphere, c, compose_trs({1.9, 0.6, -0.4}, {0, 0, 0}, Vec3d(0.6))));
    s.add_object(shape_object("lamp", ShapeKind::Quad, lamp, compose_trs({1.0, 4.0, 2.0}, {150, 0, 0}, {1.5, 1, 1.0})));
    s.background.color = Vec3(0.25f, 0.28f, 0.35f);
    CameraDesc cam;
    cam.name = "front";
    cam.position = {0.0, 2.0, 6.0};
    cam.target = {0.1, 0.6, 0.0};
    cam.vfov_deg = 40;
    cam.aspect = 4.0 / 3.0;
    s.add_camera(cam);
    return s;
}

}  // namespace ptcr
