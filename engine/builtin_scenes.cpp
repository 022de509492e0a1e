#include "engine/builtin_scenes.h"

#include <algorithm>

#include "engine/mesh_shapes.h"

namespace ptcr {

const std::vector<BuiltinSceneInfo>& builtin_scenes() {
    static const std::vector<BuiltinSceneInfo> kScenes = {
        {"cornell", "the classic Cornell box (measured geometry and colours) with its area light"},
        {"furnace", "white furnace: a diffuse sphere of albedo 1 under a uniform environment of 1"},
        {"furnace-half", "a diffuse sphere of albedo 0.5 under a uniform environment of 1"},
        {"materials", "material chart: rows of metal, plastic, glass, coated and sheen spheres by roughness"},
        {"fog-shafts", "light shafts: an area light shining through slits in a slab into thin fog"},
        {"murky-glass", "scattering interiors: murky water, milky and clear glass on a floor"},
        {"seed-outdoor", "PTCR 2.0 #1: a 200k-triangle glass blob and a metal knot on a bumpy carpet under the sky, shallow focus"},
        {"seed-sun-slit", "PTCR 2.0 #2: the sun through a slit into a room in thin fog, a glowing cube and a mirror"},
        {"seed-sphere-chart", "PTCR 2.0 #3: 11x11 spheres, metal along x and roughness along y, low sun"},
        {"seed-water", "PTCR 2.0 #4: normal-mapped water with fog inside, objects standing in it"},
        {"seed-cornell-spheres", "PTCR 2.0 #5: the Cornell box with diffuse, glass and metal spheres in light fog"},
        {"seed-nested", "PTCR 2.0 #6: a metal cube in a glass sphere on a glass cube holding a metal sphere"},
        {"seed-glow-fog", "PTCR 2.0 #7: a glowing 400k-triangle knot in dense fog"},
        {"seed-rgb-shafts", "PTCR 2.0 #8: red, green and blue lights shining through a glass ball into fog"},
    };
    return kScenes;
}

std::optional<SceneDesc> make_builtin_scene(const std::string& name) {
    if (name == "cornell") return make_cornell_box();
    if (name == "furnace") return make_furnace_scene(1.0f);
    if (name == "furnace-half") return make_furnace_scene(0.5f);
    if (name == "materials") return make_material_chart();
    if (name == "fog-shafts") return make_fog_shafts_scene();
    if (name == "murky-glass") return make_murky_glass_scene();
    if (name == "seed-outdoor") return make_seed_outdoor_scene();
    if (name == "seed-sun-slit") return make_seed_sun_slit_scene();
    if (name == "seed-sphere-chart") return make_seed_sphere_chart_scene();
    if (name == "seed-water") return make_seed_water_scene();
    if (name == "seed-cornell-spheres") return make_seed_cornell_spheres_scene();
    if (name == "seed-nested") return make_seed_nested_scene();
    if (name == "seed-glow-fog") return make_seed_glow_fog_scene();
    if (name == "seed-rgb-shafts") return make_seed_rgb_shafts_scene();
    return std::nullopt;
}

namespace {

// Cornell box data (https://www.graphics.cornell.edu/online/box/data.html), millimetres.
Vec3 mm(float x, float y, float z) { return Vec3(x, y, z) * 0.001f; }

void add_quad(SceneDesc& s, const std::string& name, MaterialId mat, Vec3 a, Vec3 b, Vec3 c,
              Vec3 d) {
    MeshDesc m = make_quad_from_corners(a, b, c, d);
    m.name = name;
    ObjectDesc o;
    o.name = name;
    o.shape = ShapeKind::Mesh;
    o.mesh = s.add_mesh(std::move(m));
    o.material = mat;
    s.add_object(std::move(o));
}

// A box block given by its four top corners (counter-clockwise seen from above) and height.
void add_block(SceneDesc& s, const std::string& name, MaterialId mat, const Vec3 top[4],
               float height) {
    MeshDesc m;
    m.name = name;
    auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
        MeshDesc q = make_quad_from_corners(a, b, c, d);
        auto base = static_cast<uint32_t>(m.positions.size());
        m.positions.insert(m.positions.end(), q.positions.begin(), q.positions.end());
        m.normals.insert(m.normals.end(), q.normals.begin(), q.normals.end());
        m.uvs.insert(m.uvs.end(), q.uvs.begin(), q.uvs.end());
        for (uint32_t i : q.indices) m.indices.push_back(base + i);
    };
    Vec3 bottom[4];
    for (int i = 0; i < 4; ++i) bottom[i] = top[i] - Vec3(0, height, 0);
    quad(top[0], top[1], top[2], top[3]);
    for (int i = 0; i < 4; ++i) {
        int j = (i + 1) % 4;
        quad(bottom[i], bottom[j], top[j], top[i]);
    }
    quad(bottom[3], bottom[2], bottom[1], bottom[0]);
    ObjectDesc o;
    o.name = name;
    o.mesh = s.add_mesh(std::move(m));
    o.material = mat;
    s.add_object(std::move(o));
}

}  // namespace

SceneDesc make_cornell_box() {
    SceneDesc s;
    s.name = "cornell";
    // Reflectances and emission: the widely used RGB fit of the measured spectra.
    MaterialId white = s.add_material(diffuse_material("white", {0.725f, 0.71f, 0.68f}, {0, 0, 0}, false));
    MaterialId red = s.add_material(diffuse_material("red", {0.63f, 0.065f, 0.05f}, {0, 0, 0}, false));
    MaterialId green = s.add_material(diffuse_material("green", {0.14f, 0.45f, 0.091f}, {0, 0, 0}, false));
    MaterialId light = s.add_material(diffuse_material("light", {0.78f, 0.78f, 0.78f}, {17.0f, 12.0f, 4.0f}, false));

    add_quad(s, "floor", white, mm(552.8f, 0, 0), mm(0, 0, 0), mm(0, 0, 559.2f), mm(549.6f, 0, 559.2f));
    add_quad(s, "ceiling", white, mm(556, 548.8f, 0), mm(556, 548.8f, 559.2f), mm(0, 548.8f, 559.2f),
             mm(0, 548.8f, 0));
    add_quad(s, "back wall", white, mm(549.6f, 0, 559.2f), mm(0, 0, 559.2f), mm(0, 548.8f, 559.2f),
             mm(556, 548.8f, 559.2f));
    add_quad(s, "green wall", green, mm(0, 0, 559.2f), mm(0, 0, 0), mm(0, 548.8f, 0),
             mm(0, 548.8f, 559.2f));
    add_quad(s, "red wall", red, mm(552.8f, 0, 0), mm(549.6f, 0, 559.2f), mm(556, 548.8f, 559.2f),
             mm(556, 548.8f, 0));
    // The light hangs 0.5 mm below the ceiling and faces down.
    add_quad(s, "light", light, mm(343, 548.3f, 227), mm(343, 548.3f, 332), mm(213, 548.3f, 332),
             mm(213, 548.3f, 227));
    const Vec3 short_top[4] = {mm(130, 165, 65), mm(82, 165, 225), mm(240, 165, 272), mm(290, 165, 114)};
    add_block(s, "short block", white, short_top, 0.165f);
    const Vec3 tall_top[4] = {mm(423, 330, 247), mm(265, 330, 296), mm(314, 330, 456), mm(472, 330, 406)};
    add_block(s, "tall block", white, tall_top, 0.330f);

    CameraDesc cam;
    cam.name = "front";
    cam.position = {0.278, 0.273, -0.800};
    cam.target = {0.278, 0.273, 0.0};
    cam.vfov_deg = 39.3077;
    cam.aspect = 1.0;
    s.add_camera(cam);
    s.background.color = Vec3(0.0f);
    return s;
}

SceneDesc make_material_chart() {
    SceneDesc s;
    s.name = "materials";
    const int cols = 6;
    const float rough[cols] = {0.0f, 0.1f, 0.25f, 0.45f, 0.7f, 1.0f};
    auto sphere = [&](MaterialDesc m, double x, double y) {
        ObjectDesc o;
        o.name = m.name;
        o.shape = ShapeKind::Sphere;
        o.material = s.add_material(std::move(m));
        o.transform = compose_trs({x, y, 0.0}, {0, 0, 0}, Vec3d(0.42));
        s.add_object(o);
    };
    for (int row = 0; row < 5; ++row)
        for (int c = 0; c < cols; ++c) {
            MaterialDesc m;
            m.roughness = rough[c];
            m.specular = 1.0f;
            switch (row) {
                case 0: m.name = "gold"; m.metallic = 1.0f; m.base_color = {1.0f, 0.78f, 0.34f}; break;
                case 1: m.name = "red plastic"; m.base_color = {0.7f, 0.05f, 0.04f}; break;
                case 2: m.name = "glass"; m.base_color = {0.95f, 0.98f, 1.0f}; m.transmission = 1.0f; m.thickness = 1.0f; break;
                case 3: m.name = "clearcoat over blue"; m.base_color = {0.05f, 0.15f, 0.6f}; m.roughness = 0.6f;
                        m.clearcoat = 1.0f; m.clearcoat_roughness = rough[c]; break;
                default: m.name = "sheen cloth"; m.base_color = {0.3f, 0.05f, 0.1f}; m.specular = 0.0f;
                         m.sheen_color = {1.0f, 0.6f, 0.7f}; m.sheen_roughness = std::max(0.1f, rough[c]); break;
            }
            m.name += " r" + std::to_string(rough[c]).substr(0, 4);
            sphere(m, (c - 2.5) * 1.0, (2 - row) * 1.0 + 0.5);
        }
    // A checker floor (the seed's checker texture) and a large soft light above and in front.
    TextureDesc checker;
    checker.name = "checker";
    checker.kind = TextureDesc::Kind::Checker;
    checker.checker_a = Vec3(0.8f);
    checker.checker_b = Vec3(0.25f);
    checker.checker_scale = 12.0f;
    TextureId ct = s.add_texture(checker);
    MaterialDesc floor = diffuse_material("checker floor", Vec3(1.0f));
    floor.base_color_texture.texture = ct;
    ObjectDesc f;
    f.name = "floor";
    f.shape = ShapeKind::Quad;
    f.material = s.add_material(floor);
    f.transform = compose_trs({0, -2.0, 0}, {0, 0, 0}, {8, 1, 8});
    s.add_object(f);
    ObjectDesc back = f;
    back.name = "backdrop";
    back.transform = compose_trs({0, 2, -1.5}, {90, 0, 0}, {8, 1, 4});
    s.add_object(back);
    ObjectDesc lamp;
    lamp.name = "softbox";
    lamp.shape = ShapeKind::Quad;
    lamp.material = s.add_material(diffuse_material("softbox", Vec3(0.0f), Vec3(6.0f)));
    lamp.transform = compose_trs({0, 5, 4}, {-150, 0, 0}, {4, 1, 1.5});
    s.add_object(lamp);
    s.background.color = Vec3(0.25f, 0.3f, 0.4f);
    CameraDesc cam;
    cam.name = "front";
    cam.position = {0, 0.5, 9.5};
    cam.target = {0, 0.5, 0};
    cam.vfov_deg = 36;
    cam.aspect = 1.3;
    s.add_camera(cam);
    return s;
}

SceneDesc make_furnace_scene(float albedo) {
    SceneDesc s;
    s.name = albedo == 1.0f ? "furnace" : "furnace-half";
    MaterialId mat = s.add_material(diffuse_material("diffuse", Vec3(albedo), Vec3(0.0f), false));
    ObjectDesc o;
    o.name = "sphere";
    o.shape = ShapeKind::Sphere;
    o.material = mat;
    s.add_object(o);
    CameraDesc cam;
    cam.name = "front";
    cam.position = {0, 0, 4};
    cam.target = {0, 0, 0};
    cam.vfov_deg = 30;
    cam.aspect = 1.0;
    s.add_camera(cam);
    s.background.color = Vec3(1.0f);
    return s;
}

}  // namespace ptcr
