#include "renderer/bvh.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace ptcr {

namespace {

struct BuildPrim {
    Aabb box;
    Vec3 centroid;
    uint32_t index;
};

// Subtrees at least this large are built on their own thread while the parent's other child
// is built on the current one (two levels of this use both cores of a small machine; more
// levels keep larger machines busy). Every subtree writes its nodes into its own vector, and the
// parent splices them in depth-first order, so the tree is identical for any thread count.
constexpr uint32_t kParallelMinPrims = 16384;
constexpr int kMaxBins = 64;

struct Builder {
    const BvhBuildOptions& opt;
    std::vector<BuildPrim>& prims;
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

    // Builds the subtree over prims[begin, end) and returns its node index.
    uint32_t build(uint32_t begin, uint32_t end, int depth) {
        max_depth = std::max(max_depth, depth);
        auto node_index = static_cast<uint32_t>(nodes.size());
        nodes.push_back({});
        Aabb box, cbox;
        for (uint32_t i = begin; i < end; ++i) {
            box.grow(prims[i].box);
            cbox.grow(prims[i].centroid);
        }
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

        // Binned SAH over the centroid bounds, on every axis (binned in one pass over the range).
        int best_axis = -1, best_bin = -1;
        float best_cost = kInfinity;
        const int nb = std::clamp(opt.bins, 2, kMaxBins);
        Aabb bin_box[3][kMaxBins];
        uint32_t bin_count[3][kMaxBins] = {};
        float right_area[kMaxBins], right_count[kMaxBins];
        Vec3 scale3(0.0f);
        for (int axis = 0; axis < 3; ++axis) {
            float extent = cbox.hi[axis] - cbox.lo[axis];
            scale3[axis] = extent > 0.0f ? static_cast<float>(nb) / extent : 0.0f;
        }
        for (uint32_t i = begin; i < end; ++i) {
            const BuildPrim& bp = prims[i];
            for (int axis = 0; axis < 3; ++axis) {
                int b = static_cast<int>((bp.centroid[axis] - cbox.lo[axis]) * scale3[axis]);
                b = std::clamp(b, 0, nb - 1);
                bin_box[axis][b].grow(bp.box);
                ++bin_count[axis][b];
            }
        }
        for (int axis = 0; axis < 3; ++axis) {
            if (!(cbox.hi[axis] > cbox.lo[axis])) continue;  // all centroids equal on this axis
            Aabb acc;
            uint32_t cnt = 0;
            for (int b = nb - 1; b > 0; --b) {
                acc.grow(bin_box[axis][b]);
                cnt += bin_count[axis][b];
                right_area[b] = acc.area();
                right_count[b] = static_cast<float>(cnt);
            }
            acc = Aabb{};
            cnt = 0;
            for (int b = 0; b < nb - 1; ++b) {
                acc.grow(bin_box[axis][b]);
                cnt += bin_count[axis][b];
                if (cnt == 0 || right_count[b + 1] == 0) continue;
                float cost = acc.area() * static_cast<float>(cnt) + right_area[b + 1] * right_count[b + 1];
                if (cost < best_cost) { best_cost = cost; best_axis = axis; best_bin = b; }
            }
        }

        float parent_area = box.area();
        float leaf_cost = static_cast<float>(count);
        float split_cost = opt.traversal_cost + (parent_area > 0 ? best_cost / parent_area : kInfinity);
        uint32_t mid;
        int axis;
        if (best_axis >= 0 && (split_cost < leaf_cost || count > static_cast<uint32_t>(opt.max_leaf_size))) {
            axis = best_axis;
            float lo = cbox.lo[axis];
            float scale = scale3[axis];  // the binning above, exactly
            auto it = std::partition(prims.begin() + begin, prims.begin() + end, [&](const BuildPrim& p) {
                int b = std::max(0, std::min(nb - 1, static_cast<int>((p.centroid[axis] - lo) * scale)));
                return b <= best_bin;
            });
            mid = static_cast<uint32_t>(it - prims.begin());
        } else if (count <= static_cast<uint32_t>(opt.max_leaf_size)) {
            return make_leaf();
        } else {
            // Coincident centroids: split the range in half.
            axis = cbox.longest_axis();
            mid = begin + count / 2;
        }
        if (mid == begin || mid == end) mid = begin + count / 2;
        uint32_t second;
        if (parallel_depth > 0 && mid - begin >= kParallelMinPrims && end - mid >= kParallelMinPrims) {
            // The two halves touch disjoint ranges of `prims`; each builds into its own nodes.
            std::vector<BvhNode> left_nodes, right_nodes;
            left_nodes.reserve(2 * (mid - begin));
            right_nodes.reserve(2 * (end - mid));
            Builder left{opt, prims, left_nodes, parallel_depth - 1, 0};
            Builder right{opt, prims, right_nodes, parallel_depth - 1, 0};
            std::thread worker([&] { right.build(mid, end, depth + 1); });
            left.build(begin, mid, depth + 1);
            worker.join();
            splice(nodes, left_nodes);
            second = static_cast<uint32_t>(nodes.size());
            splice(nodes, right_nodes);
            max_depth = std::max({max_depth, left.max_depth, right.max_depth});
        } else {
            build(begin, mid, depth + 1);
            second = build(mid, end, depth + 1);
        }
        BvhNode& n = nodes[node_index];
        n.lo = box.lo; n.hi = box.hi;
        n.offset = second;
        n.count = 0;
        n.axis = static_cast<uint8_t>(axis);
        return node_index;
    }
};

}  // namespace

void Bvh::build(const std::vector<Aabb>& bounds, const BvhBuildOptions& options) {
    nodes_.clear();
    prim_order_.clear();
    depth_ = 0;
    std::vector<BuildPrim> prims;
    prims.reserve(bounds.size());
    for (size_t i = 0; i < bounds.size(); ++i) {
        const Aabb& b = bounds[i];
        if (b.empty() || !is_finite(b.lo) || !is_finite(b.hi)) continue;
        prims.push_back({b, b.center(), static_cast<uint32_t>(i)});
    }
    if (prims.empty()) return;
    nodes_.reserve(2 * prims.size());
    // Fork while there are idle hardware threads: depth d keeps up to 2^d builders busy.
    int parallel_depth = 0;
    unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                           : std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = threads; t > 1; t = (t + 1) / 2) ++parallel_depth;
    Builder builder{options, prims, nodes_, parallel_depth, 0};
    builder.build(0, static_cast<uint32_t>(prims.size()), 0);
    depth_ = builder.max_depth;
    prim_order_.resize(prims.size());
    for (size_t i = 0; i < prims.size(); ++i) prim_order_[i] = prims[i].index;
}

Aabb Bvh::bounds() const {
    if (nodes_.empty()) return {};
    return {nodes_[0].lo, nodes_[0].hi};
}

}  // namespace ptcr
