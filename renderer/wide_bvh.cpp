#include "renderer/wide_bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "renderer/triangle.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define PTCR_WIDE_SSE2 1
#else
#define PTCR_WIDE_SSE2 0
#endif

namespace ptcr {

namespace {

constexpr uint32_t kPacketPrims = 4;  // subtrees of at most this many primitives become one packet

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

struct Collapser {
    const Bvh& bin;
    const Vec3* verts;
    uint32_t ntri;
    std::vector<Range> ranges;
    WideNode* nodes = nullptr;      // sized by count() beforehand, filled in place
    TriPacket* packets = nullptr;
    uint32_t n_nodes = 0, n_packets = 0;

    bool is_leaf(uint32_t i) const {
        return bin.nodes()[i].count > 0 || ranges[i].count <= kPacketPrims;
    }

    uint32_t make_packets(Range r) {
        uint32_t first = n_packets;
        const auto& order = bin.prim_order();
        for (uint32_t k = 0; k < r.count; k += 4) {
            TriPacket p{};
            for (uint32_t lane = 0; lane < 4; ++lane) {
                p.prim[lane] = kNoPrim;
                for (int c = 0; c < 9; ++c) p.v[c][lane] = 0.0f;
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
            packets[n_packets++] = p;
        }
        return first;
    }

    void set_child(uint32_t node, int slot, uint32_t bin_index) {
        const BvhNode& b = bin.nodes()[bin_index];
        for (int a = 0; a < 3; ++a) {
            nodes[node].lo[a][slot] = b.lo[a];
            nodes[node].hi[a][slot] = b.hi[a];
        }
        if (is_leaf(bin_index)) {
            uint32_t first = make_packets(ranges[bin_index]);
            nodes[node].child[slot] = WideNode::kLeafBit | first;
            nodes[node].packets[slot] = n_packets - first;
        }
    }

    static WideNode empty_node() {
        WideNode n;
        for (int a = 0; a < 3; ++a)
            for (int s = 0; s < 4; ++s) { n.lo[a][s] = kInfinity; n.hi[a][s] = -kInfinity; }
        for (int s = 0; s < 4; ++s) { n.child[s] = WideNode::kEmpty; n.packets[s] = 0; }
        return n;
    }

    // Fills wide node `index` from the binary inner node `i`: its children, opened greedily
    // (largest surface area first) until there are four. The leaf children's packets, and then
    // the inner children's nodes, are allocated next to each other: siblings share cache lines
    // and DRAM pages, and one prefetch covers them.
    int select(uint32_t i, uint32_t kids[4]) const {
        int nk = 0;
        kids[nk++] = i + 1;
        kids[nk++] = bin.nodes()[i].offset;
        while (nk < 4) {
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

    // Nodes and packets the collapse of the binary inner node `i` makes.
    void count(uint32_t i, size_t& nn, size_t& np) const {
        ++nn;
        uint32_t kids[4];
        int nk = select(i, kids);
        for (int k = 0; k < nk; ++k) {
            if (is_leaf(kids[k])) np += (ranges[kids[k]].count + 3) / 4;
            else count(kids[k], nn, np);
        }
    }

    void collapse(uint32_t index, uint32_t i) {
        uint32_t kids[4];
        int nk = select(i, kids);
        nodes[index] = empty_node();
        uint32_t inner_first = n_nodes;
        uint32_t n_inner = 0;
        for (int k = 0; k < nk; ++k) {
            set_child(index, k, kids[k]);
            if (!is_leaf(kids[k])) {
                nodes[index].child[k] = inner_first + n_inner++;
                nodes[index].packets[k] = 0;
            }
        }
        n_nodes += n_inner;
        for (int k = 0, j = 0; k < nk; ++k)
            if (!is_leaf(kids[k])) collapse(inner_first + uint32_t(j++), kids[k]);
    }
};

// ---- per-ray precomputation ----------------------------------------------------------------

struct RayPre {
    float o[3], inv[3];
    int near_hi[3];  // 1: the near slab is hi (negative direction)
    // Watertight triangle test (renderer/triangle.cpp), axes permuted so that kz is dominant.
    int kx, ky, kz;
    float sx, sy, sz;
    bool conservative;
};

int max_dimension(const Vec3& v) { return (v.x > v.y) ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2); }

RayPre precompute(const Ray& ray) {
    RayPre p;
    Vec3 inv_d = 1.0f / ray.d;
    for (int a = 0; a < 3; ++a) {
        p.o[a] = ray.o[a];
        p.inv[a] = inv_d[a];
        p.near_hi[a] = inv_d[a] < 0.0f ? 1 : 0;
    }
    p.kz = max_dimension(glm::abs(ray.d));
    p.kx = (p.kz + 1) % 3;
    p.ky = (p.kx + 1) % 3;
    float dx = ray.d[p.kx], dy = ray.d[p.ky], dz = ray.d[p.kz];
    p.sx = -dx / dz;
    p.sy = -dy / dz;
    p.sz = 1.0f / dz;
    p.conservative = ray.skip_prim == kNoPrim;
    return p;
}

constexpr float kFarScale = 1.0f + 2.0f * gamma_bound(3);

// Lanes of a packet that are candidate triangles for this ray (not degenerate, not skipped).
inline unsigned tri_lanes(const TriPacket& pk, const Ray& ray) {
    unsigned m = 0;
    for (unsigned l = 0; l < 4; ++l)
        if (pk.tri_mask[l] && pk.prim[l] != ray.skip_prim && pk.prim[l] != ray.skip_prim_end) m |= 1u << l;
    return m;
}

// ---- scalar kernel ---------------------------------------------------------------------------
struct ScalarKernel {
    // Same operations, in the same order, as the SSE2 kernel (and intersect_aabb's NaN rule).
    static unsigned boxes(const WideNode& n, const RayPre& r, float t_max, float dist[4]) {
        unsigned mask = 0;
        for (int s = 0; s < 4; ++s) {
            float t0 = 0.0f, t1 = t_max;
            for (int a = 0; a < 3; ++a) {
                float nearp = r.near_hi[a] ? n.hi[a][s] : n.lo[a][s];
                float farp = r.near_hi[a] ? n.lo[a][s] : n.hi[a][s];
                float tn = (nearp - r.o[a]) * r.inv[a];
                float tf = ((farp - r.o[a]) * r.inv[a]) * kFarScale;
                t0 = tn > t0 ? tn : t0;
                t1 = tf < t1 ? tf : t1;
            }
            dist[s] = t0;
            if (t0 <= t1) mask |= 1u << s;
        }
        return mask;
    }
    static unsigned triangles(const TriPacket& pk, const Ray& ray, const RayPre& r, float t_max,
                              float t[4], float b1[4], float b2[4]) {
        unsigned cand = tri_lanes(pk, ray), hit = 0;
        for (unsigned l = 0; l < 4; ++l) {
            if (!(cand >> l & 1u)) continue;
            Vec3 p0(pk.v[0][l], pk.v[1][l], pk.v[2][l]);
            Vec3 p1(pk.v[3][l], pk.v[4][l], pk.v[5][l]);
            Vec3 p2(pk.v[6][l], pk.v[7][l], pk.v[8][l]);
            auto h = intersect_triangle(ray, t_max, p0, p1, p2, r.conservative);
            if (!h) continue;
            t[l] = h->t; b1[l] = h->b1; b2[l] = h->b2;
            hit |= 1u << l;
        }
        return hit;
    }
};

#if PTCR_WIDE_SSE2
// ---- SSE2 kernel -----------------------------------------------------------------------------
struct SimdKernel {
    static unsigned boxes(const WideNode& n, const RayPre& r, float t_max, float dist[4]) {
        __m128 t0 = _mm_setzero_ps(), t1 = _mm_set1_ps(t_max);
        const __m128 far_scale = _mm_set1_ps(kFarScale);
        for (int a = 0; a < 3; ++a) {
            const float* nearp = r.near_hi[a] ? n.hi[a] : n.lo[a];
            const float* farp = r.near_hi[a] ? n.lo[a] : n.hi[a];
            __m128 o = _mm_set1_ps(r.o[a]), inv = _mm_set1_ps(r.inv[a]);
            __m128 tn = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(nearp), o), inv);
            __m128 tf = _mm_mul_ps(_mm_mul_ps(_mm_sub_ps(_mm_load_ps(farp), o), inv), far_scale);
            t0 = _mm_max_ps(tn, t0);  // tn > t0 ? tn : t0 (a NaN keeps t0)
            t1 = _mm_min_ps(tf, t1);
        }
        _mm_storeu_ps(dist, t0);
        return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(t0, t1)));
    }

    static __m128 abs_ps(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), v); }

    // The watertight test of renderer/triangle.cpp on four lanes. Lanes with an edge function
    // exactly zero (which the scalar test re-evaluates in double) are handed to the scalar test.
    static unsigned triangles(const TriPacket& pk, const Ray& ray, const RayPre& r, float t_max,
                              float t[4], float b1[4], float b2[4]) {
        __m128i prim = _mm_load_si128(reinterpret_cast<const __m128i*>(pk.prim));
        __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(pk.tri_mask));
        lanes = _mm_andnot_si128(_mm_cmpeq_epi32(prim, _mm_set1_epi32(static_cast<int>(ray.skip_prim))), lanes);
        lanes = _mm_andnot_si128(_mm_cmpeq_epi32(prim, _mm_set1_epi32(static_cast<int>(ray.skip_prim_end))), lanes);
        unsigned cand = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(lanes)));
        if (!cand) return 0;
        const __m128 zero = _mm_setzero_ps();
        const __m128 ox = _mm_set1_ps(r.o[r.kx]), oy = _mm_set1_ps(r.o[r.ky]), oz = _mm_set1_ps(r.o[r.kz]);
        const __m128 sx = _mm_set1_ps(r.sx), sy = _mm_set1_ps(r.sy), sz = _mm_set1_ps(r.sz);
        __m128 px[3], py[3], pz[3];
        for (int v = 0; v < 3; ++v) {
            px[v] = _mm_sub_ps(_mm_load_ps(pk.v[3 * v + r.kx]), ox);
            py[v] = _mm_sub_ps(_mm_load_ps(pk.v[3 * v + r.ky]), oy);
            pz[v] = _mm_sub_ps(_mm_load_ps(pk.v[3 * v + r.kz]), oz);
            px[v] = _mm_add_ps(px[v], _mm_mul_ps(sx, pz[v]));
            py[v] = _mm_add_ps(py[v], _mm_mul_ps(sy, pz[v]));
        }
        __m128 e0 = _mm_sub_ps(_mm_mul_ps(px[1], py[2]), _mm_mul_ps(py[1], px[2]));
        __m128 e1 = _mm_sub_ps(_mm_mul_ps(px[2], py[0]), _mm_mul_ps(py[2], px[0]));
        __m128 e2 = _mm_sub_ps(_mm_mul_ps(px[0], py[1]), _mm_mul_ps(py[0], px[1]));
        __m128 on_edge = _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(e0, zero), _mm_cmpeq_ps(e1, zero)),
                                   _mm_cmpeq_ps(e2, zero));
        unsigned edge_lanes = static_cast<unsigned>(_mm_movemask_ps(on_edge)) & cand;
        __m128 neg = _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(e0, zero), _mm_cmplt_ps(e1, zero)), _mm_cmplt_ps(e2, zero));
        __m128 pos = _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(e0, zero), _mm_cmpgt_ps(e1, zero)), _mm_cmpgt_ps(e2, zero));
        __m128 ok = _mm_andnot_ps(_mm_and_ps(neg, pos), _mm_castsi128_ps(_mm_set1_epi32(-1)));
        // Most packets end here: the ray passes outside every triangle.
        if (!edge_lanes && !(static_cast<unsigned>(_mm_movemask_ps(ok)) & cand)) return 0;
        __m128 det = _mm_add_ps(_mm_add_ps(e0, e1), e2);
        ok = _mm_and_ps(ok, _mm_cmpneq_ps(det, zero));
        ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_sub_ps(det, det), zero));  // finite
        for (int v = 0; v < 3; ++v) pz[v] = _mm_mul_ps(pz[v], sz);
        __m128 ts = _mm_add_ps(_mm_add_ps(_mm_mul_ps(e0, pz[0]), _mm_mul_ps(e1, pz[1])), _mm_mul_ps(e2, pz[2]));
        __m128 tmd = _mm_mul_ps(_mm_set1_ps(t_max), det);
        __m128 dneg = _mm_cmplt_ps(det, zero), dpos = _mm_cmpgt_ps(det, zero);
        __m128 bad_neg = _mm_and_ps(dneg, _mm_or_ps(_mm_cmpge_ps(ts, zero), _mm_cmplt_ps(ts, tmd)));
        __m128 bad_pos = _mm_and_ps(dpos, _mm_or_ps(_mm_cmple_ps(ts, zero), _mm_cmpgt_ps(ts, tmd)));
        ok = _mm_andnot_ps(_mm_or_ps(bad_neg, bad_pos), ok);
        unsigned m = static_cast<unsigned>(_mm_movemask_ps(ok)) & cand & ~edge_lanes;
        unsigned hit = 0;
        if (m) {
            __m128 inv_det = _mm_div_ps(_mm_set1_ps(1.0f), det);
            __m128 vb1 = _mm_mul_ps(e1, inv_det), vb2 = _mm_mul_ps(e2, inv_det);
            __m128 vt = _mm_mul_ps(ts, inv_det);
            __m128 max_zt = _mm_max_ps(abs_ps(pz[0]), _mm_max_ps(abs_ps(pz[1]), abs_ps(pz[2])));
            __m128 max_xt = _mm_max_ps(abs_ps(px[0]), _mm_max_ps(abs_ps(px[1]), abs_ps(px[2])));
            __m128 max_yt = _mm_max_ps(abs_ps(py[0]), _mm_max_ps(abs_ps(py[1]), abs_ps(py[2])));
            __m128 delta_z = _mm_mul_ps(_mm_set1_ps(gamma_bound(3)), max_zt);
            __m128 g5 = _mm_set1_ps(gamma_bound(5));
            __m128 delta_x = _mm_mul_ps(g5, _mm_add_ps(max_xt, max_zt));
            __m128 delta_y = _mm_mul_ps(g5, _mm_add_ps(max_yt, max_zt));
            __m128 delta_e = _mm_mul_ps(
                _mm_set1_ps(2.0f),
                _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(gamma_bound(2)), max_xt), max_yt),
                                      _mm_mul_ps(delta_y, max_xt)),
                           _mm_mul_ps(delta_x, max_yt)));
            __m128 max_e = _mm_max_ps(abs_ps(e0), _mm_max_ps(abs_ps(e1), abs_ps(e2)));
            __m128 inner = _mm_add_ps(
                _mm_add_ps(_mm_mul_ps(_mm_mul_ps(_mm_set1_ps(gamma_bound(3)), max_e), max_zt),
                           _mm_mul_ps(delta_e, max_zt)),
                _mm_mul_ps(delta_z, max_e));
            __m128 delta_t = _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(3.0f), inner), abs_ps(inv_det));
            __m128 limit = r.conservative ? delta_t : zero;
            m &= static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(vt, limit)));
            _mm_storeu_ps(t, vt);
            _mm_storeu_ps(b1, vb1);
            _mm_storeu_ps(b2, vb2);
            hit = m;
        }
        for (unsigned l = 0; edge_lanes && l < 4; ++l) {
            if (!(edge_lanes >> l & 1u)) continue;
            Vec3 p0(pk.v[0][l], pk.v[1][l], pk.v[2][l]);
            Vec3 p1(pk.v[3][l], pk.v[4][l], pk.v[5][l]);
            Vec3 p2(pk.v[6][l], pk.v[7][l], pk.v[8][l]);
            auto h = intersect_triangle(ray, t_max, p0, p1, p2, r.conservative);
            if (!h) continue;
            t[l] = h->t; b1[l] = h->b1; b2[l] = h->b2;
            hit |= 1u << l;
        }
        return hit;
    }
};
#endif

// ---- traversal -------------------------------------------------------------------------------
constexpr int kStackSize = 256;
// Any-hit also visits the nearest children first: blockers near the origin are found sooner.
constexpr bool kSortAnyHit = true;  // <= 3 entries per level, depth <= 64

// Tests the packets [first, first + count) and narrows t_max to the closest hit (any = stop at
// the first hit). Returns true if something was hit.

template <class K, bool kAny>
bool test_leaf(const TriPacket* packets, uint32_t first, uint32_t count, const Ray& ray,
               const RayPre& r, float& t_max, WideHit& best, const OtherPrimTest& other) {
    bool found = false;
    for (uint32_t p = first; p < first + count; ++p) {
        const TriPacket& pk = packets[p];
        float t[4] = {}, b1[4] = {}, b2[4] = {};
        unsigned hit = K::triangles(pk, ray, r, t_max, t, b1, b2);
        int lane = -1;
        float tl = t_max;
        for (int l = 0; l < 4; ++l)
            if ((hit >> l & 1u) && t[l] < tl) { tl = t[l]; lane = l; }
        if (lane >= 0) {
            if (kAny) return true;
            t_max = tl;
            best = {tl, pk.prim[lane], b1[lane], b2[lane]};
            found = true;
        }
        if (pk.other_mask && other.fn) {
            for (int l = 0; l < 4; ++l) {
                if (!(pk.other_mask >> l & 1u)) continue;
                float ts = other.fn(other.ctx, pk.prim[l], ray, t_max);
                if (ts < t_max) {
                    if (kAny) return true;
                    t_max = ts;
                    best = {ts, pk.prim[l], 0.0f, 0.0f};
                    found = true;
                }
            }
        }
    }
    return found;
}

// Closest hit (children visited nearest first, farther ones culled by the current hit) or, with
// kAny, any hit (children in slot order, stop at the first hit).
template <class K, bool kAny>
bool traverse(const WideNode* nodes, const TriPacket* packets, const Ray& ray,
              float t_max, WideHit* out, const OtherPrimTest& other) {
    const RayPre r = precompute(ray);
    uint32_t stack[kStackSize], stack_n[kStackSize];
    float stack_t[kStackSize];
    int sp = 0;
    stack[0] = 0; stack_n[0] = 0; stack_t[0] = 0.0f;
    sp = 1;
    WideHit best;
    bool found = false;
    while (sp > 0) {
        --sp;
        if (stack_t[sp] > t_max) continue;
        uint32_t cur = stack[sp], npk = stack_n[sp];
        bool leaf = true;
        while (!(cur & WideNode::kLeafBit)) {
            const WideNode& n = nodes[cur];
            float dist[4];
            unsigned mask = K::boxes(n, r, t_max, dist);
            if (!mask) { leaf = false; break; }
            int idx[4], k = 0;
            if (kAny && !kSortAnyHit) {
                for (int s = 0; s < 4; ++s)
                    if (mask >> s & 1u) idx[k++] = s;
            } else {
                for (int s = 0; s < 4; ++s)
                    if (mask >> s & 1u) {  // insertion by distance; ties keep slot order
                        int j = k++;
                        while (j > 0 && dist[idx[j - 1]] > dist[s]) { idx[j] = idx[j - 1]; --j; }
                        idx[j] = s;
                    }
            }
            for (int j = 0; j < k; ++j) {  // the children's cache lines, while sorting out the rest
                uint32_t c = n.child[idx[j]];
                const char* line = c & WideNode::kLeafBit
                                       ? reinterpret_cast<const char*>(packets + (c & ~WideNode::kLeafBit))
                                       : reinterpret_cast<const char*>(nodes + c);
                __builtin_prefetch(line);
                __builtin_prefetch(line + 64);
                if (c & WideNode::kLeafBit) __builtin_prefetch(line + 128);
            }
            for (int j = k - 1; j >= 1; --j) {
                int s = idx[j];
                stack[sp] = n.child[s];
                stack_n[sp] = n.packets[s];
                stack_t[sp] = dist[s];
                ++sp;
            }
            cur = n.child[idx[0]];
            npk = n.packets[idx[0]];
        }
        if (!leaf) continue;
        if (test_leaf<K, kAny>(packets, cur & ~WideNode::kLeafBit, npk, ray, r, t_max, best, other)) {
            found = true;
            if (kAny) return true;
        }
    }
    if (found && out) *out = best;
    return found;
}

// The node and packet arrays start at a 64-byte boundary inside their vectors, so that a node
// spans exactly two cache lines and a packet three (std::vector only aligns to 16 bytes, and
// malloc's large blocks start 16 bytes into a page). One spare element makes room; the byte
// offset is kept in its last bytes, so a copied vector still finds its data. The arrays are
// sized exactly by a counting pass and filled in place (no second copy, fewer page faults).
template <class T>
T* allocate_aligned(std::vector<T>& v, size_t n) {
    static_assert(sizeof(T) >= 64 + sizeof(uint32_t));
    v.assign(n + 1, T{});
    auto* bytes = reinterpret_cast<unsigned char*>(v.data());
    auto off = static_cast<uint32_t>((64 - reinterpret_cast<uintptr_t>(bytes) % 64) % 64);
    std::memcpy(bytes + (n + 1) * sizeof(T) - sizeof(uint32_t), &off, sizeof(uint32_t));
    return reinterpret_cast<T*>(bytes + off);
}

template <class T>
const T* view(const std::vector<T>& v, size_t* n) {
    *n = v.empty() ? 0 : v.size() - 1;
    if (v.empty()) return nullptr;
    auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
    uint32_t off;
    std::memcpy(&off, bytes + v.size() * sizeof(T) - sizeof(uint32_t), sizeof(uint32_t));
    return reinterpret_cast<const T*>(bytes + off);
}

}  // namespace

void WideBvh::build(const Bvh& binary, const Vec3* tri_verts, uint32_t ntri) {
    nodes_.clear();
    packets_.clear();
    ntri_ = ntri;
    if (binary.empty()) return;
    std::vector<Range> ranges(binary.nodes().size());
    subtree_range(binary.nodes(), 0, ranges);
    Collapser c{binary, tri_verts, ntri, std::move(ranges)};
    size_t nn = 0, np = 0;
    if (c.is_leaf(0)) {
        nn = 1;
        np = (c.ranges[0].count + 3) / 4;
    } else {
        c.count(0, nn, np);
    }
    c.nodes = allocate_aligned(nodes_, nn);
    c.packets = allocate_aligned(packets_, np);
    c.n_nodes = 1;
    if (c.is_leaf(0)) {
        c.nodes[0] = Collapser::empty_node();
        c.set_child(0, 0, 0);
    } else {
        c.collapse(0, 0);
    }
}

bool WideBvh::has_simd() { return PTCR_WIDE_SSE2 != 0; }

WideBvhStats WideBvh::stats() const {
    WideBvhStats s;
    const WideNode* nodes = view(nodes_, &s.nodes);
    const TriPacket* packets = view(packets_, &s.packets);
    for (size_t i = 0; i < s.packets; ++i)
        for (uint32_t l = 0; l < 4; ++l) s.lanes_used += packets[i].prim[l] != kNoPrim ? 1 : 0;
    s.bytes = s.nodes * sizeof(WideNode) + s.packets * sizeof(TriPacket);
    if (s.nodes == 0) return s;
    Aabb root;
    const WideNode& r = nodes[0];
    for (int k = 0; k < 4; ++k)
        if (r.child[k] != WideNode::kEmpty)
            root.grow(Aabb{Vec3(r.lo[0][k], r.lo[1][k], r.lo[2][k]), Vec3(r.hi[0][k], r.hi[1][k], r.hi[2][k])});
    double ra = root.area() > 0.0f ? double(root.area()) : 1.0;
    double cost = 1.0;  // the root node
    for (size_t i = 0; i < s.nodes; ++i)
        for (int k = 0; k < 4; ++k) {
            const WideNode& n = nodes[i];
            if (n.child[k] == WideNode::kEmpty) continue;
            double a = Aabb{Vec3(n.lo[0][k], n.lo[1][k], n.lo[2][k]), Vec3(n.hi[0][k], n.hi[1][k], n.hi[2][k])}.area();
            a /= ra;
            cost += a * (n.child[k] & WideNode::kLeafBit ? double(n.packets[k]) : 1.0);
        }
    s.sah_cost = cost;
    return s;
}

bool WideBvh::intersect(const Ray& ray, float t_max, WideHit* hit, OtherPrimTest other, bool scalar) const {
    if (nodes_.empty()) return false;
    size_t n, np;
#if PTCR_WIDE_SSE2
    if (!scalar) return traverse<SimdKernel, false>(view(nodes_, &n), view(packets_, &np), ray, t_max, hit, other);
#else
    (void)scalar;
#endif
    return traverse<ScalarKernel, false>(view(nodes_, &n), view(packets_, &np), ray, t_max, hit, other);
}

bool WideBvh::occluded(const Ray& ray, float t_max, OtherPrimTest other, bool scalar) const {
    if (nodes_.empty()) return false;
    size_t n, np;
#if PTCR_WIDE_SSE2
    if (!scalar) return traverse<SimdKernel, true>(view(nodes_, &n), view(packets_, &np), ray, t_max, nullptr, other);
#else
    (void)scalar;
#endif
    return traverse<ScalarKernel, true>(view(nodes_, &n), view(packets_, &np), ray, t_max, nullptr, other);
}

}  // namespace ptcr
