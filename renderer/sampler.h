#pragma once
// Random numbers keyed by (pixel, sample index, dimension). Nothing depends on which thread
// computes a sample, so images are bit-identical for any thread count or scheduling.
#include <cstdint>

#include "engine/math.h"

namespace ptcr {

/// A strong 64-bit mix (SplitMix64 finalizer).
inline uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// The independent sampler: each value is a hash of (seed, pixel, sample, dimension).
class IndependentSampler {
public:
    explicit IndependentSampler(uint64_t seed = 0) : seed_(seed) {}

    /// Starts the sample `sample_index` of pixel `pixel_index` at `dimension`.
    void start(uint64_t pixel_index, uint64_t sample_index, uint32_t dimension = 0) {
        key_ = mix64(mix64(seed_ ^ mix64(pixel_index)) + sample_index);
        dim_ = dimension;
    }
    void set_dimension(uint32_t dimension) { dim_ = dimension; }
    uint32_t dimension() const { return dim_; }

    /// A uniform value in [0, 1) (24 bits: never rounds up to 1).
    float get1d() { return static_cast<float>(next() >> 40) * 0x1p-24f; }
    Vec2 get2d() {
        float a = get1d();
        return {a, get1d()};
    }

private:
    uint64_t next() { return mix64(key_ + 0xd1b54a32d192ed03ULL * (uint64_t(dim_++) + 1)); }

    uint64_t seed_;
    uint64_t key_ = 0;
    uint32_t dim_ = 0;
};

}  // namespace ptcr
