#pragma once
// A light BVH ("light tree") for choosing one of many bounded lights from a reference point
// (Conty Estevez & Kulla 2018; the importance bound follows pbrt-v4's LightBounds). Every node
// bounds its lights' positions (box), their total power and the directions they emit into (a
// cone of normals widened by the emission spread). Traversal descends from the root choosing a
// child with probability proportional to an upper bound of its contribution at the point.
// The reference normal is not used (points in media have none), so the pmf depends on the
// reference position only and light_pdf can recompute it: each light knows its leaf and each
// node its parent, so pmf() walks the same choices back to the root.
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/math.h"
#include "renderer/geometry/aabb.h"

namespace ptcr {

struct LightBounds {
    Aabb box;                      ///< positions of the emitting points
    Vec3 w{0.0f, 0.0f, 1.0f};      ///< axis of the normal cone
    float phi = 0.0f;              ///< power (selection weight); 0 = never chosen
    float cos_o = 1.0f;            ///< cos of the normal cone's half angle (-1 = all directions)
    float cos_e = 0.0f;            ///< cos of the emission spread around each normal
    bool two_sided = false;
};

/// The union of two bounds (cone union as in pbrt-v4's DirectionCone).
LightBounds merge(const LightBounds& a, const LightBounds& b);

struct LightChoice {
    uint32_t light;  ///< index into the array given to build()
    float pmf;
};

class LightTree {
public:
    /// Builds over `lights` (index = light id); lights with zero or non-finite power are left out.
    void build(const std::vector<LightBounds>& lights);
    bool empty() const { return nodes_.empty(); }
    size_t node_count() const { return nodes_.size(); }
    int depth() const { return depth_; }

    /// A light chosen from `p` with `u` in [0, 1); nothing when no light can reach `p`.
    std::optional<LightChoice> sample(float u, const Vec3& p) const;
    /// Probability with which sample() picks `light` from `p`.
    float pmf(uint32_t light, const Vec3& p) const;

private:
    /// A node's bounds in the form traversal reads: bounding-sphere centre and radius squared,
    /// the cone's sine precomputed, float throughout (a pmf needs no more, and sample() and
    /// pmf() evaluate the same function).
    struct Bound {
        Vec3 c{0.0f};
        float r2 = 0.0f;
        Vec3 w{0.0f, 0.0f, 1.0f};
        float phi = 0.0f;
        float cos_o = 1.0f, sin_o = 0.0f, cos_e = 0.0f;
        bool two_sided = false;
        float importance(const Vec3& p) const;
    };
    struct Node {
        LightBounds b;
        Bound q;              ///< b for traversal
        int32_t child = -1;   ///< first child (second = child + 1), -1 for a leaf
        int32_t parent = -1;
        uint32_t light = 0;   ///< leaf: the light
    };
    void build_rec(int32_t node, std::vector<uint32_t>& ids, size_t begin, size_t end, int depth,
                   const std::vector<LightBounds>& lights);

    std::vector<Node> nodes_;
    std::vector<int32_t> leaf_of_;  ///< per light: its leaf node, -1 when left out
    int depth_ = 0;
};

}  // namespace ptcr
