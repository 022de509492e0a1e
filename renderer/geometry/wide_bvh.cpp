#include "renderer/geometry/wide_bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "renderer/geometry/wide_bvh_kernels.h"

namespace ptcr {

namespace wide_detail {

bool scalar_lane(const TriPacket& pk, unsigned l, const Ray& ray, float t_max, bool conservative,
                 float* t, float* b1, float* b2) {
    Vec3 p0(pk.v[0][l], pk.v[1][l], pk.v[2][l]);
    Vec3 p1(pk.v[3][l], pk.v[4][l], pk.v[5][l]);
    Vec3 p2(pk.v[6][l], pk.v[7][l], pk.v[8][l]);
    auto h = intersect_triangle(ray, t_max, p0, p1, p2, conservative);
    if (!h) return false;
    *t = h->t; *b1 = h->b1; *b2 = h->b2;
    return true;
}

}  // namespace wide_detail

namespace {

using namespace wide_detail;

constexpr uint32_t kPacketPrims = 4;  // subtrees of at most this many primitives become one packet
constexpr uint32_t kParallelMinPrims = 16384;  // smaller subtrees are collapsed on the calling thread

struct Range {
    uint32_t first, count;
};

// Subtree ranges of prim_order: the builder partitions depth-first, so every subtree is contiguous.
Range subtree_range(const std::vector<BvhNode>& nodes, uint32_t i, std::vector<Range>& out) {
    const BvhNode& n = nodes[i];
    Range r;
    if (n.count > 0) {
        r = {n.offset, n.count};
    } else {
        Range a = subtree_range(nodes, i + 1, out);
        Range b = subtree_range(nodes, n.offset, out);
        r = {std::min(a.first, b.first), a.count + b.count};
    }
    out[i] = r;
    return r;
}

template <int W>
struct Collapser {
    using Node = WideNodeT<W>;
    using Line = WideBvh::Line;
    static constexpr uint32_t kNodeLines = sizeof(Node) / sizeof(Line);
    static constexpr uint32_t kPacketLines = sizeof(TriPacket) / sizeof(Line);
    const Bvh& bin;
    const Vec3* verts;
    uint32_t ntri;
    const std::vector<Range>& ranges;
    Line* mem = nullptr;  // sized by count() beforehand, filled in place, depth first
    uint32_t cursor = 0;  // next free line

    bool is_leaf(uint32_t i) const {
        return bin.nodes()[i].count > 0 || ranges[i].count <= kPacketPrims;
    }

    Node& node_at(uint32_t line) { return *reinterpret_cast<Node*>(mem + line); }

    // Writes the packets of range `r` at the cursor; returns their first line.
    uint32_t make_packets(Range r) {
        const uint32_t first = cursor;
        const auto& order = bin.prim_order();
        for (uint32_t k = 0; k < r.count; k += 4) {
            TriPacket p{};
            for (uint32_t lane = 0; lane < 4; ++lane) {
                p.prim[lane] = kNoPrim;
                if (k + lane >= r.count) continue;
                uint32_t prim = order[r.first + k + lane];
                p.prim[lane] = prim;
                if (prim >= ntri) { p.other_mask |= 1u << lane; continue; }
                const Vec3* t = verts + 3 * size_t(prim);
                for (int v = 0; v < 3; ++v)
                    for (int a = 0; a < 3; ++a) p.v[3 * v + a][lane] = t[v][a];
                // The scalar test's degeneracy check, evaluated once here.
                Vec3 c = glm::cross(t[2] - t[0], t[1] - t[0]);
                if (glm::dot(c, c) != 0.0f) p.tri_mask[lane] = ~0u;
            }
            std::memcpy(mem + cursor, &p, sizeof p);
            cursor += kPacketLines;
        }
        return first;
    }

    static Node empty_node() {
        Node n;
        for (int a = 0; a < 3; ++a)
            for (int s = 0; s < W; ++s) { n.lo[a][s] = kInfinity; n.hi[a][s] = -kInfinity; }
        for (int s = 0; s < W; ++s) { n.child[s] = Node::kEmpty; n.packets[s] = 0; }
        return n;
    }

    // The children of the wide node made from the binary inner node `i`: its two children,
    // opened greedily (largest surface area first) until there are W.
    int select(uint32_t i, uint32_t kids[W]) const {
        int nk = 0;
        kids[nk++] = i + 1;
        kids[nk++] = bin.nodes()[i].offset;
        while (nk < W) {
            int best = -1;
            float best_area = -1.0f;
            for (int k = 0; k < nk; ++k) {
                if (is_leaf(kids[k])) continue;
                const BvhNode& b = bin.nodes()[kids[k]];
                float area = Aabb{b.lo, b.hi}.area();
                if (area > best_area) { best_area = area; best = k; }
            }
            if (best < 0) break;
            uint32_t open = kids[best];
            kids[best] = open + 1;
            kids[nk++] = bin.nodes()[open].offset;
        }
        return nk;
    }

    // Lines the collapse of the binary inner node `i` takes.
    size_t count(uint32_t i) const {
        size_t lines = kNodeLines;
        uint32_t kids[W];
        int nk = select(i, kids);
        for (int k = 0; k < nk; ++k) {
            if (is_leaf(kids[k])) lines += kPacketLines * ((ranges[kids[k]].count + 3) / 4);
            else lines += count(kids[k]);
        }
        return lines;
    }

    // The start of the wide node made from the binary inner node `i`, at the cursor: its child
    // slots (boxes; leaves with their packets, written right after the node) in `n`, its
    // children in `kids`. Returns the node's line; the caller fills the inner children and
    // stores `n` there.
    uint32_t begin_node(uint32_t i, uint32_t kids[W], int& nk, Node& n, uint32_t* leaf_packets) {
        nk = select(i, kids);
        const uint32_t at = cursor;
        cursor += kNodeLines;
        n = empty_node();
        // The leaf children's triangles lie anywhere in the vertex array: request them all
        // before gathering them into packets, so that their cache misses overlap.
        const auto& order = bin.prim_order();
        for (int k = 0; k < nk; ++k) {
            if (!is_leaf(kids[k])) continue;
            const Range r = ranges[kids[k]];
            for (uint32_t p = r.first; p < r.first + r.count; ++p) {
                if (order[p] >= ntri) continue;
                const char* v = reinterpret_cast<const char*>(verts + 3 * size_t(order[p]));
                __builtin_prefetch(v);
                __builtin_prefetch(v + 3 * sizeof(Vec3) - 1);
            }
        }
        for (int k = 0; k < nk; ++k) {
            const BvhNode& b = bin.nodes()[kids[k]];
            for (int a = 0; a < 3; ++a) {
                n.lo[a][k] = b.lo[a];
                n.hi[a][k] = b.hi[a];
            }
            if (is_leaf(kids[k])) {
                const uint32_t first = make_packets(ranges[kids[k]]);
                n.child[k] = Node::kLeafBit | first;
                n.packets[k] = (cursor - first) / kPacketLines;
            }
        }
        *leaf_packets = (cursor - at - kNodeLines) / kPacketLines;
        return at;
    }

    // Writes the wide node made from the binary inner node `i` at the cursor, then the packets
    // of its leaf children, then its inner children's subtrees. Returns the node's line and, in
    // *leaf_packets, how many packets follow it.
    uint32_t collapse(uint32_t i, uint32_t* leaf_packets) {
        uint32_t kids[W];
        int nk = 0;
        Node n;
        const uint32_t at = begin_node(i, kids, nk, n, leaf_packets);
        for (int k = 0; k < nk; ++k)
            if (!is_leaf(kids[k])) n.child[k] = collapse(kids[k], &n.packets[k]);
        node_at(at) = n;
        return at;
    }

    // As collapse, with up to `threads` threads: the inner children's subtrees go where the
    // sequential collapse would put them (their sizes are counted first), so the array is the
    // same for any thread count; groups of them are filled on their own threads.
    uint32_t collapse_parallel(uint32_t i, uint32_t* leaf_packets, int threads) {
        if (threads <= 1 || ranges[i].count < kParallelMinPrims) return collapse(i, leaf_packets);
        uint32_t kids[W];
        int nk = 0;
        Node n;
        const uint32_t at = begin_node(i, kids, nk, n, leaf_packets);
        uint32_t offset[W];
        size_t lines[W], total = 0;
        for (int k = 0; k < nk; ++k) {
            if (is_leaf(kids[k])) continue;
            offset[k] = cursor + uint32_t(total);
            lines[k] = count(kids[k]);
            total += lines[k];
        }
        fill_group(kids, 0, nk, offset, lines, n, threads);
        cursor += uint32_t(total);
        node_at(at) = n;
        return at;
    }

    // Fills the inner children in slots [from, to) of node `n` (subtree k at offset[k], lines[k]
    // long) with `threads` threads: a lone child gets them all (and splits its own children
    // again); several are split into two groups of about equal size, in slot order.
    void fill_group(const uint32_t* kids, int from, int to, const uint32_t* offset, const size_t* lines, Node& n,
                    int threads) {
        int inner = 0;
        size_t total = 0;
        for (int k = from; k < to; ++k)
            if (!is_leaf(kids[k])) { ++inner; total += lines[k]; }
        if (inner == 0) return;
        if (inner == 1 || threads <= 1) {
            for (int k = from; k < to; ++k) {
                if (is_leaf(kids[k])) continue;
                Collapser sub = *this;
                sub.cursor = offset[k];
                n.child[k] = sub.collapse_parallel(kids[k], &n.packets[k], inner == 1 ? threads : 1);
            }
            return;
        }
        size_t half = 0;
        int split = to;
        for (int k = from; k < to; ++k) {
            if (is_leaf(kids[k])) continue;
            if (half > 0 && 2 * (half + lines[k]) > total + lines[k]) { split = k; break; }
            half += lines[k];
        }
        const int t_second = threads / 2, t_first = threads - t_second;
        std::thread worker([&] { fill_group(kids, split, to, offset, lines, n, t_second); });
        fill_group(kids, from, split, offset, lines, n, t_first);
        worker.join();
    }

    // Sizes `out` exactly (a counting pass) and fills it in place.
    template <class Vec>
    void run(Vec& out, int threads) {
        const size_t lines = is_leaf(0) ? kNodeLines + kPacketLines * ((ranges[0].count + 3) / 4) : count(0);
        // Line indices are 31 bits (the top bit marks a leaf): 128 GiB of tree.
        if (lines >= size_t(Node::kLeafBit)) throw std::length_error("WideBvh: tree larger than 2^31 cache lines");
        out.resize(lines);  // left uninitialized: every line is written below
        mem = out.data();
        cursor = 0;
        if (is_leaf(0)) {
            Node n = empty_node();
            cursor = kNodeLines;
            const BvhNode& b = bin.nodes()[0];
            for (int a = 0; a < 3; ++a) { n.lo[a][0] = b.lo[a]; n.hi[a][0] = b.hi[a]; }
            const uint32_t first = make_packets(ranges[0]);
            n.child[0] = Node::kLeafBit | first;
            n.packets[0] = (cursor - first) / kPacketLines;
            node_at(0) = n;
        } else {
            uint32_t leaf_packets = 0;
            collapse_parallel(0, &leaf_packets, threads);
        }
    }
};

template <int W>
struct TreeWalk {
    using Node = WideNodeT<W>;
    const WideBvh::Line* mem;
    const Node& node(uint32_t line) const { return *reinterpret_cast<const Node*>(mem + line); }
    const TriPacket* packets(uint32_t child) const {
        return reinterpret_cast<const TriPacket*>(mem + (child & ~Node::kLeafBit));
    }
    static Aabb box(const Node& n, int k) {
        return Aabb{Vec3(n.lo[0][k], n.lo[1][k], n.lo[2][k]), Vec3(n.hi[0][k], n.hi[1][k], n.hi[2][k])};
    }
    // Nodes, packets, lanes used and the SAH sum (child areas relative to `ra`) under `line`.
    void stats(uint32_t line, double ra, WideBvhStats& s, double& cost) const {
        const Node& n = node(line);
        ++s.nodes;
        for (int k = 0; k < W; ++k) {
            const uint32_t c = n.child[k];
            if (c == Node::kEmpty) continue;
            const double a = double(box(n, k).area()) / ra;
            if (c & Node::kLeafBit) {
                cost += a * double(n.packets[k]);
                s.packets += n.packets[k];
                const TriPacket* p = packets(c);
                for (uint32_t q = 0; q < n.packets[k]; ++q)
                    for (int l = 0; l < 4; ++l) s.lanes_used += p[q].prim[l] != kNoPrim ? 1 : 0;
            } else {
                cost += a;
                stats(c, ra, s, cost);
            }
        }
    }
};

template <int W>
void stats_of(const WideBvh::Line* mem, WideBvhStats& s) {
    using Node = WideNodeT<W>;
    TreeWalk<W> walk{mem};
    const Node& root_node = walk.node(0);
    Aabb root;
    for (int k = 0; k < W; ++k)
        if (root_node.child[k] != Node::kEmpty) root.grow(TreeWalk<W>::box(root_node, k));
    const double ra = root.area() > 0.0f ? double(root.area()) : 1.0;
    double cost = 1.0;  // the root node
    walk.stats(0, ra, s, cost);
    s.sah_cost = cost;
    s.bytes = s.nodes * sizeof(Node) + s.packets * sizeof(TriPacket);
}

// ---- the traversal entry points, one per kernel: each inlines the traversal loop -------------
using Line = WideBvh::Line;
template <int W, bool kAny>
bool trav_scalar(const Line* m, const Ray& ray, float t_max, WideHit* hit, const OtherPrimTest& other) {
    return traverse<ScalarKernel<W>, kAny>(m, ray, t_max, hit, other);
}
template <int W>
uint32_t cost_scalar(const Line* m, const Ray& ray, float t_max, const OtherPrimTest& other) {
    uint32_t cost = 0;
    traverse<ScalarKernel<W>, false, true>(m, ray, t_max, nullptr, other, &cost);
    return cost;
}

#if PTCR_WIDE_SSE2
template <bool kAny>
bool trav_sse(const Line* m, const Ray& ray, float t_max, WideHit* hit, const OtherPrimTest& other) {
    return traverse<SseKernel, kAny>(m, ray, t_max, hit, other);
}
uint32_t cost_sse(const Line* m, const Ray& ray, float t_max, const OtherPrimTest& other) {
    uint32_t cost = 0;
    traverse<SseKernel, false, true>(m, ray, t_max, nullptr, other, &cost);
    return cost;
}
#endif

#if PTCR_WIDE_AVX2
// `flatten`: the AVX2 box kernel (target avx2) can only be inlined into a function that has
// the target too, so the whole loop is inlined here.
template <bool kAny>
__attribute__((target("avx2"), flatten)) bool trav_avx2(const Line* m, const Ray& ray, float t_max, WideHit* hit,
                                                        const OtherPrimTest& other) {
    return traverse<Avx2Kernel, kAny>(m, ray, t_max, hit, other);
}
__attribute__((target("avx2"), flatten)) uint32_t cost_avx2(const Line* m, const Ray& ray, float t_max,
                                                            const OtherPrimTest& other) {
    uint32_t cost = 0;
    traverse<Avx2Kernel, false, true>(m, ray, t_max, nullptr, other, &cost);
    return cost;
}
#endif

}  // namespace

bool WideBvh::cpu_has_avx2() {
#if PTCR_WIDE_AVX2
    static const bool has = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") != 0;
    }();
    return has;
#else
    return false;
#endif
}

bool WideBvh::has_simd() { return PTCR_WIDE_SSE2 != 0; }

const char* WideBvh::isa() const {
    if (width_ == 8) return "AVX2";
    return has_simd() ? "SSE2" : "scalar";
}

void WideBvh::build(const Bvh& binary, const Vec3* tri_verts, uint32_t ntri, WideWidth width, int threads) {
    mem_.clear();
    ntri_ = ntri;
    width_ = 0;
    if (binary.empty()) return;
    std::vector<Range> ranges(binary.nodes().size());
    subtree_range(binary.nodes(), 0, ranges);
    const bool eight = width != WideWidth::Four && cpu_has_avx2();
    threads = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
    if (eight) {
        Collapser<8>{binary, tri_verts, ntri, ranges}.run(mem_, threads);
        width_ = 8;
    } else {
        Collapser<4>{binary, tri_verts, ntri, ranges}.run(mem_, threads);
        width_ = 4;
    }
}

void WideBvh::build(const std::vector<Aabb>& bounds, const Vec3* tri_verts, uint32_t ntri,
                    const BuildOptions& options) {
    Bvh binary;
    BvhBuildOptions bo = options.binary;
    if (!bo.tri_verts) { bo.tri_verts = tri_verts; bo.ntri = ntri; }  // for spatial splits
    binary.build(bounds, bo);
    build(binary, tri_verts, ntri, options.width, bo.threads);
}

namespace {
// Refits the node at `line` of a width-W tree and returns the union of its child boxes.
template <int W>
Aabb refit_node(WideBvh::Line* mem, uint32_t line, const Vec3* verts, uint32_t ntri) {
    using Node = WideNodeT<W>;
    Node& n = *reinterpret_cast<Node*>(mem + line);
    Aabb total;
    for (int c = 0; c < W; ++c) {
        const uint32_t ch = n.child[c];
        if (ch == Node::kEmpty) continue;
        Aabb b;
        if (ch & Node::kLeafBit) {
            bool other = false;
            TriPacket* packets = reinterpret_cast<TriPacket*>(mem + (ch & ~Node::kLeafBit));
            for (uint32_t k = 0; k < n.packets[c]; ++k) {
                TriPacket& pk = packets[k];
                for (int lane = 0; lane < 4; ++lane) {
                    const uint32_t prim = pk.prim[lane];
                    if (prim == kNoPrim) continue;
                    if (prim >= ntri) { other = true; continue; }
                    const Vec3* t = verts + 3 * size_t(prim);
                    for (int v = 0; v < 3; ++v) {
                        for (int a = 0; a < 3; ++a) pk.v[3 * v + a][lane] = t[v][a];
                        b.grow(t[v]);
                    }
                    const Vec3 cr = glm::cross(t[2] - t[0], t[1] - t[0]);
                    pk.tri_mask[lane] = glm::dot(cr, cr) != 0.0f ? ~0u : 0u;
                }
            }
            // Other primitives do not move: keep the part of the old box they needed.
            if (other) b.grow(Aabb{Vec3(n.lo[0][c], n.lo[1][c], n.lo[2][c]), Vec3(n.hi[0][c], n.hi[1][c], n.hi[2][c])});
        } else {
            b = refit_node<W>(mem, ch, verts, ntri);
        }
        for (int a = 0; a < 3; ++a) {
            n.lo[a][c] = b.lo[a];
            n.hi[a][c] = b.hi[a];
        }
        total.grow(b);
    }
    return total;
}
}  // namespace

void WideBvh::refit(const Vec3* tri_verts) {
    if (mem_.empty()) return;
    if (width_ == 8) refit_node<8>(mem_.data(), 0, tri_verts, ntri_);
    else if (width_ == 4) refit_node<4>(mem_.data(), 0, tri_verts, ntri_);
}

WideBvhStats WideBvh::stats() const {
    WideBvhStats s;
    s.width = width_;
    if (mem_.empty()) return s;
    if (width_ == 8) stats_of<8>(mem_.data(), s);
    else stats_of<4>(mem_.data(), s);
    return s;
}

bool WideBvh::intersect(const Ray& ray, float t_max, WideHit* hit, OtherPrimTest other, bool scalar) const {
    const Line* m = mem_.data();
    if (width_ == 8) {
#if PTCR_WIDE_AVX2
        if (!scalar) return trav_avx2<false>(m, ray, t_max, hit, other);
#endif
        return trav_scalar<8, false>(m, ray, t_max, hit, other);
    }
    if (width_ == 0) return false;
#if PTCR_WIDE_SSE2
    if (!scalar) return trav_sse<false>(m, ray, t_max, hit, other);
#endif
    return trav_scalar<4, false>(m, ray, t_max, hit, other);
}

bool WideBvh::occluded(const Ray& ray, float t_max, OtherPrimTest other, bool scalar) const {
    const Line* m = mem_.data();
    if (width_ == 8) {
#if PTCR_WIDE_AVX2
        if (!scalar) return trav_avx2<true>(m, ray, t_max, nullptr, other);
#endif
        return trav_scalar<8, true>(m, ray, t_max, nullptr, other);
    }
    if (width_ == 0) return false;
#if PTCR_WIDE_SSE2
    if (!scalar) return trav_sse<true>(m, ray, t_max, nullptr, other);
#endif
    return trav_scalar<4, true>(m, ray, t_max, nullptr, other);
}

uint32_t WideBvh::traversal_cost(const Ray& ray, float t_max, OtherPrimTest other) const {
    const Line* m = mem_.data();
    if (width_ == 8) {
#if PTCR_WIDE_AVX2
        return cost_avx2(m, ray, t_max, other);
#else
        return cost_scalar<8>(m, ray, t_max, other);
#endif
    }
    if (width_ == 0) return 0;
#if PTCR_WIDE_SSE2
    return cost_sse(m, ray, t_max, other);
#else
    return cost_scalar<4>(m, ray, t_max, other);
#endif
}

}  // namespace ptcr
