// The BSDF albedo tables shipped as constants (renderer/materials/bsdf_tables_data.cpp) against
// the quadrature they were generated from: a lobe changed without regenerating them
// (scripts/gen-bsdf-tables.sh) fails here.
#include <catch2/catch.hpp>

#include <cmath>

#include "renderer/materials/bsdf_tables.h"
#include "renderer/materials/dielectric_tables.h"

using namespace ptcr;

namespace {
// Largest absolute difference between two tables of n floats.
double max_diff(const float* a, const float* b, int n) {
    double d = 0;
    for (int i = 0; i < n; ++i) d = std::fmax(d, std::fabs(double(a[i]) - double(b[i])));
    return d;
}
}  // namespace

TEST_CASE("The shipped BSDF tables match the quadrature", "[bsdf][tables]") {
    const BsdfTableData fresh = BsdfTables::compute();
    const BsdfTableData& shipped = bsdf_tables().data();
    constexpr int n2 = kBsdfTableSize * kBsdfTableSize;
    // The same code on the same kind of machine gives the same bits; 1e-6 leaves room for a
    // compiler that contracts differently, far below any table change that matters (1e-3).
    CHECK(max_diff(&fresh.a[0][0], &shipped.a[0][0], n2) < 1e-6);
    CHECK(max_diff(&fresh.b[0][0], &shipped.b[0][0], n2) < 1e-6);
    CHECK(max_diff(&fresh.sheen[0][0], &shipped.sheen[0][0], n2) < 1e-6);
    CHECK(max_diff(fresh.avg_a, shipped.avg_a, kBsdfTableSize) < 1e-6);
    CHECK(max_diff(fresh.avg_b, shipped.avg_b, kBsdfTableSize) < 1e-6);
    // Not all zero (a placeholder file would pass the lookups above only by accident).
    CHECK(shipped.a[kBsdfTableSize - 1][0] > 0.9f);
    CHECK(shipped.sheen[kBsdfTableSize / 2][kBsdfTableSize / 2] > 0.0f);
}

TEST_CASE("The shipped dielectric tables match the quadrature", "[bsdf][tables]") {
    const DielectricTableData fresh = DielectricTables::compute();
    const DielectricTableData& shipped = dielectric_tables().data();
    constexpr int N = kDielectricTableSize;
    CHECK(max_diff(&fresh.e_out[0][0][0], &shipped.e_out[0][0][0], N * N * N) < 1e-6);
    CHECK(max_diff(&fresh.e_in[0][0][0], &shipped.e_in[0][0][0], N * N * N) < 1e-6);
    CHECK(max_diff(&fresh.avg_e_out[0][0], &shipped.avg_e_out[0][0], N * N) < 1e-6);
    CHECK(max_diff(&fresh.avg_e_in[0][0], &shipped.avg_e_in[0][0], N * N) < 1e-6);
    CHECK(max_diff(&fresh.avg_t_out[0][0], &shipped.avg_t_out[0][0], N * N) < 1e-6);
    // Smooth interfaces keep everything; rough ones lose most from inside (rough total
    // internal reflection), which is what the compensation gives back.
    CHECK(shipped.e_out[8][0][8] == 1.0f);
    CHECK(shipped.e_in[8][N - 1][N - 1] < 0.6f);
    CHECK(shipped.e_out[8][N - 1][N - 1] > shipped.e_in[8][N - 1][N - 1]);
}
