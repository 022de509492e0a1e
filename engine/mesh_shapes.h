#pragma once
// Procedural triangle meshes: the convenience shapes (quad, box) and test geometry.
#include <cstdint>

#include "engine/scene_desc.h"

namespace ptcr {

/// The square [-1,1]^2 in the XZ plane at y = 0, normal +Y, UVs in [0,1]^2.
MeshDesc make_quad_mesh();
/// The cube [-1,1]^3 with outward normals: 12 triangles, 24 vertices (flat faces).
MeshDesc make_box_mesh();
/// A closed UV sphere of radius `radius`, `rings` >= 2 and `segments` >= 3. Vertices are
/// shared, so the mesh is closed (watertight) even when `jitter` moves each vertex radially by
/// up to jitter * radius (deterministic, from `seed`).
MeshDesc make_sphere_mesh(float radius, int rings, int segments, float jitter = 0.0f,
                          uint32_t seed = 1);
/// A planar quad mesh through four corners given in order (two triangles, normal from winding
/// (b - a) x (c - a)).
MeshDesc make_quad_from_corners(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace ptcr
