// The low-discrepancy sampler: Owen-scrambled, shuffled Sobol (0,2)-sequences per dimension pair.
// Properties that catch real bugs: a wrong generator matrix or a scramble that is not nested
// breaks stratification; a per-pixel seed that leaks between dimensions correlates them.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "renderer/sampling/sampler.h"

using namespace ptcr;

namespace {

// True when every elementary interval of area 2^-k (2^a x 2^(k-a) cells, for every a) holds
// exactly one of the 2^k points: the (0,k,2)-net property.
bool is_02_net(const std::vector<Vec2>& pts, int k) {
    const uint32_t n = 1u << k;
    if (pts.size() != n) return false;
    for (int a = 0; a <= k; ++a) {
        std::vector<int> cells(n, 0);
        const uint32_t nx = 1u << a, ny = 1u << (k - a);
        for (const Vec2& p : pts) {
            auto cx = static_cast<uint32_t>(p.x * static_cast<float>(nx));
            auto cy = static_cast<uint32_t>(p.y * static_cast<float>(ny));
            if (cx >= nx || cy >= ny) return false;
            if (++cells[cy * nx + cx] > 1) return false;
        }
    }
    return true;
}

}  // namespace

TEST_CASE("Sobol: the two generator dimensions form (0,m,2)-nets", "[sampling][sobol]") {
    // Unscrambled: the first 2^k points of (dim0, dim1) are a (0,k,2)-net for every k.
    for (int k = 0; k <= 12; ++k) {
        std::vector<Vec2> pts;
        for (uint32_t i = 0; i < (1u << k); ++i)
            pts.push_back({static_cast<float>(sobol_dim0(i) >> 8) * 0x1p-24f,
                           static_cast<float>(sobol_dim1(i) >> 8) * 0x1p-24f});
        INFO("k = " << k);
        REQUIRE(is_02_net(pts, k));
    }
    // A deliberately wrong second dimension (the first one again) is caught by the check.
    std::vector<Vec2> bad;
    for (uint32_t i = 0; i < 16; ++i) {
        float v = static_cast<float>(sobol_dim0(i) >> 8) * 0x1p-24f;
        bad.push_back({v, v});
    }
    REQUIRE_FALSE(is_02_net(bad, 4));
}

TEST_CASE("Sobol sampler: every power-of-two prefix of a pixel's samples is stratified", "[sampling][sobol]") {
    SobolSampler s(42);
    for (uint64_t pixel : {0ull, 1ull, 977ull, 123456789ull})
        for (uint32_t dim : {0u, 2u, 5u, 11u, 40u}) {
            for (int k = 0; k <= 10; ++k) {
                std::vector<Vec2> pts;
                std::vector<float> ones;
                for (uint32_t i = 0; i < (1u << k); ++i) {
                    s.start(pixel, i, dim);
                    pts.push_back(s.get2d());
                    s.start(pixel, i, dim);
                    ones.push_back(s.get1d());
                }
                INFO("pixel " << pixel << " dim " << dim << " k " << k);
                REQUIRE(is_02_net(pts, k));
                // 1D: one value in each of the 2^k equal intervals.
                std::set<uint32_t> cells;
                for (float v : ones) cells.insert(static_cast<uint32_t>(v * static_cast<float>(1u << k)));
                REQUIRE(cells.size() == (1u << k));
            }
        }
}

TEST_CASE("Sobol sampler: values are uniform, keyed, and decorrelated across dimensions and pixels", "[sampling][sobol]") {
    SobolSampler s(7);
    // Keyed by (pixel, sample, dimension) only: the same triple gives the same value.
    s.start(5, 9, 3);
    Vec2 a = s.get2d();
    s.start(5, 9, 0);
    (void)s.get1d(); (void)s.get2d();  // dimensions 0, 1, 2
    REQUIRE(s.get2d() == a);           // dimension 3 again
    s.start(6, 9, 3);
    REQUIRE(s.get2d() != a);
    // Uniform over many pixels (one sample each): a 16-bin histogram passes chi-square.
    const int n = 160000, bins = 16;
    std::vector<int> h(bins, 0);
    for (int p = 0; p < n; ++p) {
        s.start(static_cast<uint64_t>(p), 3, 4);
        float v = s.get1d();
        REQUIRE(v >= 0.0f);
        REQUIRE(v < 1.0f);
        ++h[static_cast<size_t>(v * bins)];
    }
    double chi = 0, e = static_cast<double>(n) / bins;
    for (int c : h) chi += (c - e) * (c - e) / e;
    CHECK(chi < 37.7);  // 15 dof, p = 0.001
    // Pairs at different dimensions of the same sample, and the same pair in neighbouring
    // pixels, are uncorrelated (|r| well below what a shared scramble would give).
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0, pxy = 0, px = 0, py = 0, pxx = 0, pyy = 0;
    const int m = 4096;
    for (int i = 0; i < m; ++i) {
        s.start(11, static_cast<uint64_t>(i), 0);
        Vec2 d0 = s.get2d();
        Vec2 d2 = s.get2d();
        double x0 = d0.x, x2 = d2.x, xq;
        sx += x0; sy += x2; sxx += x0 * x0; syy += x2 * x2; sxy += x0 * x2;
        s.start(12, static_cast<uint64_t>(i), 0);
        Vec2 q = s.get2d();
        xq = q.x;
        px += x0; py += xq; pxx += x0 * x0; pyy += xq * xq; pxy += x0 * xq;
    }
    auto corr = [m](double xy, double x, double y, double xx, double yy) {
        double cov = xy / m - (x / m) * (y / m);
        return cov / std::sqrt((xx / m - (x / m) * (x / m)) * (yy / m - (y / m) * (y / m)));
    };
    CHECK(std::fabs(corr(sxy, sx, sy, sxx, syy)) < 0.06);
    CHECK(std::fabs(corr(pxy, px, py, pxx, pyy)) < 0.06);
}

TEST_CASE("Sobol sampler integrates a smooth function with much lower error than independent", "[sampling][sobol]") {
    // f(x, y) = x y e^(x + y) on the unit square; integral (e - (e - 1))^2 = 1.
    auto f = [](Vec2 u) { return static_cast<double>(u.x * u.y * std::exp(u.x + u.y)); };
    const int spp = 256, pixels = 400;
    double se_sobol = 0, se_indep = 0;
    SobolSampler so(3);
    IndependentSampler in(3);
    for (int p = 0; p < pixels; ++p) {
        double a = 0, b = 0;
        for (int i = 0; i < spp; ++i) {
            so.start(static_cast<uint64_t>(p), static_cast<uint64_t>(i), 6);
            in.start(static_cast<uint64_t>(p), static_cast<uint64_t>(i), 6);
            a += f(so.get2d());
            b += f(in.get2d());
        }
        se_sobol += (a / spp - 1.0) * (a / spp - 1.0);
        se_indep += (b / spp - 1.0) * (b / spp - 1.0);
    }
    double rmse_sobol = std::sqrt(se_sobol / pixels), rmse_indep = std::sqrt(se_indep / pixels);
    INFO("RMSE sobol " << rmse_sobol << " independent " << rmse_indep);
    // Owen-scrambled nets converge as N^-1.5 in variance terms for smooth f; at 256 samples the
    // error ratio is far above 4.
    CHECK(rmse_sobol * 8 < rmse_indep);
    // And it is unbiased: the mean over pixels is within a few standard errors of 1.
    CHECK(std::fabs(rmse_sobol) < 0.01);
}

TEST_CASE("Sampler wrapper dispatches to the chosen kind", "[sampling][sobol]") {
    Sampler a(SamplerKind::Sobol, 9), b(SamplerKind::Independent, 9);
    SobolSampler so(9);
    IndependentSampler in(9);
    a.start(3, 4, 5);
    b.start(3, 4, 5);
    so.start(3, 4, 5);
    in.start(3, 4, 5);
    REQUIRE(a.get2d() == so.get2d());
    REQUIRE(b.get2d() == in.get2d());
    REQUIRE(a.dimension() == 7);
}

TEST_CASE("Sobol sampler: the fast path equals the scramble-shuffle-scramble definition", "[sampling][sobol]") {
    // get1d/get2d leave out bit reversals that cancel and look dimension 1 up by bytes; the
    // values must be exactly owen_scramble(sobol_dimK(owen_scramble(index, h)), h') with the
    // per-dimension hashes of the class's documentation.
    std::mt19937_64 rng(7);
    for (int t = 0; t < 20000; ++t) {
        const uint32_t i = static_cast<uint32_t>(rng());
        REQUIRE(sobol_dim1_reversed(i) == reverse_bits(sobol_dim1(i)));
    }
    auto to_float = [](uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; };
    for (int t = 0; t < 2000; ++t) {
        const uint64_t seed = rng(), pixel = rng() % 100000, sample = rng() % (t < 1000 ? 64 : 1u << 31);
        const uint32_t dim = static_cast<uint32_t>(rng() % 40);
        SobolSampler s(seed);
        s.start(pixel, sample, dim);
        const uint64_t key = mix64(seed ^ mix64(pixel + 0x632be59bd9b4e019ULL));
        // A 1D value at `dim`, then a 2D pair at dim + 1.
        uint64_t h = mix64(key + 0x9e3779b97f4a7c15ULL * (uint64_t(dim) + 1));
        uint32_t ix = owen_scramble(static_cast<uint32_t>(sample), static_cast<uint32_t>(h));
        const float want1 = to_float(owen_scramble(sobol_dim0(ix), static_cast<uint32_t>(h >> 32)));
        h = mix64(key + 0x9e3779b97f4a7c15ULL * (uint64_t(dim + 1) + 1));
        ix = owen_scramble(static_cast<uint32_t>(sample), static_cast<uint32_t>(h));
        const Vec2 want2{to_float(owen_scramble(sobol_dim0(ix), static_cast<uint32_t>(h >> 32))),
                         to_float(owen_scramble(sobol_dim1(ix), static_cast<uint32_t>(mix64(h))))};
        REQUIRE(s.get1d() == want1);
        const Vec2 got = s.get2d();
        REQUIRE(got.x == want2.x);
        REQUIRE(got.y == want2.y);
    }
}
