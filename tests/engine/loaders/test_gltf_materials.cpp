// glTF importer: materials and their extensions, textures and samplers, cameras and lights.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/loaders/gltf_loader.h"
#include "engine/scene_loader.h"
#include "gltf_test_util.h"

using namespace ptcr;
using namespace ptcr::gltf_test;
using json = nlohmann::json;

// --- Materials, textures, cameras, lights --------------------------------------------------

TEST_CASE("gltf: default material follows glTF, not MaterialDesc", "[gltf]") {
    auto dir = temp_dir("default_material");
    Gltf g = triangle_gltf();
    g.push("materials", json::object());  // every property at its glTF default
    g.mesh({{"attributes", {{"POSITION", 0}}}, {"material", 0}});
    g.node({{"mesh", 1}});
    g.j["scenes"][0]["nodes"].push_back(1);
    LoadResult r = load_gltf(g.write(dir, "defaults"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    REQUIRE(r.scene->objects.size() == 2);
    for (const ObjectDesc& o : r.scene->objects) {
        REQUIRE(o.material >= 0);
        const MaterialDesc& m = r.scene->materials[static_cast<size_t>(o.material)];
        CHECK(m.base_color == Vec3(1.0f));
        CHECK(m.alpha == 1.0f);
        CHECK(m.metallic == 1.0f);
        CHECK(m.roughness == 1.0f);
        CHECK(m.specular == 1.0f);
        CHECK(m.specular_color == Vec3(1.0f));
        CHECK(m.ior == 1.5f);
        CHECK(m.emission == Vec3(0.0f));
        CHECK(m.alpha_mode == AlphaMode::Opaque);
        CHECK_FALSE(m.double_sided);
        CHECK_FALSE(m.unlit);
        CHECK(m.transmission == 0.0f);
        CHECK(std::isinf(m.attenuation_distance));
    }
}

TEST_CASE("gltf: material mapping with every supported extension", "[gltf]") {
    auto dir = temp_dir("materials");
    Gltf g = triangle_gltf();
    g.push("images", {{"uri", "data:image/png;base64," + base64(tiny_png())}});
    g.push("textures", {{"source", 0}});
    const json tex = {{"index", 0}};
    g.push("materials", {{"name", "everything"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.5, 0.25, 0.125, 0.75}},
                           {"metallicFactor", 0.3},
                           {"roughnessFactor", 0.6},
                           {"baseColorTexture", tex},
                           {"metallicRoughnessTexture", {{"index", 0}, {"texCoord", 1}}}}},
                         {"normalTexture", {{"index", 0}, {"scale", 0.8}}},
                         {"occlusionTexture", {{"index", 0}, {"strength", 0.4}}},
                         {"emissiveTexture", tex},
                         {"emissiveFactor", {1.0, 0.5, 0.25}},
                         {"alphaMode", "MASK"},
                         {"alphaCutoff", 0.3},
                         {"doubleSided", true},
                         {"extensions",
                          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}},
                           {"KHR_materials_ior", {{"ior", 1.33}}},
                           {"KHR_materials_specular",
                            {{"specularFactor", 0.7},
                             {"specularColorFactor", {0.9, 0.8, 0.7}},
                             {"specularTexture", tex},
                             {"specularColorTexture", tex}}},
                           {"KHR_materials_transmission",
                            {{"transmissionFactor", 0.9}, {"transmissionTexture", tex}}},
                           {"KHR_materials_volume",
                            {{"thicknessFactor", 0.2},
                             {"thicknessTexture", tex},
                             {"attenuationDistance", 3.0},
                             {"attenuationColor", {0.9, 0.5, 0.1}}}},
                           {"KHR_materials_clearcoat",
                            {{"clearcoatFactor", 0.6},
                             {"clearcoatTexture", tex},
                             {"clearcoatRoughnessFactor", 0.2},
                             {"clearcoatRoughnessTexture", tex},
                             {"clearcoatNormalTexture", {{"index", 0}, {"scale", 0.5}}}}},
                           {"KHR_materials_sheen",
                            {{"sheenColorFactor", {0.3, 0.2, 0.1}},
                             {"sheenColorTexture", tex},
                             {"sheenRoughnessFactor", 0.4},
                             {"sheenRoughnessTexture", tex}}}}}});
    g.push("materials",
           {{"extensions", {{"KHR_materials_unlit", json::object()}}}, {"alphaMode", "BLEND"}});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    g.j["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        g.floats({0, 1, 1, 1, 0, 0}, "VEC2");
    g.mesh({{"attributes", {{"POSITION", 0}}}, {"material", 1}});
    g.j["scenes"][0]["nodes"].push_back(g.node({{"mesh", 1}}));
    g.j["extensionsUsed"] = {"KHR_materials_emissive_strength",
                             "KHR_materials_ior",
                             "KHR_materials_specular",
                             "KHR_materials_transmission",
                             "KHR_materials_volume",
                             "KHR_materials_clearcoat",
                             "KHR_materials_sheen",
                             "KHR_materials_unlit"};
    LoadResult r = load_gltf(g.write(dir, "materials"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    REQUIRE(r.scene->materials.size() == 2);
    const MaterialDesc& m = r.scene->materials[static_cast<size_t>(r.scene->objects[0].material)];
    CHECK(m.name == "everything");
    CHECK(near(m.base_color, Vec3(0.5f, 0.25f, 0.125f)));
    CHECK(m.alpha == 0.75f);
    CHECK(m.metallic == Approx(0.3f));
    CHECK(m.roughness == Approx(0.6f));
    CHECK(m.base_color_texture.texture == 0);
    CHECK(m.metallic_roughness_texture.texcoord == 1);
    CHECK(m.normal_texture.present());
    CHECK(m.normal_texture.scale == Approx(0.8f));
    CHECK(m.occlusion_texture.scale == Approx(0.4f));
    CHECK(m.emissive_texture.present());
    CHECK(near(m.emission, Vec3(4.0f, 2.0f, 1.0f)));
    CHECK(m.alpha_mode == AlphaMode::Mask);
    CHECK(m.alpha_cutoff == Approx(0.3f));
    CHECK(m.double_sided);
    CHECK(m.ior == Approx(1.33f));
    CHECK(m.specular == Approx(0.7f));
    CHECK(near(m.specular_color, Vec3(0.9f, 0.8f, 0.7f)));
    CHECK(m.specular_texture.present());
    CHECK(m.specular_color_texture.present());
    CHECK(m.transmission == Approx(0.9f));
    CHECK(m.transmission_texture.present());
    CHECK(m.thickness == Approx(0.2f));
    CHECK(m.thickness_texture.present());
    CHECK(m.attenuation_distance == Approx(3.0f));
    CHECK(near(m.attenuation_color, Vec3(0.9f, 0.5f, 0.1f)));
    CHECK(m.clearcoat == Approx(0.6f));
    CHECK(m.clearcoat_texture.present());
    CHECK(m.clearcoat_roughness == Approx(0.2f));
    CHECK(m.clearcoat_roughness_texture.present());
    CHECK(m.clearcoat_normal_texture.scale == Approx(0.5f));
    CHECK(near(m.sheen_color, Vec3(0.3f, 0.2f, 0.1f)));
    CHECK(m.sheen_color_texture.present());
    CHECK(m.sheen_roughness == Approx(0.4f));
    CHECK(m.sheen_roughness_texture.present());
    CHECK_FALSE(m.unlit);
    // One glTF texture used by every slot: one TextureDesc, one image.
    CHECK(r.scene->textures.size() == 1);
    CHECK(r.scene->images.size() == 1);
    const MaterialDesc& u = r.scene->materials[static_cast<size_t>(r.scene->objects[1].material)];
    CHECK(u.unlit);
    CHECK(u.alpha_mode == AlphaMode::Blend);
    CHECK(u.metallic == 1.0f);
    // The normal-mapped primitive got tangents; the unlit one needs none.
    const MeshDesc& mapped = r.scene->meshes[static_cast<size_t>(r.scene->objects[0].mesh)];
    CHECK(mapped.tangents.size() == mapped.positions.size());
    CHECK(r.scene->meshes[static_cast<size_t>(r.scene->objects[1].mesh)].tangents.empty());
}

TEST_CASE("gltf: KHR_texture_transform and samplers", "[gltf]") {
    auto dir = temp_dir("texture_transform");
    Gltf g = triangle_gltf();
    g.push("images", {{"uri", "data:image/png;base64," + base64(tiny_png())}});
    g.push("samplers", {{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33648}});
    g.push("samplers", {{"magFilter", 9729}, {"wrapS", 10497}, {"wrapT", 33071}});
    g.push("textures", {{"source", 0}, {"sampler", 0}});
    g.push("textures", {{"source", 0}, {"sampler", 1}});
    g.push("textures", {{"source", 0}});
    json xf = {{"offset", {0.5, 0.25}}, {"rotation", 1.5}, {"scale", {2.0, 3.0}}, {"texCoord", 1}};
    g.push("materials",
           {{"pbrMetallicRoughness",
             {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", xf}}}}},
              {"metallicRoughnessTexture", {{"index", 1}}}}},
            {"emissiveTexture", {{"index", 2}, {"texCoord", 1}}}});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    g.j["extensionsUsed"] = {"KHR_texture_transform"};
    LoadResult r = load_gltf(g.write(dir, "xform"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const MaterialDesc& m = r.scene->materials[0];
    const TextureSlot& b = m.base_color_texture;
    CHECK(b.transform.offset == Vec2(0.5f, 0.25f));
    CHECK(b.transform.rotation == 1.5f);
    CHECK(b.transform.scale == Vec2(2.0f, 3.0f));
    CHECK(b.texcoord == 1);
    CHECK(m.metallic_roughness_texture.texcoord == 0);
    CHECK(m.metallic_roughness_texture.transform.scale == Vec2(1.0f));
    CHECK(m.emissive_texture.texcoord == 1);
    const auto& tex = r.scene->textures;
    REQUIRE(tex.size() == 3);
    const TextureDesc& t0 = tex[static_cast<size_t>(b.texture)];
    CHECK(t0.filter == FilterMode::Nearest);
    CHECK(t0.wrap_s == WrapMode::ClampToEdge);
    CHECK(t0.wrap_t == WrapMode::MirroredRepeat);
    const TextureDesc& t1 = tex[static_cast<size_t>(m.metallic_roughness_texture.texture)];
    CHECK(t1.filter == FilterMode::Linear);
    CHECK(t1.wrap_s == WrapMode::Repeat);
    CHECK(t1.wrap_t == WrapMode::ClampToEdge);
    const TextureDesc& t2 = tex[static_cast<size_t>(m.emissive_texture.texture)];
    CHECK(t2.filter == FilterMode::Linear);
    CHECK(t2.wrap_s == WrapMode::Repeat);
    CHECK(r.scene->images.size() == 1);  // three textures share one image
}

TEST_CASE("gltf: cameras from nodes", "[gltf]") {
    auto dir = temp_dir("cameras");
    Gltf g = triangle_gltf();
    // Centre the triangle's bounds on the origin so the target lands there.
    g.j["nodes"][0]["translation"] = {-0.5, -0.5, 0};
    g.push("cameras", {{"type", "perspective"},
                       {"name", "persp"},
                       {"perspective", {{"yfov", 0.8}, {"aspectRatio", 1.5}, {"znear", 0.1}}}});
    g.push("cameras",
           {{"type", "orthographic"},
            {"orthographic", {{"xmag", 3.0}, {"ymag", 2.0}, {"znear", 0.1}, {"zfar", 10}}}});
    const double s = std::sqrt(0.5);
    g.j["scenes"][0]["nodes"].push_back(g.node({{"camera", 0}, {"translation", {0, 0, 5}}}));
    // Rotated 90 degrees about Y: looks down -X.
    g.j["scenes"][0]["nodes"].push_back(g.node(
        {{"camera", 1}, {"name", "side"}, {"translation", {5, 0, 0}}, {"rotation", {0, s, 0, s}}}));
    LoadResult r = load_gltf(g.write(dir, "cameras"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    REQUIRE(r.scene->cameras.size() == 2);
    const CameraDesc& p = r.scene->cameras[0];
    CHECK(p.name == "persp");
    CHECK(near(p.position, Vec3d(0, 0, 5)));
    CHECK(near(p.target, Vec3d(0, 0, 0)));
    CHECK(near(p.up, Vec3d(0, 1, 0)));
    CHECK(p.vfov_deg == Approx(0.8 * 180.0 / 3.14159265358979323846));
    CHECK(p.aspect == Approx(1.5));
    CHECK_FALSE(p.orthographic);
    const CameraDesc& o = r.scene->cameras[1];
    CHECK(o.name == "side");
    CHECK(o.orthographic);
    CHECK(o.ortho_height == Approx(4.0));
    CHECK(o.aspect == Approx(1.5));
    CHECK(near(o.position, Vec3d(5, 0, 0)));
    CHECK(near(glm::normalize(o.target - o.position), Vec3d(-1, 0, 0)));
    CHECK(near(o.up, Vec3d(0, 1, 0)));
}

TEST_CASE("gltf: KHR_lights_punctual", "[gltf]") {
    auto dir = temp_dir("lights");
    Gltf g = triangle_gltf();
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "spot"},
         {"name", "spot"},
         {"color", {1.0, 0.5, 0.25}},
         {"intensity", 20.0},
         {"range", 8.0},
         {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
        {{"type", "point"}, {"intensity", 3.0}},
        {{"type", "directional"}, {"intensity", 2.0}}};
    g.j["extensionsUsed"] = {"KHR_lights_punctual"};
    for (int i = 0; i < 3; ++i)
        g.j["scenes"][0]["nodes"].push_back(
            g.node({{"translation", {double(i), 2.0, 0.0}},
                    {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}}));
    LoadResult r = load_gltf(g.write(dir, "lights"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const auto& l = r.scene->lights;
    REQUIRE(l.size() == 3);
    CHECK(l[0].kind == LightDesc::Kind::Spot);
    CHECK(l[0].name == "spot");
    CHECK(l[0].color == Vec3(1.0f, 0.5f, 0.25f));
    CHECK(l[0].intensity == 20.0f);
    CHECK(l[0].range == 8.0f);
    CHECK(l[0].inner_cone == Approx(0.2f));
    CHECK(l[0].outer_cone == Approx(0.5f));
    CHECK(l[1].kind == LightDesc::Kind::Point);
    CHECK(l[1].range == 0.0f);
    CHECK(l[1].color == Vec3(1.0f));
    CHECK(near(transform_point(l[1].transform, Vec3d(0)), Vec3d(1, 2, 0)));
    CHECK(l[2].kind == LightDesc::Kind::Directional);
}

TEST_CASE("gltf: hand-written file with a camera and a light", "[gltf]") {
    const std::string path = std::string(PTCR_TEST_DATA) + "/gltf/quad_camera_light.gltf";
    LoadResult r = load_scene(path);
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const SceneDesc& s = *r.scene;
    CHECK(s.name == "quad_camera_light");
    REQUIRE(s.objects.size() == 1);
    CHECK(s.objects[0].name == "quad");
    CHECK(s.meshes[0].indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
    CHECK(s.materials[0].name == "red");
    CHECK(s.materials[0].metallic == 0.0f);
    REQUIRE(s.cameras.size() == 1);
    CHECK(s.cameras[0].name == "eye");
    CHECK(near(s.cameras[0].position, Vec3d(0, 0, 5)));
    CHECK(near(s.cameras[0].target, Vec3d(0, 0, 0)));
    CHECK(s.cameras[0].vfov_deg == Approx(0.5 * 180.0 / 3.14159265358979323846));
    CHECK(s.cameras[0].aspect == 0.0);
    REQUIRE(s.lights.size() == 1);
    CHECK(s.lights[0].name == "bulb");
    CHECK(near(transform_point(s.lights[0].transform, Vec3d(0)), Vec3d(0, 2, 1)));
}
