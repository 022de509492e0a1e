#pragma once
// Area lights: every triangle and sphere of the baked geometry whose material emits
// (Material::sampled_as_light), textured emission included: a textured light is chosen by its
// texture's average over it (so bright parts of an emissive texture get the light samples) and
// shines with the texture at the sampled point. Collected once per bake, before the distant and
// punctual lights (renderer/lights/scene_lighting.h) join the same list.
#include <array>
#include <cstdint>
#include <vector>

#include "renderer/geometry/scene_geometry.h"
#include "renderer/lights/lights.h"
#include "renderer/materials/material.h"
#include "renderer/materials/texture.h"

namespace ptcr {

struct AreaLights {
    std::vector<Light> lights;                       ///< triangles (instance order), then spheres
    std::vector<TriangleVerts> triangles;            ///< world space, by Light::index of triangle lights
    std::vector<std::vector<int32_t>> light_of_tri;  ///< per instance, per local triangle (empty: none)
    std::vector<int32_t> sphere_light;               ///< per sphere: its light, or -1
    /// Textured triangle lights: the UVs of their corners (set 0 for corners 0-2, set 1 for 3-5),
    /// by Light::uv.
    std::vector<std::array<Vec2, 6>> uvs;
};

/// The area lights of `geom` under `materials` (render-scene material indices). Lights of zero
/// area are left out. `reserve_extra`: room kept in `lights` for the lights appended later.
AreaLights collect_area_lights(const SceneGeometry& geom, const std::vector<Material>& materials,
                               const TextureStore& textures, size_t reserve_extra = 8);

/// The emission of material `mat` with its emissive texture at UVs `uv_sets` (its constant
/// emission when it has no texture).
Vec3 textured_emission(const Material& mat, const TextureStore& textures, const Vec2 uv_sets[2]);

}  // namespace ptcr
