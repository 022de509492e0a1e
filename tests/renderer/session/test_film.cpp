// Film accumulation stays exact over a million samples and its variance estimate is right.
#include <catch2/catch.hpp>

#include "renderer/session/film.h"
#include "test_util.h"

using namespace ptcr;

TEST_CASE("Film mean is exact over 10^6 samples (no float drift)", "[film]") {
    Film film(2, 1);
    const float v = 0.1f;
    const int N = 1000000;
    float naive = 0.0f;  // what a float running sum would give
    for (int i = 0; i < N; ++i) {
        film.add_sample(0, 0, Vec3(v, 3.0f * v, 1e-4f));
        film.add_sample(1, 0, Vec3((i % 2) ? 1.0f : 0.0f));
        naive += v;
    }
    Vec3d m = film.mean(0, 0);
    CHECK(std::fabs(m.x - double(v)) < 1e-12);
    CHECK(std::fabs(m.y - double(3.0f * v)) < 1e-12);
    CHECK(std::fabs(m.z - double(1e-4f)) < 1e-15);
    // The float sum drifts by far more: the film would fail this test if it summed in float.
    CHECK(std::fabs(double(naive) / N - double(v)) > 1e-5);
    REQUIRE(film.pixel(0, 0).count == static_cast<uint64_t>(N));
    CHECK(film.mean(1, 0).x == 0.5);
    // Variance of the mean of a fair 0/1 coin: 0.25 * n / (n - 1) / n.
    CHECK(film.variance_of_mean(1, 0, 0) == Approx(0.25 / (N - 1)).epsilon(1e-9));
    CHECK(film.variance_of_mean(0, 0, 0) < 1e-18);
}

TEST_CASE("Film variance estimate matches the sample variance of uniform noise", "[film]") {
    Film film(1, 1);
    test::Rng rng(1);
    const int N = 100000;
    for (int i = 0; i < N; ++i) film.add_sample(0, 0, Vec3(rng.uniform()));
    // Uniform [0,1): variance 1/12.
    CHECK(film.variance_of_mean(0, 0, 0) * N == Approx(1.0 / 12).epsilon(0.02));
    FilmSnapshot s;
    film.snapshot(s);
    REQUIRE(s.min_spp == static_cast<uint64_t>(N));
    CHECK(s.variance[0] * N == Approx(1.0 / 12).epsilon(0.02));  // luminance of grey = grey
    film.clear();
    film.snapshot(s);
    REQUIRE(s.min_spp == 0);
    REQUIRE(s.rgb[0] == 0.0f);
}
