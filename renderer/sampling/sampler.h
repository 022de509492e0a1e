#pragma once
// Random numbers keyed by (pixel, sample index, dimension). Nothing depends on which thread
// computes a sample, so images are bit-identical for any thread count or scheduling.
#include <cstdint>

#include "engine/math.h"
#include "engine/scene_desc.h"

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

/// Bits of x in reverse order.
inline uint32_t reverse_bits(uint32_t x) {
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    x = ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
    return x;
}

/// Burley's hash-based nested uniform scramble in the bit-reversed domain: `r` is a 32-bit
/// base-2 fraction with its bits reversed (the most significant digit in bit 0), so that the
/// carries of the hash run from the fraction's high digits to its low ones.
inline uint32_t owen_scramble_reversed(uint32_t r, uint32_t seed) {
    r += seed;  // Laine-Karras style permutation with Burley's constants
    r ^= r * 0x6c50b47cu;
    r ^= r * 0xb82f1e52u;
    r ^= r * 0xc7afe638u;
    r ^= r * 0x8d22f6e6u;
    return r;
}

/// Owen scrambling of a 32-bit base-2 fraction (or index): Burley's hash-based nested uniform
/// scramble ("Practical Hash-based Owen Scrambling", JCGT 2020). Each bit is flipped depending
/// only on the bits above it, so stratification of every elementary interval is kept.
inline uint32_t owen_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(owen_scramble_reversed(reverse_bits(x), seed));
}

/// The first two dimensions of the Sobol sequence as 32-bit fractions: dimension 0 is the van
/// der Corput sequence, dimension 1 uses the generator matrix of x + 1 (Pascal's triangle mod 2).
inline uint32_t sobol_dim0(uint32_t i) { return reverse_bits(i); }
inline uint32_t sobol_dim1(uint32_t i) {
    uint32_t r = 0;
    for (uint32_t v = 1u << 31; i; i >>= 1, v ^= v >> 1)
        if (i & 1u) r ^= v;
    return r;
}

namespace detail {
/// reverse_bits(sobol_dim1(i)) by bytes of i: table[k][b] is the reversed dimension-1 value of
/// b << 8k (the generator matrix is linear over GF(2): the four parts are xor-ed).
struct Sobol1Table {
    uint32_t t[4][256];
    constexpr Sobol1Table() : t{} {
        for (int k = 0; k < 4; ++k)
            for (uint32_t b = 0; b < 256; ++b) {
                uint32_t i = b << (8 * k), r = 0;
                for (uint32_t v = 1u << 31; i; i >>= 1, v ^= v >> 1)
                    if (i & 1u) r ^= v;
                uint32_t rev = 0;  // reverse_bits, constexpr
                for (int bit = 0; bit < 32; ++bit)
                    if (r & (1u << bit)) rev |= 1u << (31 - bit);
                t[k][b] = rev;
            }
    }
};
inline constexpr Sobol1Table kSobol1Table{};
}  // namespace detail

/// reverse_bits(sobol_dim1(i)), four table lookups.
inline uint32_t sobol_dim1_reversed(uint32_t i) {
    const auto& t = detail::kSobol1Table.t;
    return t[0][i & 255u] ^ t[1][(i >> 8) & 255u] ^ t[2][(i >> 16) & 255u] ^ t[3][i >> 24];
}

/// Shuffled, Owen-scrambled Sobol points (Burley 2020), padded: each sampler dimension (a 1D
/// value, or a 2D pair starting at that dimension) gets its own Owen-scrambled (0,2)-sequence
/// whose sample order is shuffled by an Owen scramble of the index, seeded by (seed, pixel,
/// dimension). Every power-of-two prefix of a pixel's samples is stratified in each pair;
/// pairs are decorrelated from each other and from neighbouring pixels.
class SobolSampler {
public:
    explicit SobolSampler(uint64_t seed = 0) : seed_(seed) {}
    void start(uint64_t pixel_index, uint64_t sample_index, uint32_t dimension = 0) {
        key_ = mix64(seed_ ^ mix64(pixel_index + 0x632be59bd9b4e019ULL));
        // 2^32 samples per pixel before repeating; kept bit-reversed (see get1d).
        index_rev_ = reverse_bits(static_cast<uint32_t>(sample_index));
        dim_ = dimension;
    }
    void set_dimension(uint32_t dimension) { dim_ = dimension; }
    uint32_t dimension() const { return dim_; }

    // The values are owen_scramble(sobol_dimK(owen_scramble(index, s1)), s2) (tests/renderer/
    // sampling/test_sobol.cpp checks that), with the bit reversals that cancel left out:
    // sobol_dim0 is a reversal, and the shuffled index is only needed reversed for it.
    float get1d() {
        uint64_t h = mix64(key_ + 0x9e3779b97f4a7c15ULL * (uint64_t(dim_++) + 1));
        const uint32_t i = reverse_bits(owen_scramble_reversed(index_rev_, static_cast<uint32_t>(h)));
        return to_float(reverse_bits(owen_scramble_reversed(i, static_cast<uint32_t>(h >> 32))));
    }
    Vec2 get2d() {
        uint64_t h = mix64(key_ + 0x9e3779b97f4a7c15ULL * (uint64_t(dim_) + 1));
        dim_ += 2;
        const uint32_t i = reverse_bits(owen_scramble_reversed(index_rev_, static_cast<uint32_t>(h)));
        uint64_t h2 = mix64(h);
        return {to_float(reverse_bits(owen_scramble_reversed(i, static_cast<uint32_t>(h >> 32)))),
                to_float(reverse_bits(owen_scramble_reversed(sobol_dim1_reversed(i), static_cast<uint32_t>(h2))))};
    }

private:
    static float to_float(uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; }

    uint64_t seed_;
    uint64_t key_ = 0;
    uint32_t index_rev_ = 0;
    uint32_t dim_ = 0;
};

/// The sampler the renderer uses: one of the kinds above, chosen per render (a predictable
/// branch per value, no virtual call).
class Sampler {
public:
    Sampler(SamplerKind kind, uint64_t seed) : kind_(kind), indep_(seed), sobol_(seed) {}
    void start(uint64_t pixel_index, uint64_t sample_index, uint32_t dimension = 0) {
        if (kind_ == SamplerKind::Sobol) sobol_.start(pixel_index, sample_index, dimension);
        else indep_.start(pixel_index, sample_index, dimension);
    }
    void set_dimension(uint32_t d) {
        if (kind_ == SamplerKind::Sobol) sobol_.set_dimension(d);
        else indep_.set_dimension(d);
    }
    uint32_t dimension() const { return kind_ == SamplerKind::Sobol ? sobol_.dimension() : indep_.dimension(); }
    float get1d() { return kind_ == SamplerKind::Sobol ? sobol_.get1d() : indep_.get1d(); }
    Vec2 get2d() { return kind_ == SamplerKind::Sobol ? sobol_.get2d() : indep_.get2d(); }
    SamplerKind kind() const { return kind_; }

private:
    SamplerKind kind_;
    IndependentSampler indep_;
    SobolSampler sobol_;
};

}  // namespace ptcr
