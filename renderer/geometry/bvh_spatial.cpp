// The SBVH builder (Stich, Friedrich and Dietrich 2009) behind BvhBuildOptions::spatial_split_alpha:
// binned SAH object splits as in bvh.cpp, plus binned spatial splits where the object split's
// children overlap. A primitive that straddles a spatial split plane is referenced on both
// sides, each reference bounded by the part of the triangle on its side (the triangle clipped
// to the slab). References are kept in per-node vectors; the tree is written depth-first, so
// every subtree still covers a contiguous range of prim_order (the wide collapse relies on it).
#include <algorithm>
#include <cmath>

#include "renderer/geometry/bvh.h"

namespace ptcr::bvh_detail {

namespace {

struct Ref {
    Aabb box;
    uint32_t prim;
};

constexpr int kBins = 32;

// A box grown outwards by a few ulps: clipped vertices carry rounding error, and a reference
// box must contain its part of the primitive. It is intersected with the unclipped box after.
Aabb widen(Aabb b) {
    for (int a = 0; a < 3; ++a) {
        float m = std::max(std::fabs(b.lo[a]), std::fabs(b.hi[a]));
        float e = m * 4.0f * gamma_bound(1);
        b.lo[a] -= e;
        b.hi[a] += e;
    }
    return b;
}

Aabb intersect(const Aabb& a, const Aabb& b) { return {glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)}; }

// The SAH sweep over the bins of one axis: for each plane between bins b and b + 1 with
// references on both sides, fn(b, left box, left count, right box, right count). The counts go
// by left_cnt[b] on the left and right_cnt[b] on the right: the same array for an object split,
// entries and exits for a spatial split (a reference that straddles a plane is on both sides).
template <class Fn>
void sweep_bins(const Aabb* bins, const size_t* left_cnt, const size_t* right_cnt, Fn&& fn) {
    Aabb right[kBins];
    size_t rn[kBins];
    Aabb acc;
    size_t c = 0;
    for (int b = kBins - 1; b > 0; --b) { acc.grow(bins[b]); c += right_cnt[b]; right[b] = acc; rn[b] = c; }
    acc = Aabb{};
    c = 0;
    for (int b = 0; b < kBins - 1; ++b) {
        acc.grow(bins[b]);
        c += left_cnt[b];
        if (c == 0 || rn[b + 1] == 0) continue;
        fn(b, acc, c, right[b + 1], rn[b + 1]);
    }
}

struct SpatialBuilder {
    const BvhBuildOptions& opt;
    std::vector<BvhNode>& nodes;
    std::vector<uint32_t>& order;
    float min_overlap;  // alpha times the root area
    int max_depth = 0;

    float blocks(size_t n) const {
        const size_t b = static_cast<size_t>(std::max(1, opt.leaf_block));
        return static_cast<float>((n + b - 1) / b);
    }

    // The bounds of reference `r` within the slab [lo, hi] on `axis`.
    Aabb clip(const Ref& r, int axis, float lo, float hi) const {
        Aabb slab = r.box;
        slab.lo[axis] = std::max(slab.lo[axis], lo);
        slab.hi[axis] = std::min(slab.hi[axis], hi);
        if (!opt.tri_verts || r.prim >= opt.ntri || slab.empty()) return slab;
        // Sutherland-Hodgman against the two planes; the triangle's polygon has at most 5 corners.
        const Vec3* t = opt.tri_verts + 3 * size_t(r.prim);
        Vec3 poly[8] = {t[0], t[1], t[2]}, next[8];
        int n = 3;
        for (int side = 0; side < 2 && n > 0; ++side) {
            const float plane = side == 0 ? lo : hi;
            auto inside = [&](const Vec3& p) { return side == 0 ? p[axis] >= plane : p[axis] <= plane; };
            int m = 0;
            for (int i = 0; i < n; ++i) {
                const Vec3 &a = poly[i], &b = poly[(i + 1) % n];
                if (inside(a)) next[m++] = a;
                if (inside(a) != inside(b)) {
                    float u = (plane - a[axis]) / (b[axis] - a[axis]);
                    Vec3 p = a + u * (b - a);
                    p[axis] = plane;
                    next[m++] = p;
                }
            }
            n = m;
            std::copy(next, next + n, poly);
        }
        if (n == 0) return slab;  // rounding: fall back to the box, which is conservative
        Aabb c;
        for (int i = 0; i < n; ++i) c.grow(poly[i]);
        Aabb out = intersect(widen(c), slab);
        return out.empty() ? slab : out;
    }

    uint32_t make_leaf(uint32_t node, const Aabb& box, const std::vector<Ref>& refs) {
        BvhNode& n = nodes[node];
        n.lo = box.lo; n.hi = box.hi;
        n.offset = static_cast<uint32_t>(order.size());
        n.count = static_cast<uint16_t>(refs.size());
        n.axis = 0;
        for (const Ref& r : refs) order.push_back(r.prim);
        return node;
    }

    uint32_t build(std::vector<Ref>& refs, int depth) {
        max_depth = std::max(max_depth, depth);
        const auto node = static_cast<uint32_t>(nodes.size());
        nodes.push_back({});
        Aabb box, cbox;
        for (const Ref& r : refs) { box.grow(r.box); cbox.grow(r.box.center()); }
        const size_t count = refs.size();
        if ((count == 1 || depth >= 60) && count <= 0xffff) return make_leaf(node, box, refs);

        // Object split: binned SAH over the reference centroids.
        float best_cost = kInfinity, obj_cost = kInfinity;
        int obj_axis = -1, obj_bin = -1;
        Aabb obj_l, obj_r;
        for (int axis = 0; axis < 3; ++axis) {
            float ext = cbox.hi[axis] - cbox.lo[axis];
            if (!(ext > 0.0f)) continue;
            float scale = float(kBins) / ext;
            Aabb bins[kBins];
            size_t cnt[kBins] = {};
            for (const Ref& r : refs) {
                int b = std::clamp(static_cast<int>((r.box.center()[axis] - cbox.lo[axis]) * scale), 0, kBins - 1);
                bins[b].grow(r.box);
                ++cnt[b];
            }
            sweep_bins(bins, cnt, cnt, [&](int b, const Aabb& l, size_t nl, const Aabb& r, size_t nr) {
                float cost = l.area() * blocks(nl) + r.area() * blocks(nr);
                if (cost < obj_cost) { obj_cost = cost; obj_axis = axis; obj_bin = b; obj_l = l; obj_r = r; }
            });
        }
        best_cost = obj_cost;

        // Spatial split, where the object split's children overlap.
        int sp_axis = -1, sp_bin = -1;
        float sp_lo = 0.0f, sp_w = 0.0f;
        if (obj_axis < 0 || intersect(obj_l, obj_r).area() > min_overlap) {
            for (int axis = 0; axis < 3; ++axis) {
                float ext = box.hi[axis] - box.lo[axis];
                if (!(ext > 0.0f)) continue;
                const float w = ext / float(kBins);
                Aabb bins[kBins];
                size_t enter[kBins] = {}, exit[kBins] = {};
                for (const Ref& r : refs) {
                    int b0 = std::clamp(static_cast<int>((r.box.lo[axis] - box.lo[axis]) / w), 0, kBins - 1);
                    int b1 = std::clamp(static_cast<int>((r.box.hi[axis] - box.lo[axis]) / w), b0, kBins - 1);
                    ++enter[b0];
                    ++exit[b1];
                    for (int b = b0; b <= b1; ++b) {
                        float lo = b == 0 ? -kInfinity : box.lo[axis] + float(b) * w;
                        float hi = b == kBins - 1 ? kInfinity : box.lo[axis] + float(b + 1) * w;
                        bins[b].grow(b0 == b1 ? r.box : clip(r, axis, lo, hi));
                    }
                }
                sweep_bins(bins, enter, exit, [&](int b, const Aabb& l, size_t nl, const Aabb& r, size_t nr) {
                    float cost = l.area() * blocks(nl) + r.area() * blocks(nr);
                    if (cost < best_cost) { best_cost = cost; sp_axis = axis; sp_bin = b; sp_lo = box.lo[axis]; sp_w = w; }
                });
            }
        }

        const float area = box.area();
        const float split_cost = opt.traversal_cost + (area > 0.0f ? best_cost / area : kInfinity);
        const bool must_split = count > static_cast<size_t>(opt.max_leaf_size) || count > 0xffff;
        if (!(split_cost < blocks(count)) && !must_split) return make_leaf(node, box, refs);

        std::vector<Ref> left, right;
        int axis = 0;
        if (sp_axis >= 0) {  // spatial: straddling references go to both sides, clipped
            axis = sp_axis;
            const float plane = sp_lo + float(sp_bin + 1) * sp_w;
            for (const Ref& r : refs) {
                int b0 = std::clamp(static_cast<int>((r.box.lo[axis] - sp_lo) / sp_w), 0, kBins - 1);
                int b1 = std::clamp(static_cast<int>((r.box.hi[axis] - sp_lo) / sp_w), b0, kBins - 1);
                if (b1 <= sp_bin) left.push_back(r);
                else if (b0 > sp_bin) right.push_back(r);
                else {
                    Aabb l = clip(r, axis, -kInfinity, plane), rr = clip(r, axis, plane, kInfinity);
                    if (!l.empty()) left.push_back({l, r.prim});
                    if (!rr.empty()) right.push_back({rr, r.prim});
                }
            }
        } else if (obj_axis >= 0) {
            axis = obj_axis;
            const float scale = float(kBins) / (cbox.hi[axis] - cbox.lo[axis]);
            for (const Ref& r : refs) {
                int b = std::clamp(static_cast<int>((r.box.center()[axis] - cbox.lo[axis]) * scale), 0, kBins - 1);
                (b <= obj_bin ? left : right).push_back(r);
            }
        }
        if (left.empty() || right.empty()) {  // coincident centroids (or a degenerate split): halves
            left.assign(refs.begin(), refs.begin() + std::ptrdiff_t(count / 2));
            right.assign(refs.begin() + std::ptrdiff_t(count / 2), refs.end());
            axis = cbox.longest_axis();
        }
        std::vector<Ref>().swap(refs);  // the children own the references now
        build(left, depth + 1);
        const uint32_t second = build(right, depth + 1);
        BvhNode& n = nodes[node];
        n.lo = box.lo; n.hi = box.hi;
        n.offset = second;
        n.count = 0;
        n.axis = static_cast<uint8_t>(axis);
        return node;
    }
};

}  // namespace

int build_spatial(const std::vector<Aabb>& bounds, const BvhBuildOptions& opt, std::vector<BvhNode>& nodes,
                  std::vector<uint32_t>& order) {
    std::vector<Ref> refs;
    refs.reserve(bounds.size());
    Aabb root;
    for (size_t i = 0; i < bounds.size(); ++i) {
        const Aabb& b = bounds[i];
        if (b.empty() || !is_finite(b.lo) || !is_finite(b.hi)) continue;
        refs.push_back({b, static_cast<uint32_t>(i)});
        root.grow(b);
    }
    if (refs.empty()) return 0;
    SpatialBuilder sb{opt, nodes, order, opt.spatial_split_alpha * root.area()};
    sb.build(refs, 0);
    return sb.max_depth;
}

}  // namespace ptcr::bvh_detail
