#include "renderer/geometry/bvh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <thread>

#include "renderer/geometry/huge_pages.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ptcr {

namespace {

// Four floats with SSE2 where there is SSE2 (x86-64 always), plain arrays elsewhere. Lane 3 is
// ignored by the boxes below (it carries the primitive index in BuildPrim::lo).
#if defined(__SSE2__)
struct F4 {
    __m128 v;
    static F4 load(const float* p) { return {_mm_load_ps(p)}; }
    static F4 splat(float x) { return {_mm_set1_ps(x)}; }
    void store(float* p) const { _mm_store_ps(p, v); }
    friend F4 min(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
    friend F4 max(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
    friend F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
    friend F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
    friend F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
    F4 xyz() const { return {_mm_and_ps(v, _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)))}; }  // lane 3 = 0
    // Bin indices: each lane clamped to [0, top], then truncated (top is a whole number, so
    // this equals truncating first and clamping the integer).
    void bins(F4 top, int out[4]) const {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                         _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), top.v)));
    }
};
#else
struct F4 {
    float v[4];
    static F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
    static F4 splat(float x) { return {{x, x, x, x}}; }
    void store(float* p) const { for (int i = 0; i < 4; ++i) p[i] = v[i]; }
    template <class Op> static F4 map(F4 a, F4 b, Op op) { F4 r; for (int i = 0; i < 4; ++i) r.v[i] = op(a.v[i], b.v[i]); return r; }
    friend F4 min(F4 a, F4 b) { return map(a, b, [](float x, float y) { return x < y ? x : y; }); }
    friend F4 max(F4 a, F4 b) { return map(a, b, [](float x, float y) { return x > y ? x : y; }); }
    friend F4 operator+(F4 a, F4 b) { return map(a, b, [](float x, float y) { return x + y; }); }
    friend F4 operator-(F4 a, F4 b) { return map(a, b, [](float x, float y) { return x - y; }); }
    friend F4 operator*(F4 a, F4 b) { return map(a, b, [](float x, float y) { return x * y; }); }
    F4 xyz() const { return {{v[0], v[1], v[2], 0.0f}}; }
    void bins(F4 top, int out[4]) const {
        for (int i = 0; i < 4; ++i) out[i] = static_cast<int>(std::min(std::max(v[i], 0.0f), top.v[i]));
    }
};
#endif

struct alignas(16) BuildPrim {
    float lo[4];  ///< lo[3]: the primitive index (bit pattern)
    float hi[4];
    uint32_t index() const { return std::bit_cast<uint32_t>(lo[3]); }
    // 0.5 (lo + hi), as Aabb::center() computes it (the index lane cleared first: as a float it
    // is a denormal, which would make the arithmetic slow).
    F4 centroid() const { return (F4::load(lo).xyz() + F4::load(hi)) * F4::splat(0.5f); }
};
// The builder's working array (28 MB for the dragon): huge pages spare it a page fault per 4 KiB.
using PrimArray = std::vector<BuildPrim, HugePageAllocator<BuildPrim>>;

struct Box4 {
    F4 lo = F4::splat(kInfinity), hi = F4::splat(-kInfinity);
    void grow(F4 l, F4 h) { lo = min(lo, l); hi = max(hi, h); }
    void grow(F4 p) { grow(p, p); }
    void grow(const Box4& b) { grow(b.lo, b.hi); }
    Aabb aabb() const {
        alignas(16) float l[4], h[4];
        lo.store(l);
        hi.store(h);
        return {Vec3(l[0], l[1], l[2]), Vec3(h[0], h[1], h[2])};
    }
};

// Subtrees at least this large are built on their own thread while the parent's other child
// is built on the current one (two levels of this use both cores of a small machine; more
// levels keep larger machines busy). Every subtree writes its nodes into its own vector, and the
// parent splices them in depth-first order, so the tree is identical for any thread count.
constexpr uint32_t kParallelMinPrims = 16384;
constexpr int kMaxBins = 64;

// Bounds and centroid bounds of prims[begin, end).
void range_bounds(const PrimArray& prims, uint32_t begin, uint32_t end, Box4& box, Box4& cbox) {
    for (uint32_t i = begin; i < end; ++i) {
        box.grow(F4::load(prims[i].lo), F4::load(prims[i].hi));
        cbox.grow(prims[i].centroid());
    }
}

struct Builder {
    const BvhBuildOptions& opt;
    PrimArray& prims;
    std::vector<BvhNode>& nodes;
    int parallel_depth = 0;  // levels of the recursion that may still fork a thread
    int max_depth = 0;

    // Appends `sub` (a subtree whose interior links are relative to its own start) to `nodes`.
    static void splice(std::vector<BvhNode>& dst, const std::vector<BvhNode>& sub) {
        auto base = static_cast<uint32_t>(dst.size());
        for (BvhNode n : sub) {
            if (n.count == 0) n.offset += base;
            dst.push_back(n);
        }
    }

    // The binned SAH of one node: per axis, the bins' bounds and counts over the centroid bounds,
    // and the best split found by sweeping them. Only the nb bins in use are initialized (most
    // nodes are small: clearing all kMaxBins bins was a visible part of the build).
    struct Bin {
        F4 lo, hi;
        Box4 box() const { return {lo, hi}; }
    };
    struct Binning {
        int nb = 0;
        Bin box[3][kMaxBins];
        uint32_t count[3][kMaxBins];
        alignas(16) float scale3[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        int best_axis = -1, best_bin = -1;
        float best_cost = kInfinity;
    };

    float blocks(uint32_t n) const {
        const uint32_t block = static_cast<uint32_t>(std::max(1, opt.leaf_block));
        return static_cast<float>((n + block - 1) / block);
    }

    // Bins prims[begin, end) on every axis in one pass over the range.
    void bin_range(Binning& bn, uint32_t begin, uint32_t end, const Aabb& cbox, const Box4& cbox4) const {
        const int nb = bn.nb;
        for (int axis = 0; axis < 3; ++axis)
            for (int b = 0; b < nb; ++b) {
                bn.box[axis][b] = {F4::splat(kInfinity), F4::splat(-kInfinity)};
                bn.count[axis][b] = 0;
            }
        for (int axis = 0; axis < 3; ++axis) {
            float extent = cbox.hi[axis] - cbox.lo[axis];
            bn.scale3[axis] = extent > 0.0f ? static_cast<float>(nb) / extent : 0.0f;
        }
        const F4 clo = cbox4.lo, scale = F4::load(bn.scale3), top = F4::splat(static_cast<float>(nb - 1));
        for (uint32_t i = begin; i < end; ++i) {
            const BuildPrim& bp = prims[i];
            int b[4];
            ((bp.centroid() - clo) * scale).bins(top, b);
            const F4 lo = F4::load(bp.lo), hi = F4::load(bp.hi);
            for (int axis = 0; axis < 3; ++axis) {
                Bin& bb = bn.box[axis][b[axis]];
                bb.lo = min(bb.lo, lo);
                bb.hi = max(bb.hi, hi);
                ++bn.count[axis][b[axis]];
            }
        }
    }

    // The cheapest split between bins (surface area times blocks of primitives on each side).
    void sweep(Binning& bn, const Aabb& cbox) const {
        const int nb = bn.nb;
        float right_area[kMaxBins], right_count[kMaxBins];
        for (int axis = 0; axis < 3; ++axis) {
            if (!(cbox.hi[axis] > cbox.lo[axis])) continue;  // all centroids equal on this axis
            Box4 acc;
            uint32_t cnt = 0;
            for (int b = nb - 1; b > 0; --b) {
                acc.grow(bn.box[axis][b].box());
                cnt += bn.count[axis][b];
                right_area[b] = acc.aabb().area();
                right_count[b] = blocks(cnt);
            }
            acc = Box4{};
            cnt = 0;
            for (int b = 0; b < nb - 1; ++b) {
                acc.grow(bn.box[axis][b].box());
                cnt += bn.count[axis][b];
                if (cnt == 0 || right_count[b + 1] == 0) continue;
                float cost = acc.aabb().area() * blocks(cnt) + right_area[b + 1] * right_count[b + 1];
                if (cost < bn.best_cost) {
                    bn.best_cost = cost;
                    bn.best_axis = axis;
                    bn.best_bin = b;
                }
            }
        }
    }

    // Partitions prims[begin, end) by the best split, exactly as binned; the children's bounds
    // are their bins' union, their centroid bounds are gathered on the way. Returns the middle.
    uint32_t partition(const Binning& bn, uint32_t begin, uint32_t end, const Aabb& cbox, Box4& lbox, Box4& rbox,
                       Box4& lcbox, Box4& rcbox) {
        const int axis = bn.best_axis, best_bin = bn.best_bin;
        for (int b = 0; b < bn.nb; ++b) (b <= best_bin ? lbox : rbox).grow(bn.box[axis][b].box());
        const float lo_a = cbox.lo[axis], scale_a = bn.scale3[axis], top_a = static_cast<float>(bn.nb - 1);
        auto left = [&](const BuildPrim& p) {  // the binning on one axis: the same operations
            float f = (0.5f * (p.lo[axis] + p.hi[axis]) - lo_a) * scale_a;
            return static_cast<int>(std::min(std::max(f, 0.0f), top_a)) <= best_bin;
        };
        uint32_t i = begin, j = end;
        for (;;) {  // from both ends, swapping only misplaced pairs
            while (i < j && left(prims[i])) lcbox.grow(prims[i++].centroid());
            while (i < j && !left(prims[j - 1])) rcbox.grow(prims[--j].centroid());
            if (i >= j) break;
            std::swap(prims[i], prims[j - 1]);
            lcbox.grow(prims[i++].centroid());
            rcbox.grow(prims[--j].centroid());
        }
        return i;
    }

    // Builds the two children over [begin, mid) and [mid, end), on two threads near the root;
    // returns the second child's node index (the first follows its parent).
    uint32_t build_children(uint32_t begin, uint32_t mid, uint32_t end, int depth, const Box4& lbox,
                            const Box4& lcbox, const Box4& rbox, const Box4& rcbox) {
        if (!(parallel_depth > 0 && mid - begin >= kParallelMinPrims && end - mid >= kParallelMinPrims)) {
            build(begin, mid, depth + 1, lbox, lcbox);
            return build(mid, end, depth + 1, rbox, rcbox);
        }
        // The two halves touch disjoint ranges of `prims`; each builds into its own nodes.
        std::vector<BvhNode> left_nodes, right_nodes;
        left_nodes.reserve(2 * (mid - begin));
        right_nodes.reserve(2 * (end - mid));
        Builder left{opt, prims, left_nodes, parallel_depth - 1, 0};
        Builder right{opt, prims, right_nodes, parallel_depth - 1, 0};
        std::thread worker([&] { right.build(mid, end, depth + 1, rbox, rcbox); });
        left.build(begin, mid, depth + 1, lbox, lcbox);
        worker.join();
        splice(nodes, left_nodes);
        const auto second = static_cast<uint32_t>(nodes.size());
        splice(nodes, right_nodes);
        max_depth = std::max({max_depth, left.max_depth, right.max_depth});
        return second;
    }

    // Builds the subtree over prims[begin, end), whose bounds and centroid bounds the caller
    // computed (the parent's bins and partition give them without another pass over the
    // range), and returns its node index.
    uint32_t build(uint32_t begin, uint32_t end, int depth, const Box4& box4, const Box4& cbox4) {
        max_depth = std::max(max_depth, depth);
        auto node_index = static_cast<uint32_t>(nodes.size());
        nodes.push_back({});
        const Aabb box = box4.aabb(), cbox = cbox4.aabb();
        const uint32_t count = end - begin;
        auto make_leaf = [&]() {
            BvhNode& n = nodes[node_index];
            n.lo = box.lo; n.hi = box.hi;
            n.offset = begin;
            n.count = static_cast<uint16_t>(count);
            n.axis = 0;
            return node_index;
        };
        // Stack depth in traversal is bounded by 64: past depth 60 leaves are forced.
        if (count == 1 || depth >= 60) {
            if (count <= 0xffff) return make_leaf();
        }

        Binning bn;
        bn.nb = std::clamp(opt.bins, 2, kMaxBins);
        bin_range(bn, begin, end, cbox, cbox4);
        sweep(bn, cbox);

        float parent_area = box.area();
        float leaf_cost = blocks(count);
        float split_cost = opt.traversal_cost + (parent_area > 0 ? bn.best_cost / parent_area : kInfinity);
        uint32_t mid;
        int axis;
        Box4 lbox, rbox, lcbox, rcbox;
        if (bn.best_axis >= 0 && (split_cost < leaf_cost || count > static_cast<uint32_t>(opt.max_leaf_size))) {
            axis = bn.best_axis;
            mid = partition(bn, begin, end, cbox, lbox, rbox, lcbox, rcbox);
        } else if (count <= static_cast<uint32_t>(opt.max_leaf_size)) {
            return make_leaf();
        } else {
            // Coincident centroids: split the range in half.
            axis = cbox.longest_axis();
            mid = begin + count / 2;
        }
        if (mid == begin || mid == end) mid = begin + count / 2;
        if (lcbox.aabb().empty() || rcbox.aabb().empty()) {  // a split in half: bounds from the halves
            lbox = rbox = lcbox = rcbox = Box4{};
            range_bounds(prims, begin, mid, lbox, lcbox);
            range_bounds(prims, mid, end, rbox, rcbox);
        }
        const uint32_t second = build_children(begin, mid, end, depth, lbox, lcbox, rbox, rcbox);
        BvhNode& n = nodes[node_index];
        n.lo = box.lo; n.hi = box.hi;
        n.offset = second;
        n.count = 0;
        n.axis = static_cast<uint8_t>(axis);
        return node_index;
    }
};

}  // namespace

namespace bvh_detail {
// renderer/geometry/bvh_spatial.cpp: the SBVH builder; returns the depth.
int build_spatial(const std::vector<Aabb>& bounds, const BvhBuildOptions& opt, std::vector<BvhNode>& nodes,
                  std::vector<uint32_t>& order);
}  // namespace bvh_detail

void Bvh::build(const std::vector<Aabb>& bounds, const BvhBuildOptions& options) {
    nodes_.clear();
    prim_order_.clear();
    depth_ = 0;
    if (options.spatial_split_alpha > 0.0f) {
        depth_ = bvh_detail::build_spatial(bounds, options, nodes_, prim_order_);
        return;
    }
    PrimArray prims;
    prims.reserve(bounds.size());
    for (size_t i = 0; i < bounds.size(); ++i) {
        const Aabb& b = bounds[i];
        if (b.empty() || !is_finite(b.lo) || !is_finite(b.hi)) continue;
        BuildPrim p;
        for (int a = 0; a < 3; ++a) { p.lo[a] = b.lo[a]; p.hi[a] = b.hi[a]; }
        p.lo[3] = std::bit_cast<float>(static_cast<uint32_t>(i));
        p.hi[3] = 0.0f;
        prims.push_back(p);
    }
    if (prims.empty()) return;
    nodes_.reserve(2 * prims.size());
    // Fork while there are idle hardware threads: depth d keeps up to 2^d builders busy.
    int parallel_depth = 0;
    unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                           : std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = threads; t > 1; t = (t + 1) / 2) ++parallel_depth;
    Box4 box, cbox;
    range_bounds(prims, 0, static_cast<uint32_t>(prims.size()), box, cbox);
    Builder builder{options, prims, nodes_, parallel_depth, 0};
    builder.build(0, static_cast<uint32_t>(prims.size()), 0, box, cbox);
    depth_ = builder.max_depth;
    prim_order_.resize(prims.size());
    for (size_t i = 0; i < prims.size(); ++i) prim_order_[i] = prims[i].index();
}

Aabb Bvh::bounds() const {
    if (nodes_.empty()) return {};
    return {nodes_[0].lo, nodes_[0].hi};
}

}  // namespace ptcr
