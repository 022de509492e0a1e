#include "renderer/materials/dielectric_tables.h"

#include <algorithm>
#include <cmath>

#include "renderer/materials/lobes.h"

namespace ptcr {

namespace {
constexpr int N = kDielectricTableSize;
float coord(int i) { return static_cast<float>(i) / static_cast<float>(N - 1); }
// eta from its table coordinate x = (eta - 1) / (eta + 1) = 0.5 i / (N - 1).
float eta_at(int i) {
    const float x = 0.5f * coord(i);
    return (1.0f + x) / (1.0f - x);
}

// Trilinear lookup in t[eta][r][mu] at continuous indices.
float lookup3(const float (&t)[N][N][N], float fe, float fr, float fm) {
    const int e0 = std::min(static_cast<int>(fe), N - 2), r0 = std::min(static_cast<int>(fr), N - 2),
              m0 = std::min(static_cast<int>(fm), N - 2);
    const float de = fe - static_cast<float>(e0), dr = fr - static_cast<float>(r0), dm = fm - static_cast<float>(m0);
    auto bilerp = [&](int e) {
        const float v0 = glm::mix(t[e][r0][m0], t[e][r0][m0 + 1], dm);
        const float v1 = glm::mix(t[e][r0 + 1][m0], t[e][r0 + 1][m0 + 1], dm);
        return glm::mix(v0, v1, dr);
    };
    return glm::mix(bilerp(e0), bilerp(e0 + 1), de);
}
float lookup2(const float (&t)[N][N], float fe, float fr) {
    const int e0 = std::min(static_cast<int>(fe), N - 2), r0 = std::min(static_cast<int>(fr), N - 2);
    const float de = fe - static_cast<float>(e0), dr = fr - static_cast<float>(r0);
    return glm::mix(glm::mix(t[e0][r0], t[e0][r0 + 1], dr), glm::mix(t[e0 + 1][r0], t[e0 + 1][r0 + 1], dr), de);
}
// Continuous table indices of eta >= 1 and r.
float eta_index(float eta) { return std::clamp((eta - 1.0f) / (eta + 1.0f) * 2.0f, 0.0f, 1.0f) * (N - 1); }
float r_index(float r) { return std::clamp(r, 0.0f, 1.0f) * (N - 1); }
}  // namespace

DielectricTableData DielectricTables::compute() {
    DielectricTableData d{};
    constexpr int kStrata = 32;  // kStrata^2 samples per entry
    for (int ei = 0; ei < N; ++ei) {
        const float eta = eta_at(ei);
        for (int ri = 0; ri < N; ++ri) {
            const float r = coord(ri);
            const DielectricLobe lobe{GgxDistribution(r * r), eta};  // single scattering only
            double t_sum = 0.0;
            for (int side = 0; side < 2; ++side) {
                for (int mi = 0; mi < N; ++mi) {
                    const float mu = std::max(coord(mi), 1e-3f);
                    const Vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, side ? -mu : mu);
                    double e = 0.0, t = 0.0;
                    if (ei == 0 || lobe.dist.effectively_smooth()) {
                        // Smooth or index-matched: R + T = 1 exactly.
                        e = 1.0;
                        t = ei == 0 ? 1.0 : 1.0 - double(fresnel_dielectric(wo.z, eta));
                    } else {
                        for (int k = 0; k < kStrata * kStrata; ++k) {
                            const Vec2 u((static_cast<float>(k % kStrata) + 0.5f) / kStrata,
                                         (static_cast<float>(k / kStrata) + 0.5f) / kStrata);
                            const double g = std::fmod(0.5 + 0.6180339887498949 * k, 1.0);  // R or T
                            auto s = lobe.sample(wo, u, static_cast<float>(g));
                            if (!s || !(s->pdf > 0.0f)) continue;
                            // Energy, not radiance: undo the eta^2 compression of transmission.
                            double w = double(s->f.x) * std::fabs(double(s->wi.z)) / double(s->pdf);
                            if (s->transmission) w *= double(s->eta) * double(s->eta);
                            e += w;
                            if (s->transmission) t += w;
                        }
                        e /= double(kStrata * kStrata);
                        t /= double(kStrata * kStrata);
                    }
                    (side ? d.e_in : d.e_out)[ei][ri][mi] = static_cast<float>(std::min(e, 1.0));
                    if (side == 0) {  // the trapezoid rule of avg_t_out, as below
                        const double wgt = (mi == 0 || mi == N - 1) ? 0.5 : 1.0;
                        t_sum += wgt / (N - 1) * t * double(coord(mi));
                    }
                }
            }
            // Cosine-weighted averages: E_avg = 2 * integral of E(mu) mu dmu (trapezoid rule).
            double so = 0, si = 0;
            for (int mi = 0; mi < N; ++mi) {
                const double m = coord(mi), dm = 1.0 / (N - 1), wgt = (mi == 0 || mi == N - 1) ? 0.5 : 1.0;
                so += wgt * dm * double(d.e_out[ei][ri][mi]) * m;
                si += wgt * dm * double(d.e_in[ei][ri][mi]) * m;
            }
            d.avg_e_out[ei][ri] = static_cast<float>(2.0 * so);
            d.avg_e_in[ei][ri] = static_cast<float>(2.0 * si);
            d.avg_t_out[ei][ri] = static_cast<float>(2.0 * t_sum);
        }
    }
    return d;
}

float DielectricTables::albedo(bool inside, float mu, float r, float eta) const {
    if (eta < 1.0f) {
        eta = 1.0f / eta;
        inside = !inside;
    }
    return lookup3(inside ? d_.e_in : d_.e_out, eta_index(eta), r_index(r),
                   std::clamp(mu, 0.0f, 1.0f) * (N - 1));
}

DielectricMs DielectricTables::ms_lobe(float r, float eta) const {
    DielectricMs ms;
    ms.r = r;
    ms.eta = eta;
    // In the frame where side A has the lower index (A = outside unless eta < 1).
    const bool swap = eta < 1.0f;
    const float n = swap ? 1.0f / eta : eta, n2 = n * n;
    const float fe = eta_index(n), fr = r_index(r);
    const float ga = kPi * (1.0f - lookup2(d_.avg_e_out, fe, fr));
    const float gb = kPi * (1.0f - lookup2(d_.avg_e_in, fe, fr));
    if (!(ga > 1e-5f) || !(gb > 1e-5f) || !std::isfinite(n)) return ms;
    const float avg_e = lookup2(d_.avg_e_out, fe, fr);
    const float x = std::clamp(lookup2(d_.avg_t_out, fe, fr) / std::max(avg_e, 1e-6f), 0.0f, 1.0f);
    // Symmetric parts a (A-A), b (B-B), c (A-B) with energy a ga + n^2 c gb = 1 from A and
    // n^2 b gb + c ga = 1 from B; A transmits the share x of the single-scattering light when
    // B can take it (b >= 0).
    const float c = std::min(x / (n2 * gb), 1.0f / ga);
    const float a = (1.0f - n2 * c * gb) / ga;
    const float b = std::max(0.0f, (1.0f - c * ga) / (n2 * gb));
    // Radiance form: transmission into B is compressed by 1 / n^2.
    const float refl_a = a, refl_b = n2 * b, trans_ab = c, trans_ba = n2 * c;
    const float p_refl_a = std::clamp(a * ga, 0.0f, 1.0f), p_refl_b = std::clamp(n2 * b * gb, 0.0f, 1.0f);
    ms.on = true;
    if (!swap) {
        ms.refl_out = refl_a, ms.refl_in = refl_b, ms.trans_oi = trans_ab, ms.trans_io = trans_ba;
        ms.p_refl_out = p_refl_a, ms.p_refl_in = p_refl_b;
    } else {
        ms.refl_out = refl_b, ms.refl_in = refl_a, ms.trans_oi = trans_ba, ms.trans_io = trans_ab;
        ms.p_refl_out = p_refl_b, ms.p_refl_in = p_refl_a;
    }
    return ms;
}

const DielectricTables& dielectric_tables() {
    static const DielectricTables tables(kShippedDielectricTables);
    return tables;
}

}  // namespace ptcr
