#pragma once
// Internal to renderer/geometry/wide_bvh.cpp: the per-ray precomputation, the node and packet kernels
// (scalar for any width, SSE2 for 4-wide nodes, AVX2 for 8-wide ones) and the traversal loop
// they plug into. The SIMD kernels do the same operations in the same order as the scalar ones
// (this file is compiled with -ffp-contract=off), so every path returns bit-identical hits.
//
// The AVX2 kernel carries __attribute__((target("avx2"))) and is only inlined into functions that
// carry it too (wide_bvh.cpp); nothing here needs -mavx2 for the translation unit, so no AVX2
// code leaks into inline functions shared with the rest of the program.
#include <algorithm>
#include <cstring>

#include "renderer/geometry/triangle.h"
#include "renderer/geometry/wide_bvh.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define PTCR_WIDE_SSE2 1
#else
#define PTCR_WIDE_SSE2 0
#endif
#if PTCR_WIDE_SSE2 && defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define PTCR_WIDE_AVX2 1
#else
#define PTCR_WIDE_AVX2 0
#endif

namespace ptcr::wide_detail {

// The far slab distance grows by this factor (pbrt-v4's robust box test): rounding error never
// culls a box the ray touches.
inline constexpr float kFarScale = 1.0f + 2.0f * gamma_bound(3);

struct RayPre {
    float o[3], inv[3];
    // inv * kFarScale: the far slab's rounding margin folded into the reciprocal. As many
    // roundings as (x - o) * inv * kFarScale (four), so the same bound on the far distance.
    float inv_far[3];
    uint32_t near_off[3], far_off[3];  // byte offsets of the near and far slab arrays in a node
    // Watertight triangle test (renderer/geometry/triangle.cpp), axes permuted so that kz is dominant.
    int kx, ky, kz;
    float sx, sy, sz;
    bool conservative;
};

inline int max_dimension(const Vec3& v) { return (v.x > v.y) ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2); }

template <int W>
RayPre precompute(const Ray& ray) {
    RayPre p;
    Vec3 inv_d = 1.0f / ray.d;
    for (int a = 0; a < 3; ++a) {
        p.o[a] = ray.o[a];
        p.inv[a] = inv_d[a];
        p.inv_far[a] = inv_d[a] * kFarScale;
        const uint32_t lo = uint32_t(offsetof(WideNodeT<W>, lo)) + uint32_t(a * W * 4);
        const uint32_t hi = uint32_t(offsetof(WideNodeT<W>, hi)) + uint32_t(a * W * 4);
        const bool neg = inv_d[a] < 0.0f;  // the near slab is hi
        p.near_off[a] = neg ? hi : lo;
        p.far_off[a] = neg ? lo : hi;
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

template <int W>
inline const float* slab(const WideNodeT<W>& n, uint32_t off) {
    return reinterpret_cast<const float*>(reinterpret_cast<const char*>(&n) + off);
}


// Lanes of a packet that are candidate triangles for this ray (not degenerate, not skipped).
inline unsigned tri_lanes(const TriPacket& pk, const Ray& ray) {
    unsigned m = 0;
    for (unsigned l = 0; l < 4; ++l)
        if (pk.tri_mask[l] && pk.prim[l] != ray.skip_prim && pk.prim[l] != ray.skip_prim_end) m |= 1u << l;
    return m;
}

// Lane l of a packet through the scalar watertight test; true (and t, b1, b2) on a hit.
// Out of line: the SIMD kernels call it rarely, and it keeps glm out of the AVX2 functions.
__attribute__((noinline)) bool scalar_lane(const TriPacket& pk, unsigned l, const Ray& ray, float t_max,
                                          bool conservative, float* t, float* b1, float* b2);

// ---- scalar kernel ---------------------------------------------------------------------------
template <int Width>
struct ScalarKernel {
    static constexpr int W = Width;
    // Same operations, in the same order, as the SIMD kernels (and intersect_aabb's NaN rule).
    static unsigned boxes(const WideNodeT<W>& n, const RayPre& r, float t_max, float dist[W]) {
        unsigned mask = 0;
        for (int s = 0; s < W; ++s) {
            float t0 = 0.0f, t1 = t_max;
            for (int a = 0; a < 3; ++a) {
                float tn = (slab(n, r.near_off[a])[s] - r.o[a]) * r.inv[a];
                float tf = (slab(n, r.far_off[a])[s] - r.o[a]) * r.inv_far[a];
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
        for (unsigned l = 0; l < 4; ++l)
            if ((cand >> l & 1u) && scalar_lane(pk, l, ray, t_max, r.conservative, &t[l], &b1[l], &b2[l]))
                hit |= 1u << l;
        return hit;
    }
};

#if PTCR_WIDE_SSE2
// ---- SSE2 kernel (4-wide nodes; its triangle test also serves the AVX2 kernel) ---------------
struct SseKernel {
    static constexpr int W = 4;
    static unsigned boxes(const WideNode& n, const RayPre& r, float t_max, float dist[4]) {
        __m128 t0 = _mm_setzero_ps(), t1 = _mm_set1_ps(t_max);
        for (int a = 0; a < 3; ++a) {
            __m128 o = _mm_set1_ps(r.o[a]), inv = _mm_set1_ps(r.inv[a]);
            __m128 tn = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(slab(n, r.near_off[a])), o), inv);
            __m128 tf = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(slab(n, r.far_off[a])), o), _mm_set1_ps(r.inv_far[a]));
            t0 = _mm_max_ps(tn, t0);  // tn > t0 ? tn : t0 (a NaN keeps t0)
            t1 = _mm_min_ps(tf, t1);
        }
        _mm_storeu_ps(dist, t0);
        return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(t0, t1)));
    }

    static __m128 abs_ps(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), v); }

    // The watertight test of renderer/geometry/triangle.cpp on four lanes. Lanes with an edge function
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
            if (r.conservative) {  // the scalar test's bound on the rounding error of t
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
                m &= static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(vt, delta_t)));
            } else {
                m &= static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(vt, zero)));
            }
            _mm_storeu_ps(t, vt);
            _mm_storeu_ps(b1, vb1);
            _mm_storeu_ps(b2, vb2);
            hit = m;
        }
        for (unsigned e = edge_lanes; e; e &= e - 1) {
            unsigned l = static_cast<unsigned>(__builtin_ctz(e));
            if (scalar_lane(pk, l, ray, t_max, r.conservative, &t[l], &b1[l], &b2[l])) hit |= 1u << l;
        }
        return hit;
    }
};
#endif

#if PTCR_WIDE_AVX2
// ---- AVX2 kernel (8-wide nodes) --------------------------------------------------------------
struct Avx2Kernel {
    static constexpr int W = 8;
    __attribute__((target("avx2"))) static unsigned boxes(const WideNode8& n, const RayPre& r, float t_max,
                                                          float dist[8]) {
        __m256 t0 = _mm256_setzero_ps(), t1 = _mm256_set1_ps(t_max);
        for (int a = 0; a < 3; ++a) {
            __m256 o = _mm256_set1_ps(r.o[a]), inv = _mm256_set1_ps(r.inv[a]);
            __m256 tn = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(slab(n, r.near_off[a])), o), inv);
            __m256 tf = _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(slab(n, r.far_off[a])), o),
                                      _mm256_set1_ps(r.inv_far[a]));
            t0 = _mm256_max_ps(tn, t0);  // as SSE: a NaN keeps t0
            t1 = _mm256_min_ps(tf, t1);
        }
        _mm256_storeu_ps(dist, t0);
        return static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(t0, t1, _CMP_LE_OQ)));
    }
    static unsigned triangles(const TriPacket& pk, const Ray& ray, const RayPre& r, float t_max,
                              float t[4], float b1[4], float b2[4]) {
        return SseKernel::triangles(pk, ray, r, t_max, t, b1, b2);
    }
};
#endif

// ---- traversal -------------------------------------------------------------------------------

// Tests the packets [first, first + count) and narrows t_max to the closest hit (kAny: stop at
// the first hit). Returns true if something was hit. kCount adds the primitives tested to *cost.
template <class K, bool kAny, bool kCount>
__attribute__((always_inline)) inline bool test_leaf(const TriPacket* packets, uint32_t count,
                                                     const Ray& ray, const RayPre& r, float& t_max, WideHit& best,
                                                     const OtherPrimTest& other, uint32_t* cost) {
    bool found = false;
    for (uint32_t p = 0; p < count; ++p) {
        const TriPacket& pk = packets[p];
        if constexpr (kCount)
            for (int l = 0; l < 4; ++l) *cost += pk.prim[l] != kNoPrim ? 1u : 0u;
        float t[4] = {}, b1[4] = {}, b2[4] = {};
        unsigned hit = K::triangles(pk, ray, r, t_max, t, b1, b2);
        int lane = -1;
        float tl = t_max;
        for (unsigned h = hit; h; h &= h - 1) {
            int l = __builtin_ctz(h);
            if (t[l] < tl) { tl = t[l]; lane = l; }
        }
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

// Closest hit (children visited nearest first, stacked ones farther than the current hit
// culled) or, with kAny, any hit (the farthest child first, then slot order; stops at the first
// hit). kCount: *cost += nodes visited + primitives tested.
// Lines prefetched beyond a node when descending into it: the first of its leaf packets.
inline constexpr uint32_t kLeafPrefetchLines = 12;

template <class K, bool kAny, bool kCount = false>
__attribute__((always_inline)) inline bool traverse(const WideBvh::Line* mem, const Ray& ray, float t_max,
                                                    WideHit* out, const OtherPrimTest& other,
                                                    uint32_t* cost = nullptr) {
    constexpr int W = K::W;
    constexpr int kStackSize = 64 * (W - 1) + 1;  // depth <= 64, at most W - 1 pushes per level
    using Node = WideNodeT<W>;
    constexpr uint32_t kNodeLines = sizeof(Node) / 64;
    const RayPre r = precompute<W>(ray);
    uint32_t stack[kStackSize], stack_n[kStackSize];
    float stack_t[kStackSize];
    stack[0] = 0; stack_n[0] = 0; stack_t[0] = 0.0f;
    int sp = 1;
    WideHit best;
    bool found = false;
    while (sp > 0) {
        --sp;
        if (!kAny && stack_t[sp] > t_max) continue;  // any-hit: t_max never shrinks
        uint32_t cur = stack[sp], npk = stack_n[sp];
        bool leaf = true;
        while (!(cur & Node::kLeafBit)) {
            const Node& n = *reinterpret_cast<const Node*>(mem + cur);
            if constexpr (kCount) ++*cost;
            float dist[W];
            unsigned mask = K::boxes(n, r, t_max, dist);
            if (!mask) { leaf = false; break; }
            if (!(mask & (mask - 1))) {  // one child hit (the common case): straight down
                const int s = __builtin_ctz(mask);
                cur = n.child[s];
                npk = n.packets[s];
                if (!(cur & Node::kLeafBit)) {  // the leaves stored after the node, with the node
                    const char* line = reinterpret_cast<const char*>(mem + cur + kNodeLines);
                    const uint32_t lines = std::min(3u * npk, kLeafPrefetchLines);
                    for (uint32_t b = 0; b < lines; ++b) __builtin_prefetch(line + 64 * b);
                }
                continue;
            }
            int idx[W], k = 0;
            if constexpr (kAny) {
                // Any hit: the child the ray enters last first, then slot order. A shadow ray
                // leaves a surface, so the near children hold mostly the surface it leaves;
                // this order is 6-9% faster than slot order on the bench's shadow rays, and a
                // full sort (either way) costs more than it saves.
                int far_s = __builtin_ctz(mask);
                for (unsigned m = mask & (mask - 1); m; m &= m - 1) {
                    const int s = __builtin_ctz(m);
                    if (dist[s] > dist[far_s]) far_s = s;
                }
                idx[k++] = far_s;
                for (unsigned m = mask & ~(1u << far_s); m; m &= m - 1) idx[k++] = __builtin_ctz(m);
            } else {
                for (unsigned m = mask; m; m &= m - 1) {  // insertion by distance; ties keep slot order
                    int s = __builtin_ctz(m);
                    int j = k++;
                    while (j > 0 && dist[idx[j - 1]] > dist[s]) { idx[j] = idx[j - 1]; --j; }
                    idx[j] = s;
                }
            }
            for (int j = 0; j < k; ++j) {  // the children's cache lines, while sorting out the rest
                const int s = idx[j];
                const uint32_t c = n.child[s];
                // A leaf: its first packet (the node's own prefetch asked for the rest). A node:
                // the node and the first packets stored after it.
                const uint32_t first = c & ~Node::kLeafBit;
                const uint32_t lines = c & Node::kLeafBit ? 3u
                                                          : kNodeLines + std::min(3u * n.packets[s], kLeafPrefetchLines);
                const char* line = reinterpret_cast<const char*>(mem + first);
                for (uint32_t b = 0; b < lines; ++b) __builtin_prefetch(line + 64 * b);
            }
            for (int j = k - 1; j >= 1; --j) {
                int s = idx[j];
                stack[sp] = n.child[s];
                stack_n[sp] = n.packets[s];
                if constexpr (!kAny) stack_t[sp] = dist[s];
                ++sp;
            }
            cur = n.child[idx[0]];
            npk = n.packets[idx[0]];
        }
        if (!leaf) continue;
        const TriPacket* leaf_packets = reinterpret_cast<const TriPacket*>(mem + (cur & ~Node::kLeafBit));
        if (test_leaf<K, kAny, kCount>(leaf_packets, npk, ray, r, t_max, best, other, cost)) {
            found = true;
            if (kAny) return true;
        }
    }
    if (found && out) *out = best;
    return found;
}

}  // namespace ptcr::wide_detail
