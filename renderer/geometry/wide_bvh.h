#pragma once
// A 4- or 8-wide BVH collapsed from the binary SAH tree (renderer/geometry/bvh.h). Nodes hold their child
// boxes as structure-of-arrays, tested at once: 4-wide nodes with SSE2 (the x86-64 baseline),
// 8-wide nodes with AVX2, chosen at run time where the CPU has it (no -march flag is needed).
// Leaves are packets of four triangles in a precomputed SoA layout, tested with a vectorized
// copy of the watertight test of renderer/geometry/triangle.cpp that returns the same t and
// barycentrics bit for bit. Spheres share the tree: their lanes go to a callback.
// A scalar path does the same traversal one child and one lane at a time; it is what runs
// without SIMD and is selected explicitly by tests and benchmarks.
//
// Memory layout: nodes and packets share one array of cache lines, depth first, each node
// followed by the packets of its leaf children. A node's leaves are thus next to it in memory
// (one DRAM page, lines the hardware prefetcher fetches along), and descending into a node
// prefetches the node and its leaves at once: the leaf test no longer waits for a second miss.
#include <cstdint>
#include <vector>

#include "renderer/geometry/bvh.h"
#include "renderer/geometry/huge_pages.h"
#include "renderer/geometry/ray.h"

namespace ptcr {

/// W child boxes per axis (SoA), then the children. 128 bytes for W = 4, 256 for W = 8.
/// Children are line indices into the tree's array of 64-byte lines.
template <int W>
struct alignas(64) WideNodeT {
    float lo[3][W];         ///< child boxes, per axis then per child
    float hi[3][W];
    uint32_t child[W];      ///< inner: line of the node; leaf: kLeafBit | line of the first packet; kEmpty
    uint32_t packets[W];    ///< leaf: number of packets; inner: packets stored right after that node
    static constexpr uint32_t kLeafBit = 0x80000000u;
    static constexpr uint32_t kEmpty = 0xffffffffu;
};
using WideNode = WideNodeT<4>;
using WideNode8 = WideNodeT<8>;
static_assert(sizeof(WideNode) == 128);
static_assert(sizeof(WideNode8) == 256);

struct alignas(64) TriPacket {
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
    int width = 0;          ///< children per node (4 or 8)
};

/// Node width of the wide tree. Auto: 8 (AVX2 traversal) where the CPU has AVX2, else 4 (SSE2).
/// Eight on a CPU without AVX2 builds the 4-wide tree.
enum class WideWidth : uint8_t { Auto, Four, Eight };

struct WideBvhBuildOptions {
    BvhBuildOptions binary;  ///< the binary SAH build that is collapsed
    WideWidth width = WideWidth::Auto;
};

class WideBvh {
public:
    using BuildOptions = WideBvhBuildOptions;

    /// Collapses `binary` (built over triangles 0..ntri-1, then other primitives) into the wide
    /// tree. `tri_verts` holds three vertices per triangle. `threads`: 0 = the hardware threads;
    /// the tree does not depend on it.
    void build(const Bvh& binary, const Vec3* tri_verts, uint32_t ntri, WideWidth width = WideWidth::Auto,
               int threads = 0);
    /// Builds the binary tree over `bounds` (triangles first, then other primitives), collapses
    /// it and drops it: the caller keeps only the wide tree.
    void build(const std::vector<Aabb>& bounds, const Vec3* tri_verts, uint32_t ntri,
               const BuildOptions& options = {});

    /// Closest hit over t in (0, t_max); `scalar` forces the scalar path.
    bool intersect(const Ray& ray, float t_max, WideHit* hit, OtherPrimTest other = {},
                   bool scalar = false) const;
    /// True if anything is hit over t in (0, t_max).
    bool occluded(const Ray& ray, float t_max, OtherPrimTest other = {}, bool scalar = false) const;
    /// Work of the closest-hit query intersect(ray, t_max): wide nodes visited plus primitives
    /// tested (the BVH heat-map debug view).
    uint32_t traversal_cost(const Ray& ray, float t_max, OtherPrimTest other = {}) const;

    /// Refit after the triangles moved (same triangles, same count, other primitives unchanged):
    /// packets take the new vertices and every child box is recomputed bottom-up. The tree
    /// keeps its topology, so its quality drops with large deformations; hits stay exact.
    void refit(const Vec3* tri_verts);

    bool empty() const { return width_ == 0; }
    int width() const { return width_; }
    /// The SIMD instruction set the non-scalar path of this tree uses: "AVX2", "SSE2" or "scalar".
    const char* isa() const;
    WideBvhStats stats() const;
    /// True when this build traverses with SIMD (else only the scalar path exists).
    static bool has_simd();
    /// True when the CPU runs the AVX2 path (8-wide nodes).
    static bool cpu_has_avx2();

    /// One 64-byte cache line of the tree's storage.
    struct alignas(64) Line {
        unsigned char bytes[64];
    };
    /// The tree's storage, nodes and packets (tests compare builds byte for byte).
    const Line* storage() const { return mem_.data(); }
    size_t storage_lines() const { return mem_.size(); }

private:
    /// Huge pages where the OS gives them; lines left uninitialized on resize (the builder
    /// writes every line).
    std::vector<Line, HugePageAllocator<Line>> mem_;  ///< nodes and packets; the root node at line 0
    uint32_t ntri_ = 0;
    int width_ = 0;  ///< 0: empty
};

}  // namespace ptcr
