#include "renderer/materials/bsdf_tables.h"

#include <algorithm>
#include <cmath>

#include "renderer/materials/lobes.h"

namespace ptcr {

namespace {
// Table coordinates: entry i covers value i / (kSize - 1).
float coord(int i) { return static_cast<float>(i) / static_cast<float>(BsdfTables::kSize - 1); }
}  // namespace

BsdfTableData BsdfTables::compute() {
    BsdfTableData d{};
    auto& a_ = d.a;
    auto& b_ = d.b;
    auto& sheen_ = d.sheen;
    auto& avg_a_ = d.avg_a;
    auto& avg_b_ = d.avg_b;
    constexpr int kStrata = 48;  // kStrata^2 stratified samples per entry
    for (int ri = 0; ri < kSize; ++ri) {
        const float r = coord(ri);
        const GgxDistribution dist(r * r);
        for (int mi = 0; mi < kSize; ++mi) {
            const float mu = std::max(coord(mi), 1e-3f);
            const Vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
            double a = 0, b = 0, sh = 0;
            for (int i = 0; i < kStrata; ++i)
                for (int j = 0; j < kStrata; ++j) {
                    Vec2 u((static_cast<float>(i) + 0.5f) / kStrata, (static_cast<float>(j) + 0.5f) / kStrata);
                    if (dist.effectively_smooth()) {
                        // Mirror: the albedo is the Fresnel term at wo itself.
                        float m = 1.0f - mu;
                        float m5 = m * m * m * m * m;
                        a += double(1.0f - m5);
                        b += double(m5);
                    } else {
                        // VNDF sampling: the weight of a sample is G2 / G1(wo).
                        Vec3 wm = dist.sample_visible(wo, u);
                        Vec3 wi = reflect(wo, wm);
                        if (wi.z > 0) {
                            double w = double(dist.g(wo, wi) / dist.g1(wo));
                            float m = std::clamp(1.0f - glm::dot(wo, wm), 0.0f, 1.0f);
                            double m5 = double(m * m * m * m * m);
                            a += w * (1.0 - m5);
                            b += w * m5;
                        }
                    }
                    // Sheen: cosine-sampled directional albedo of the colour-1 lobe.
                    Vec3 wi_c = sample_cosine_hemisphere(u);
                    if (wi_c.z > 0) sh += double(sheen_brdf(r, wo, wi_c)) * M_PI;
                }
            const double n = double(kStrata) * kStrata;
            a_[mi][ri] = static_cast<float>(a / n);
            b_[mi][ri] = static_cast<float>(b / n);
            sheen_[mi][ri] = static_cast<float>(std::min(1.0, sh / n));
        }
        // Cosine-weighted averages: E_avg = 2 * integral of E(mu) mu dmu (trapezoid rule).
        double sa = 0, sb = 0;
        for (int mi = 0; mi + 1 < kSize; ++mi) {
            double m0 = coord(mi), m1 = coord(mi + 1), dm = m1 - m0;
            sa += 0.5 * dm * (double(a_[mi][ri]) * m0 + double(a_[mi + 1][ri]) * m1);
            sb += 0.5 * dm * (double(b_[mi][ri]) * m0 + double(b_[mi + 1][ri]) * m1);
        }
        avg_a_[ri] = static_cast<float>(2.0 * sa);
        avg_b_[ri] = static_cast<float>(2.0 * sb);
    }
    return d;
}

float BsdfTables::lookup(const float (&t)[kSize][kSize], float mu, float r) {
    float x = std::clamp(mu, 0.0f, 1.0f) * (kSize - 1), y = std::clamp(r, 0.0f, 1.0f) * (kSize - 1);
    int x0 = std::min(static_cast<int>(x), kSize - 2), y0 = std::min(static_cast<int>(y), kSize - 2);
    float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    float v0 = glm::mix(t[x0][y0], t[x0 + 1][y0], fx), v1 = glm::mix(t[x0][y0 + 1], t[x0 + 1][y0 + 1], fx);
    return glm::mix(v0, v1, fy);
}

float BsdfTables::lookup1(const float (&t)[kSize], float r) {
    float y = std::clamp(r, 0.0f, 1.0f) * (kSize - 1);
    int y0 = std::min(static_cast<int>(y), kSize - 2);
    return glm::mix(t[y0], t[y0 + 1], y - static_cast<float>(y0));
}

const BsdfTables& bsdf_tables() {
    static const BsdfTables tables(kShippedBsdfTables);
    return tables;
}

}  // namespace ptcr
