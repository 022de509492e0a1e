#pragma once
// The bottom level of the render scene's two-level BVH: one mesh's triangles, per-vertex
// shading attributes and wide BVH, in the mesh's own space, and the instances that place it.
//
// A MeshGeometry is immutable once built and shared (shared_ptr) by every instance of the
// mesh and by later bakes of the same document, so moving an object never rebuilds it.
// Instances carry their transform in float, both ways, with the error bounds of applying it
// (pbrt-v4's Transform of points with intervals): rays enter an instance with their origin
// moved forward past its rounding error, and hit points leave it with their error grown by the
// transform, so the error-bounded ray offsets of renderer/geometry/ray.h stay sound in world space.
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/geometry/aabb.h"
#include "renderer/geometry/bvh.h"
#include "renderer/geometry/wide_bvh.h"

namespace ptcr {

struct TriangleVerts {
    Vec3 p0, p1, p2;
};
static_assert(sizeof(TriangleVerts) == 3 * sizeof(Vec3));

/// A float affine transform (3x4, row-major) with the error bounds of applying it.
struct Affine3 {
    float m[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};

    static Affine3 from(const Mat4d& t);  ///< glm column-major 4x4, last row ignored
    Vec3 point(const Vec3& p) const {
        return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
                m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
                m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
    }
    Vec3 vector(const Vec3& v) const {
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    /// Error bound of point(p) when p itself is within `err` of the true point.
    Vec3 point_error(const Vec3& p, const Vec3& err) const;
};

/// What one piece of the flat (world-space) geometry was baked from: a quad, a box, or a mesh
/// object copied into world space (`mesh`, compared by identity; see CowList). If every key
/// matches, the flat geometry is reused.
struct FlatPieceKey {
    ShapeKind shape;
    Mat4d transform;
    int32_t material, object;
    std::shared_ptr<const MeshDesc> mesh;  ///< ShapeKind::Mesh only
    bool operator==(const FlatPieceKey&) const = default;
};

/// One mesh's geometry in its own space (or, for the flat part, in world space).
struct MeshGeometry {
    std::vector<TriangleVerts> tris;
    std::vector<uint32_t> vidx;  ///< 3 per triangle into the attribute arrays; empty: none
    std::vector<Vec3> normals;   ///< unit or zero (none)
    std::vector<Vec2> uvs, uvs1;
    std::vector<Vec4> tangents;  ///< xyz unit tangent, w sign; zero when unknown
    std::vector<Vec4> colors;
    /// Flat geometry only (otherwise empty): material and object per triangle.
    std::vector<int32_t> tri_material, tri_object;
    std::vector<FlatPieceKey> flat_key;  ///< what the flat geometry was built from
    WideBvh bvh;
    Aabb bounds;
    /// Object-space position of this geometry's own origin: a mesh whose vertices sit far from
    /// its origin compared with its size is stored relative to (about) its centre, exactly, so
    /// that its hits keep their precision (renderer/scene/render_origin.h); instances add this
    /// translation to their transform.
    Vec3d local_origin{0.0};
    size_t skipped = 0;   ///< triangles dropped for bad indices or non-finite positions
    bool has_normals = false;
    double build_seconds = 0.0;
    std::shared_ptr<const MeshDesc> source;  ///< the mesh it was built from (see CowList)

    uint32_t size() const { return static_cast<uint32_t>(tris.size()); }
    size_t bytes() const;
    /// Builds the BVH over `tris` (call after filling the arrays).
    void build_bvh();
};

/// The local_origin build_mesh_geometry gives `mesh` (renderer/geometry/rebase.h).
Vec3d local_origin_of(const MeshDesc& mesh);

/// Builds a mesh's geometry in object space. Triangles are wound to agree with the authored
/// normals; bad indices and non-finite positions are dropped and counted in `skipped`.
/// `previous`: the geometry of an earlier version of the same mesh. When the new mesh has the
/// same triangles (index buffer) and only its vertices moved, its BVH is refit instead of
/// rebuilt (`refit` reports which happened).
std::shared_ptr<MeshGeometry> build_mesh_geometry(std::shared_ptr<const MeshDesc> mesh,
                                                  const MeshGeometry* previous = nullptr, bool* refit = nullptr);

/// Appends `mesh` transformed by `m` to world-space geometry `g` (the flat part), with the
/// same conventions as build_mesh_geometry (mirror transforms keep the authored facing).
void append_world_mesh(MeshGeometry& g, const MeshDesc& mesh, const Mat4d& m, int32_t material, int32_t object);

/// One placement of a mesh geometry in the scene.
struct Instance {
    std::shared_ptr<const MeshGeometry> geom;
    Affine3 to_world, to_local;
    float normal[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  ///< inverse transpose, row-major
    bool identity = true;  ///< to_world is the identity: rays are not transformed
    bool flips = false;    ///< the transform mirrors (negative determinant)
    int32_t material = 0;  ///< render-scene material (flat geometry: per triangle instead)
    int32_t object = -1;
    uint32_t prim_base = 0;  ///< global primitive id of local triangle 0
    std::vector<int32_t> light_of_tri;  ///< per local triangle when any is a light, else empty
    Aabb world_bounds;

    /// Builds the transform part from an object's world-from-object matrix.
    void set_transform(const Mat4d& world_from_object);
    Vec3 normal_to_world(const Vec3& n) const;
    /// Local triangle `p` in world space.
    TriangleVerts world_triangle(uint32_t p) const {
        const TriangleVerts& t = geom->tris[p];
        if (identity) return t;
        return {to_world.point(t.p0), to_world.point(t.p1), to_world.point(t.p2)};
    }
};

}  // namespace ptcr
