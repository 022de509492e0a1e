#pragma once
// Helpers shared by the tests: a deterministic RNG and small scene builders.
#include <cstdint>

#include "engine/math.h"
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

}  // namespace ptcr::test
