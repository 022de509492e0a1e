#pragma once
// Area lights: every triangle and sphere of the baked geometry whose material emits a constant
// radiance (Material::sampled_as_light). Collected once per bake, before the distant and
// punctual lights (renderer/lights/scene_lighting.h) join the same list.
#include <cstdint>
#include <vector>

#include "renderer/geometry/scene_geometry.h"
#include "renderer/lights/lights.h"
#include "renderer/materials/material.h"

namespace ptcr {

struct AreaLights {
    std::vector<Light> lights;                       ///< triangles (instance order), then spheres
    std::vector<TriangleVerts> triangles;            ///< world space, by Light::index of triangle lights
    std::vector<std::vector<int32_t>> light_of_tri;  ///< per instance, per local triangle (empty: none)
    std::vector<int32_t> sphere_light;               ///< per sphere: its light, or -1
};

/// The area lights of `geom` under `materials` (render-scene material indices). Lights of zero
/// area are left out. `reserve_extra`: room kept in `lights` for the lights appended later.
AreaLights collect_area_lights(const SceneGeometry& geom, const std::vector<Material>& materials,
                               size_t reserve_extra = 8);

}  // namespace ptcr
