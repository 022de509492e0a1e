#pragma once
// Procedural assets for the built-in scenes: meshes and normal maps we can ship without files.
#include <string>

#include "engine/scene_desc.h"

namespace ptcr {

enum class NormalPattern {
    Bumps,  ///< a tileable field of smooth bumps (carpet, sand)
    Waves,  ///< a tileable sum of travelling waves (water)
};

/// A tileable tangent-space normal map (RGB8, linear, +Z up) of a procedural height field.
/// `strength` scales the slopes.
Image make_normal_map_image(const std::string& name, NormalPattern pattern, int size, float strength);

/// A unit sphere displaced radially by smooth noise of relative `amplitude`: a "blob" with
/// 2 rings x segments triangles, smooth normals and UVs. Deterministic for a given `seed`.
MeshDesc make_blob_mesh(int rings, int segments, float amplitude, uint32_t seed);

/// A (p, q) torus knot tube: the curve winds p times around the axis and q times through the
/// hole of a torus of radius `big_r`; the tube has radius `tube_r`. 2 x segments x sides
/// triangles, smooth normals and UVs.
MeshDesc make_torus_knot_mesh(int p, int q, float big_r, float tube_r, int segments, int sides);

}  // namespace ptcr
