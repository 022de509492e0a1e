#pragma once
// Helpers shared by the native scene format tests (test_native*.cpp): scratch directories,
// diagnostics lookups, an exact field-by-field scene comparison and a save/load round trip.
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "temp_dir.h"
#include "engine/loaders/native_scene.h"
#include "engine/scene_loader.h"

namespace ptcr::native_test {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed when the test ends.
using test::TempDir;  // tests/temp_dir.h

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline std::string dump(const LoadResult& r) {
    std::string s;
    for (const Diagnostic& d : r.diagnostics.all()) s += format_diagnostic(d) + "\n";
    return s;
}

/// The first diagnostic of `sev` whose message contains `text`, or null.
inline const Diagnostic* find_diag(const LoadResult& r, Severity sev, const std::string& text) {
    for (const Diagnostic& d : r.diagnostics.all())
        if (d.severity == sev && d.message.find(text) != std::string::npos) return &d;
    return nullptr;
}

// --- Field-by-field comparison (exact: floats must round-trip bit for bit) ------------------

inline void check_slot(const TextureSlot& a, const TextureSlot& b) {
    CHECK(a.texture == b.texture);
    CHECK(a.texcoord == b.texcoord);
    CHECK(a.scale == b.scale);
    CHECK(a.transform.offset == b.transform.offset);
    CHECK(a.transform.rotation == b.transform.rotation);
    CHECK(a.transform.scale == b.transform.scale);
}

inline void check_material(const MaterialDesc& a, const MaterialDesc& b) {
    INFO("material " << a.name);
    CHECK(a.name == b.name);
    CHECK(a.base_color == b.base_color);
    CHECK(a.emission == b.emission);
    CHECK(a.two_sided_emission == b.two_sided_emission);
    CHECK(a.cosine_emission == b.cosine_emission);
    CHECK(a.edge_tint == b.edge_tint);
    CHECK(a.alpha == b.alpha);
    check_slot(a.base_color_texture, b.base_color_texture);
    CHECK(a.metallic == b.metallic);
    CHECK(a.roughness == b.roughness);
    check_slot(a.metallic_roughness_texture, b.metallic_roughness_texture);
    check_slot(a.normal_texture, b.normal_texture);
    check_slot(a.occlusion_texture, b.occlusion_texture);
    check_slot(a.emissive_texture, b.emissive_texture);
    CHECK(a.alpha_mode == b.alpha_mode);
    CHECK(a.alpha_cutoff == b.alpha_cutoff);
    CHECK(a.double_sided == b.double_sided);
    CHECK(a.unlit == b.unlit);
    CHECK(a.ior == b.ior);
    CHECK(a.specular == b.specular);
    CHECK(a.specular_color == b.specular_color);
    check_slot(a.specular_texture, b.specular_texture);
    check_slot(a.specular_color_texture, b.specular_color_texture);
    CHECK(a.transmission == b.transmission);
    check_slot(a.transmission_texture, b.transmission_texture);
    CHECK(a.thickness == b.thickness);
    check_slot(a.thickness_texture, b.thickness_texture);
    CHECK(a.attenuation_distance == b.attenuation_distance);
    CHECK(a.attenuation_color == b.attenuation_color);
    CHECK(a.interior_scattering == b.interior_scattering);
    CHECK(a.interior_g == b.interior_g);
    CHECK(a.clearcoat == b.clearcoat);
    check_slot(a.clearcoat_texture, b.clearcoat_texture);
    CHECK(a.clearcoat_roughness == b.clearcoat_roughness);
    check_slot(a.clearcoat_roughness_texture, b.clearcoat_roughness_texture);
    check_slot(a.clearcoat_normal_texture, b.clearcoat_normal_texture);
    CHECK(a.sheen_color == b.sheen_color);
    check_slot(a.sheen_color_texture, b.sheen_color_texture);
    CHECK(a.sheen_roughness == b.sheen_roughness);
    check_slot(a.sheen_roughness_texture, b.sheen_roughness_texture);
}

inline void check_scene(const SceneDesc& a, const SceneDesc& b, bool compare_image_names = true) {
    CHECK(a.name == b.name);
    REQUIRE(a.meshes.size() == b.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        const MeshDesc &x = a.meshes[i], &y = b.meshes[i];
        CHECK(x.name == y.name);
        CHECK(x.positions == y.positions);
        CHECK(x.normals == y.normals);
        CHECK(x.tangents == y.tangents);
        CHECK(x.uvs == y.uvs);
        CHECK(x.uvs1 == y.uvs1);
        CHECK(x.colors == y.colors);
        CHECK(x.indices == y.indices);
        CHECK(x.source.file == y.source.file);
        CHECK(x.source.scene == y.source.scene);
        CHECK(x.source.index == y.source.index);
    }
    REQUIRE(a.materials.size() == b.materials.size());
    for (size_t i = 0; i < a.materials.size(); ++i) check_material(a.materials[i], b.materials[i]);
    REQUIRE(a.objects.size() == b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
        const ObjectDesc &x = a.objects[i], &y = b.objects[i];
        CHECK(x.name == y.name);
        CHECK(x.shape == y.shape);
        CHECK(x.mesh == y.mesh);
        CHECK(x.material == y.material);
        CHECK(x.transform == y.transform);
        CHECK(x.visible == y.visible);
    }
    REQUIRE(a.cameras.size() == b.cameras.size());
    for (size_t i = 0; i < a.cameras.size(); ++i) {
        const CameraDesc &x = a.cameras[i], &y = b.cameras[i];
        CHECK(x.name == y.name);
        CHECK(x.position == y.position);
        CHECK(x.target == y.target);
        CHECK(x.up == y.up);
        CHECK(x.orthographic == y.orthographic);
        CHECK(x.ortho_height == y.ortho_height);
        CHECK(x.vfov_deg == y.vfov_deg);
        CHECK(x.aspect == y.aspect);
        CHECK(x.aperture_radius == y.aperture_radius);
        CHECK(x.fstop == y.fstop);
        CHECK(x.focus_distance == y.focus_distance);
    }
    REQUIRE(a.images.size() == b.images.size());
    for (size_t i = 0; i < a.images.size(); ++i) {
        const Image &x = a.images[i], &y = b.images[i];
        if (compare_image_names) CHECK(x.name == y.name);
        CHECK(x.width == y.width);
        CHECK(x.height == y.height);
        CHECK(x.channels == y.channels);
        CHECK(x.u8 == y.u8);
        CHECK(x.f32 == y.f32);
    }
    REQUIRE(a.textures.size() == b.textures.size());
    for (size_t i = 0; i < a.textures.size(); ++i) {
        const TextureDesc &x = a.textures[i], &y = b.textures[i];
        CHECK(x.name == y.name);
        CHECK(x.kind == y.kind);
        CHECK(x.image == y.image);
        CHECK(x.wrap_s == y.wrap_s);
        CHECK(x.wrap_t == y.wrap_t);
        CHECK(x.filter == y.filter);
        CHECK(x.checker_a == y.checker_a);
        CHECK(x.checker_b == y.checker_b);
        CHECK(x.checker_scale == y.checker_scale);
    }
    REQUIRE(a.lights.size() == b.lights.size());
    for (size_t i = 0; i < a.lights.size(); ++i) {
        const LightDesc &x = a.lights[i], &y = b.lights[i];
        CHECK(x.name == y.name);
        CHECK(x.kind == y.kind);
        CHECK(x.color == y.color);
        CHECK(x.intensity == y.intensity);
        CHECK(x.range == y.range);
        CHECK(x.inner_cone == y.inner_cone);
        CHECK(x.outer_cone == y.outer_cone);
        CHECK(x.transform == y.transform);
    }
    CHECK(a.background.color == b.background.color);
    CHECK(a.fog.enabled == b.fog.enabled);
    CHECK(a.fog.medium.sigma_a == b.fog.medium.sigma_a);
    CHECK(a.fog.medium.sigma_s == b.fog.medium.sigma_s);
    CHECK(a.fog.medium.g == b.fog.medium.g);
    CHECK(a.settings.spp == b.settings.spp);
    CHECK(a.settings.max_bounces == b.settings.max_bounces);
    CHECK(a.settings.roulette_depth == b.settings.roulette_depth);
    CHECK(a.settings.sampler == b.settings.sampler);
    CHECK(a.settings.width == b.settings.width);
    CHECK(a.settings.height == b.settings.height);
}

inline SceneDesc round_trip(const SceneDesc& s, const TempDir& dir, const std::string& name) {
    std::string path = dir.file(name);
    std::optional<std::string> err = save_native_scene(s, path);
    REQUIRE_FALSE(err);
    LoadResult r = load_native_scene(path);
    INFO(dump(r));
    REQUIRE(r.scene);
    CHECK_FALSE(find_diag(r, Severity::Warning, ""));
    return *r.scene;
}

/// Loads `text` written as `name` into `dir`.
inline LoadResult load_text(const TempDir& dir, const std::string& text,
                            const std::string& name = "scene.ptcr.json") {
    return load_native_scene(dir.write(name, text));
}

}  // namespace ptcr::native_test
