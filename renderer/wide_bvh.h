#pragma once
// A 4-wide BVH collapsed from the binary SAH tree (renderer/bvh.h). Nodes hold their four
// child boxes as structure-of-arrays, tested at once with SSE2 (the x86-64 baseline, so no
// -march flag is needed); leaves are packets of four triangles in a precomputed SoA layout,
// tested with a vectorized copy of the watertight test of renderer/triangle.cpp that returns
// the same t and barycentrics bit for bit. Spheres share the tree: their lanes go to a callback.
// A scalar path does the same traversal one child and one lane at a time; it is what runs
// without SSE2 and is selected explicitly by tests and benchmarks.
#include <cstdint>
#include <vector>

#include "renderer/bvh.h"
#include "renderer/ray.h"

namespace ptcr {

struct alignas(16) WideNode {
    float lo[3][4];         ///< child boxes, per axis then per child
    float hi[3][4];
    uint32_t child[4];      ///< inner: node index; leaf: kLeafBit | first packet; kEmpty
    uint32_t packets[4];    ///< leaf: number of packets
    static constexpr uint32_t kLeafBit = 0x80000000u;
    static constexpr uint32_t kEmpty = 0xffffffffu;
};
static_assert(sizeof(WideNode) == 128);

struct alignas(16) TriPacket {
    float v[9][4];          ///< p0.xyz, p1.xyz, p2.xyz of each lane
    uint32_t prim[4];       ///< primitive per lane; kNoPrim = empty lane
    uint32_t tri_mask[4];   ///< ~0u: a non-degenerate triangle (else degenerate, sphere or empty)
    uint32_t other_mask;    ///< bit i: lane i holds a non-triangle primitive (sphere)
    uint32_t pad[3];
};
static_assert(sizeof(TriPacket) == 192);

struct WideHit {
    float t = kInfinity;
    uint32_t prim = kNoPrim;
    float b1 = 0.0f, b2 = 0.0f;  ///< triangles: barycentrics of p1 and p2
};

/// Intersection of a non-triangle primitive (a sphere): returns its t if less than t_max and
/// records whatever else the caller needs in `ctx`, else a value >= t_max.
struct OtherPrimTest {
    float (*fn)(void* ctx, uint32_t prim, const Ray& ray, float t_max) = nullptr;
    void* ctx = nullptr;
};

struct WideBvhStats {
    size_t nodes = 0, packets = 0, lanes_used = 0;
    double sah_cost = 0.0;  ///< node test = 1, packet test = 1, relative to the root area
    size_t bytes = 0;
};

class WideBvh {
public:
    /// Collapses `binary` (built over triangles 0..ntri-1, then other primitives) into the wide
    /// tree. `tri_verts` holds three vertices per triangle.
    void build(const Bvh& binary, const Vec3* tri_verts, uint32_t ntri);

    /// Closest hit over t in (0, t_max); `scalar` forces the scalar path.
    bool intersect(const Ray& ray, float t_max, WideHit* hit, OtherPrimTest other = {},
                   bool scalar = false) const;
    /// True if anything is hit over t in (0, t_max).
    bool occluded(const Ray& ray, float t_max, OtherPrimTest other = {}, bool scalar = false) const;

    bool empty() const { return nodes_.empty(); }
    WideBvhStats stats() const;
    /// True when this build traverses with SSE2 (else only the scalar path exists).
    static bool has_simd();

private:
    std::vector<WideNode> nodes_;
    std::vector<TriPacket> packets_;
    uint32_t ntri_ = 0;
};

}  // namespace ptcr
