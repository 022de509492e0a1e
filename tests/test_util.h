#pragma once
// Helpers shared by the tests: a deterministic RNG and small scene builders.
#include <cstdint>

#include "engine/math.h"
#include "engine/scene_desc.h"
#include "renderer/sampling/sampler.h"

namespace ptcr::test {

/// Deterministic uniform numbers for test data (not the renderer's sampler).
class Rng {
public:
    explicit Rng(uint64_t seed) : state_(seed) {}
    uint64_t next_u64() { return state_ = mix64(state_); }
    float uniform() { return static_cast<float>(next_u64() >> 40) * 0x1p-24f; }
    float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
    Vec3 in_box(float lo, float hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
    Vec3 unit_vector() {
        for (;;) {
            Vec3 v = in_box(-1, 1);
            float l = glm::length(v);
            if (l > 1e-3f && l <= 1.0f) return v / l;
        }
    }

private:
    uint64_t state_;
};

/// `n` separate triangles of random shape (edges up to ~0.6) with centres in [-1, 1]^3: an open,
/// self-overlapping mesh without shading attributes.
inline MeshDesc jagged_mesh(Rng& rng, int n) {
    MeshDesc m;
    for (int i = 0; i < n; ++i) {
        Vec3 c = rng.in_box(-1, 1);
        for (int k = 0; k < 3; ++k) {
            m.indices.push_back(static_cast<uint32_t>(m.positions.size()));
            m.positions.push_back(c + 0.3f * rng.in_box(-1, 1));
        }
    }
    return m;
}

}  // namespace ptcr::test
