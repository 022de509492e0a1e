#pragma once
// A binary BVH built with the binned surface area heuristic, flattened depth-first into
// 32-byte nodes. It knows only primitive bounds; callers supply the primitive test.
#include <cstdint>
#include <vector>

#include "renderer/geometry/aabb.h"
#include "renderer/geometry/ray.h"

namespace ptcr {

struct BvhNode {
    Vec3 lo;
    uint32_t offset;  ///< leaf: first index into prim_order; interior: index of the second child
    Vec3 hi;
    uint16_t count;  ///< number of primitives; 0 = interior node (first child follows it)
    uint8_t axis;    ///< interior: split axis, for front-to-back traversal
    uint8_t pad;
};
static_assert(sizeof(BvhNode) == 32);

struct BvhBuildOptions {
    int max_leaf_size = 8;
    int bins = 16;
    float traversal_cost = 1.0f;  ///< relative to one primitive test (one block, see leaf_block)
    /// Primitives tested at once (the wide BVH's packets hold 4): a leaf of n primitives costs
    /// ceil(n / leaf_block) tests in the SAH, so leaves fill whole packets. 1 = scalar tests.
    int leaf_block = 4;
    int threads = 0;  ///< builder threads; 0 = the hardware threads. The tree does not depend on it.
    /// Spatial splits (SBVH, Stich et al. 2009), a quality knob: 0 = off (the default). Else a node
    /// whose best object split leaves its children overlapping by more than this fraction of the
    /// root's surface area also tries splitting space; primitives that straddle the plane are
    /// then referenced on both sides (prim_order() may list a primitive more than once). About
    /// 1e-5 is the usual value. The spatial builder runs on one thread.
    float spatial_split_alpha = 0.0f;
    /// For spatial splits: three vertices per triangle for primitives 0..ntri-1, clipped exactly
    /// at split planes (other primitives, or without vertices, are clipped as boxes).
    const Vec3* tri_verts = nullptr;
    uint32_t ntri = 0;
};

class Bvh {
public:
    Bvh() = default;
    /// Builds over `bounds` (one per primitive). Empty or invalid bounds are never hit.
    void build(const std::vector<Aabb>& bounds, const BvhBuildOptions& options = {});

    const std::vector<BvhNode>& nodes() const { return nodes_; }
    const std::vector<uint32_t>& prim_order() const { return prim_order_; }
    Aabb bounds() const;
    bool empty() const { return nodes_.empty(); }
    int depth() const { return depth_; }

    /// Closest-hit traversal. `test(prim, t_max)` intersects primitive `prim` and returns the
    /// hit distance if it is less than t_max (and records the hit itself), else a value >= t_max.
    /// `visited`, when given, counts the nodes whose boxes were tested (debug cost view).
    template <class PrimTest>
    void traverse(const Ray& ray, float t_max, PrimTest&& test, uint32_t* visited = nullptr) const;

    /// Any-hit traversal: stops at the first primitive for which `test(prim, t_max)` is true.
    template <class PrimTest>
    bool traverse_any(const Ray& ray, float t_max, PrimTest&& test) const;

private:
    std::vector<BvhNode> nodes_;
    std::vector<uint32_t> prim_order_;
    int depth_ = 0;
};

// ---------------------------------------------------------------------------------------------
template <class PrimTest>
void Bvh::traverse(const Ray& ray, float t_max, PrimTest&& test, uint32_t* visited) const {
    if (nodes_.empty()) return;
    Vec3 inv_d = 1.0f / ray.d;
    const bool neg[3] = {inv_d.x < 0, inv_d.y < 0, inv_d.z < 0};
    uint32_t stack[64];
    int sp = 0;
    uint32_t current = 0;
    for (;;) {
        const BvhNode& n = nodes_[current];
        if (visited) ++*visited;
        float t_enter;
        if (intersect_aabb({n.lo, n.hi}, ray.o, inv_d, t_max, &t_enter)) {
            if (n.count > 0) {
                for (uint32_t i = 0; i < n.count; ++i) {
                    float t = test(prim_order_[n.offset + i], t_max);
                    if (t < t_max) t_max = t;
                }
                if (sp == 0) break;
                current = stack[--sp];
            } else if (neg[n.axis]) {
                stack[sp++] = current + 1;
                current = n.offset;
            } else {
                stack[sp++] = n.offset;
                current = current + 1;
            }
        } else {
            if (sp == 0) break;
            current = stack[--sp];
        }
    }
}

template <class PrimTest>
bool Bvh::traverse_any(const Ray& ray, float t_max, PrimTest&& test) const {
    if (nodes_.empty()) return false;
    Vec3 inv_d = 1.0f / ray.d;
    uint32_t stack[64];
    int sp = 0;
    uint32_t current = 0;
    for (;;) {
        const BvhNode& n = nodes_[current];
        float t_enter;
        if (intersect_aabb({n.lo, n.hi}, ray.o, inv_d, t_max, &t_enter)) {
            if (n.count > 0) {
                for (uint32_t i = 0; i < n.count; ++i)
                    if (test(prim_order_[n.offset + i], t_max)) return true;
                if (sp == 0) break;
                current = stack[--sp];
            } else {
                stack[sp++] = n.offset;
                current = current + 1;
            }
        } else {
            if (sp == 0) break;
            current = stack[--sp];
        }
    }
    return false;
}

}  // namespace ptcr
