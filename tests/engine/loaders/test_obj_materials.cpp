// OBJ importer: MTL materials (values, emitters, missing and multiple MTL files) and their
// texture maps (resolution next to the MTL, placeholders, alpha, packing, bump and normal maps).
#include <stb_image_write.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/loaders/obj_loader.h"
#include "obj_test_util.h"

using namespace ptcr;
using namespace ptcr::obj_test;

namespace {

/// Writes a w x h PNG with `c` channels, every pixel `px`.
std::string write_png(const TempDir& dir, const std::string& name, int w, int h, int c,
                      std::vector<uint8_t> px) {
    std::vector<uint8_t> data;
    for (int i = 0; i < w * h; ++i) data.insert(data.end(), px.begin(), px.end());
    std::string path = (dir.path() / name).string();
    REQUIRE(stbi_write_png(path.c_str(), w, h, c, data.data(), w * c));
    return path;
}

}  // namespace

TEST_CASE("obj: MTL values map to the material model", "[obj]") {
    TempDir dir;
    const std::string mtl =
        "newmtl plain\nKd 0.5 0.25 0.125\n"
        "newmtl light\nKd 0.8 0.8 0.8\nKe 17 12 4\n"
        "newmtl shiny\nKd 0.2 0.2 0.2\nKs 0.5 0.5 0.5\nNs 98\nNi 1.33\n"
        "newmtl pbr\nKd 0.9 0.1 0.1\nNs 10\nPr 0.3\nPm 0.7\nPc 0.5\nPcr 0.2\nPs 0.4\naniso 0.5\n"
        "newmtl fade\nd 0.25\n"
        "newmtl fade_tr\nTr 0.75\n"
        "newmtl bright\nKd 1.5 -1 0.5\n"
        "newmtl glass\nKd 0 0 0\nKs 1 1 1\nTf 0.9 1 0.9\nNi 1.5\nillum 7\nd 0.1\n"
        "newmtl max_opaque\nKd 0.5 0.5 0.5\nTf 1 1 1\nNi 1.5\nillum 2\n"
        "newmtl odd\nTr 1\nNi 0.001\n";
    std::string obj = "mtllib m.mtl\n" + kTri;
    for (const char* name : {"plain", "light", "shiny", "pbr", "fade", "fade_tr", "bright", "glass",
                             "max_opaque", "odd"})
        obj += std::string("usemtl ") + name + "\nf 1 2 3\n";
    LoadResult r = load_text(dir, obj, mtl);
    REQUIRE(r.scene);
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    CHECK(s.objects.size() == 10);

    const MaterialDesc& plain = material_named(s, "plain");
    CHECK(plain.base_color == Vec3(0.5f, 0.25f, 0.125f));
    CHECK(plain.specular == 0.0f);
    CHECK(plain.emission == Vec3(0.0f));
    CHECK(plain.alpha_mode == AlphaMode::Opaque);
    CHECK(plain.ior == 1.5f);  // no Ni: PTCR's default, not tinyobjloader's 1

    const MaterialDesc& light = material_named(s, "light");
    CHECK(light.emission == Vec3(17, 12, 4));
    CHECK_FALSE(light.two_sided_emission);

    const MaterialDesc& shiny = material_named(s, "shiny");
    CHECK(shiny.specular == Approx(0.5f));
    CHECK(shiny.specular_color == Vec3(1.0f));
    CHECK(shiny.roughness == Approx(std::sqrt(2.0f / 100.0f)));
    CHECK(shiny.ior == Approx(1.33f));

    const MaterialDesc& pbr = material_named(s, "pbr");
    CHECK(pbr.roughness == Approx(0.3f));  // Pr wins over Ns
    CHECK(pbr.metallic == Approx(0.7f));
    CHECK(pbr.clearcoat == Approx(0.5f));
    CHECK(pbr.clearcoat_roughness == Approx(0.2f));
    CHECK(pbr.sheen_color == Vec3(0.4f));

    const MaterialDesc& fade = material_named(s, "fade");
    CHECK(fade.alpha == Approx(0.25f));
    CHECK(fade.alpha_mode == AlphaMode::Blend);
    const MaterialDesc& fade_tr = material_named(s, "fade_tr");
    CHECK(fade_tr.alpha == Approx(0.25f));  // Tr = 1 - d
    CHECK(fade_tr.alpha_mode == AlphaMode::Blend);

    const MaterialDesc& bright = material_named(s, "bright");
    CHECK(bright.base_color == Vec3(1.0f, 0.0f, 0.5f));
    const Diagnostic* clamp = find_diag(r, Severity::Warning, "'bright': Kd clamped");
    REQUIRE(clamp);
    CHECK(clamp->loc.file.find("m.mtl") != std::string::npos);
    CHECK(clamp->loc.line == 25);

    const MaterialDesc& glass = material_named(s, "glass");
    CHECK(glass.transmission == 1.0f);
    CHECK(glass.specular == 1.0f);
    CHECK(glass.ior == Approx(1.5f));
    CHECK(glass.base_color == Vec3(0.9f, 1.0f, 0.9f));  // the Tf filter
    CHECK(glass.alpha == 1.0f);                         // transmission, not cut-out

    const MaterialDesc& opaque = material_named(s, "max_opaque");
    CHECK(opaque.transmission == 0.0f);  // Tf 1 1 1 + Ni is the 3ds Max default, not glass

    const MaterialDesc& odd = material_named(s, "odd");
    CHECK(odd.alpha == 1.0f);  // Tr 1 read as opacity, not as an invisible material
    CHECK(odd.alpha_mode == AlphaMode::Opaque);
    CHECK(odd.ior == 1.5f);
    CHECK(find_diag(r, Severity::Warning, "'odd': Tr 1 would make the material invisible"));
    CHECK(find_diag(r, Severity::Warning, "is not a usable index of refraction"));
}

TEST_CASE("obj: the Cornell box's Ke emitter and embree's Ka convention", "[obj]") {
    TempDir dir;
    LoadResult ke =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl light\nf 1 2 3\n",
                  "newmtl light\nKa 0.78 0.78 0.78\nKd 0.78 0.78 0.78\nKs 0 0 0\nKe 17 12 4\n");
    REQUIRE(ke.scene);
    CHECK(ke.scene->materials[0].emission == Vec3(17, 12, 4));
    CHECK(ke.scene->materials[0].specular == 0.0f);
    CHECK(ke.scene->materials[0].roughness == 1.0f);

    LoadResult ka = load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl light\nf 1 2 3\n",
                              "newmtl light\nKa 20 20 20\nKd 1 1 1\n");
    REQUIRE(ka.scene);
    CHECK(ka.scene->materials[0].emission == Vec3(20.0f));
    CHECK(find_diag(ka, Severity::Warning, "Ka above 1 read as emission"));
}

TEST_CASE("obj: a missing MTL file warns and falls back to the default material", "[obj]") {
    TempDir dir;
    LoadResult r = load_text(dir, "mtllib nowhere.mtl\n" + kTri + "usemtl red\nf 1 2 3\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    const Diagnostic* d = find_diag(r, Severity::Warning, "nowhere.mtl");
    REQUIRE(d);
    CHECK(d->loc.line == 1);
    CHECK(find_diag(r, Severity::Warning, "red"));
    REQUIRE(r.scene->objects.size() == 1);
    CHECK(r.scene->objects[0].material == -1);  // the renderer's default grey diffuse
    CHECK(r.scene->materials.empty());
    CHECK(triangle_count(*r.scene) == 1);
}

TEST_CASE("obj: every MTL of one mtllib statement is loaded, relative to the OBJ", "[obj]") {
    TempDir dir;
    dir.write("mats/a.mtl", "newmtl a\nKd 1 0 0\n");
    dir.write("mats/b.mtl", "newmtl b\nKd 0 1 0\n");
    LoadResult r = load_obj(dir.write("model.obj", "mtllib mats/a.mtl mats/b.mtl\n" + kTri +
                                                       "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n"));
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(r.diagnostics.all().empty());
    CHECK(r.scene->materials.size() == 2);
    CHECK(r.scene->objects.size() == 2);
}

TEST_CASE("obj: textures resolve next to the MTL; missing ones become placeholders", "[obj]") {
    TempDir dir;
    dir.write("mats/m.mtl",
              "newmtl t\nKd 0.5 0.5 0.5\nmap_Kd -s 2 3 1 -o 0.5 0.25 0 tex/missing.png\n"
              "map_Ke glow.png\nnorm -bm 0.5 n.png\nmap_Pr rough.png\nmap_Pm metal.png\n"
              "map_Ks spec.png\n");
    LoadResult r =
        load_obj(dir.write("model.obj", "mtllib mats/m.mtl\n" + kTri + "usemtl t\nf 1 2 3\n"));
    REQUIRE(r.scene);  // still loads
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    const MaterialDesc& m = material_named(s, "t");
    REQUIRE(m.base_color_texture.present());
    CHECK(m.base_color == Vec3(0.5f));
    const TextureDesc& t = s.textures[static_cast<size_t>(m.base_color_texture.texture)];
    const Image& img = s.images[static_cast<size_t>(t.image)];
    CHECK(img.name == (dir.path() / "mats/tex/missing.png").lexically_normal().string());
    const Image placeholder = make_missing_texture_image("x");
    CHECK(img.width == placeholder.width);
    CHECK(img.u8 == placeholder.u8);
    const Diagnostic* d = find_diag(r, Severity::Warning, "tex/missing.png");
    REQUIRE(d);
    CHECK(d->loc.line == 3);
    // -s and -o in bottom-left UVs become a top-left transform: v' = s v + (1 - s - o).
    CHECK(m.base_color_texture.transform.scale == Vec2(2.0f, 3.0f));
    CHECK(m.base_color_texture.transform.offset.x == Approx(0.5f));
    CHECK(m.base_color_texture.transform.offset.y == Approx(1.0f - 3.0f - 0.25f));

    CHECK(m.emissive_texture.present());
    CHECK(m.emission == Vec3(1.0f));  // map_Ke without Ke
    REQUIRE(m.normal_texture.present());
    CHECK(m.normal_texture.scale == Approx(0.5f));
    REQUIRE(m.metallic_roughness_texture.present());
    CHECK(m.roughness == 1.0f);
    CHECK(m.metallic == 1.0f);
    const TextureDesc& mr = s.textures[static_cast<size_t>(m.metallic_roughness_texture.texture)];
    CHECK(s.images[static_cast<size_t>(mr.image)].channels == 3);
    CHECK(find_diag(r, Severity::Warning, "map_Ks not supported"));
}

TEST_CASE("obj: map_d becomes the base colour alpha (cut-out)", "[obj]") {
    TempDir dir;
    LoadResult r =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl leaf\nf 1 2 3\nusemtl veil\nf 1 3 2\n",
                  "newmtl leaf\nmap_Kd leaf.png\nmap_d -clamp on leaf_mask.png\n"
                  "newmtl veil\nd 0.5\nmap_d mask.png\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    const MaterialDesc& leaf = material_named(s, "leaf");
    CHECK(leaf.alpha_mode == AlphaMode::Mask);
    REQUIRE(leaf.base_color_texture.present());
    CHECK(leaf.base_color == Vec3(1.0f));  // map_Kd without Kd: the texture unmodulated
    const Image& img = s.images[static_cast<size_t>(
        s.textures[static_cast<size_t>(leaf.base_color_texture.texture)].image)];
    CHECK(img.channels == 4);
    const MaterialDesc& veil = material_named(s, "veil");
    CHECK(veil.alpha_mode == AlphaMode::Blend);
    CHECK(veil.alpha == Approx(0.5f));
    CHECK(veil.base_color_texture.present());
}

TEST_CASE("obj: real texture files are decoded and packed", "[obj]") {
    TempDir dir;
    write_png(dir, "albedo.png", 2, 2, 3, {200, 100, 50});
    write_png(dir, "mask.png", 4, 4, 1, {77});
    write_png(dir, "rough.png", 2, 2, 1, {64});
    write_png(dir, "metal.png", 4, 4, 3, {255, 255, 255});
    write_png(dir, "bumpy_normals.png", 4, 4, 3, {128, 128, 255});
    write_png(dir, "height.png", 4, 4, 1, {128});
    LoadResult r =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n",
                  "newmtl a\nKd 1 1 1\nmap_Kd albedo.png\nmap_d mask.png\n"
                  "map_Pr rough.png\nmap_Pm metal.png\nmap_Bump bumpy_normals.png\n"
                  "newmtl b\nmap_Bump height.png\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    auto image_of = [&](const TextureSlot& slot) -> const Image& {
        REQUIRE(slot.present());
        return s.images[static_cast<size_t>(s.textures[static_cast<size_t>(slot.texture)].image)];
    };
    const MaterialDesc& a = material_named(s, "a");
    const Image& base = image_of(a.base_color_texture);  // albedo RGB + mask as alpha
    REQUIRE(base.channels == 4);
    CHECK(base.width == 4);
    CHECK(base.u8[0] == 200);
    CHECK(base.u8[1] == 100);
    CHECK(base.u8[2] == 50);
    CHECK(base.u8[3] == 77);
    CHECK(a.alpha_mode == AlphaMode::Mask);
    const Image& mr = image_of(a.metallic_roughness_texture);  // G = roughness, B = metallic
    REQUIRE(mr.channels == 3);
    CHECK(mr.width == 4);
    CHECK(mr.u8[1] == 64);
    CHECK(mr.u8[2] == 255);
    const Image& normal = image_of(a.normal_texture);  // looks like a normal map: used
    CHECK(normal.width == 4);
    CHECK(normal.u8[2] == 255);
    CHECK_FALSE(material_named(s, "b").normal_texture.present());  // grey: a height map
    CHECK(find_diag(r, Severity::Warning, "'height.png' is a height (bump) map"));
    for (const Image& img : s.images) CHECK(img.name.find("height.png") == std::string::npos);
    CHECK_FALSE(find_diag(r, Severity::Warning, "placeholder"));
}

TEST_CASE("obj: bump maps are ignored unless they are normal maps", "[obj]") {
    TempDir dir;
    LoadResult r =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl h\nf 1 2 3\nusemtl n\nf 1 3 2\n",
                  "newmtl h\nmap_Bump height.png\nnewmtl n\nmap_Bump -bm 0.8 brick_normal.png\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK_FALSE(material_named(*r.scene, "h").normal_texture.present());
    CHECK(find_diag(r, Severity::Warning, "bump mapping is not supported"));
    const MaterialDesc& n = material_named(*r.scene, "n");
    REQUIRE(n.normal_texture.present());
    CHECK(n.normal_texture.scale == Approx(0.8f));
}
