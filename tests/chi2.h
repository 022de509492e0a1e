#pragma once
// Chi-square goodness-of-fit of a direction sampler against its pdf (in the manner of
// pbrt-v4's and Mitsuba 3's tests): directions are binned on a (cos theta, phi) grid, expected
// counts come from integrating the pdf over each cell, cells with small expectations are
// pooled, and the statistic is turned into a p-value.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/math.h"

namespace ptcr::test {

/// Regularized upper incomplete gamma Q(a, x) (Numerical Recipes: series / continued fraction).
inline double gamma_q(double a, double x) {
    if (x <= 0) return 1.0;
    double gln = std::lgamma(a);
    if (x < a + 1) {
        double ap = a, sum = 1.0 / a, del = sum;
        for (int n = 0; n < 10000; ++n) {
            ap += 1;
            del *= x / ap;
            sum += del;
            if (std::fabs(del) < std::fabs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::fabs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::fabs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        double del = d * c;
        h *= del;
        if (std::fabs(del - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

struct Chi2Result {
    bool passed = false;
    double p_value = 0.0;
    double pdf_integral = 0.0;
    std::string message;
};

struct Chi2Options {
    int theta_res = 16, phi_res = 32;
    int samples = 400000;
    int substeps = 8;             ///< per cell and axis, for integrating the pdf
    double significance = 0.01;   ///< before the Sidak correction
    int num_tests = 1;            ///< number of tests in the family (Sidak correction)
    /// The grid covers cos(theta) in [z_min, 1] around `axis`: zooms in on narrow lobes.
    /// Samples below z_min land in one extra cell expected to hold the remaining probability.
    double z_min = -1.0;
    /// Samples whose pdf evaluates to zero fail the test beyond this fraction.
    double max_zero_pdf_fraction = 1e-5;
    Vec3 axis{0.0f, 0.0f, 1.0f};
};

/// `sample(i)` returns a unit direction (or nothing when the sampler fails); `pdf(w)` its
/// solid-angle density.
inline Chi2Result chi2_test(const std::function<std::optional<Vec3>(int)>& sample,
                            const std::function<double(const Vec3&)>& pdf, const Chi2Options& o) {
    const int nt = o.theta_res, np = o.phi_res, cells = nt * np + 1;
    std::vector<double> observed(cells, 0.0), expected(cells, 0.0);
    const double zr = 1.0 - o.z_min;
    const Vec3 ax = glm::normalize(o.axis);
    // An orthonormal frame around the axis.
    const Vec3 t0 = glm::normalize(std::fabs(ax.x) > 0.5f ? glm::cross(ax, Vec3(0, 1, 0)) : glm::cross(ax, Vec3(1, 0, 0)));
    const Vec3 t1 = glm::cross(ax, t0);
    auto cell_of = [&](const Vec3& w_world) {
        Vec3 w(glm::dot(w_world, t0), glm::dot(w_world, t1), glm::dot(w_world, ax));
        double z = glm::clamp(double(w.z), -1.0, 1.0);
        if (z < o.z_min) return nt * np;
        int t = std::min(nt - 1, static_cast<int>((1.0 - z) / zr * nt));
        double phi = std::atan2(double(w.y), double(w.x));
        if (phi < 0) phi += 2 * M_PI;
        int p = std::min(np - 1, static_cast<int>(phi / (2 * M_PI) * np));
        return t * np + p;
    };
    int failures = 0, zero_pdf = 0;
    for (int i = 0; i < o.samples; ++i) {
        auto w = sample(i);
        if (!w) { ++failures; continue; }
        if (!(pdf(*w) > 0.0)) ++zero_pdf;
        observed[static_cast<size_t>(cell_of(*w))] += 1.0;
    }
    // Integrate the pdf over each cell (uniform in z = cos theta and phi: dA = dz dphi).
    double total = 0.0;
    const double dz = zr / nt, dphi = 2 * M_PI / np;
    // Each cell is integrated with substeps uniform in theta (weighted by sin theta), which
    // resolves narrow peaks at the pole far better than steps uniform in z.
    const int sub_t = 2 * o.substeps;
    for (int t = 0; t < nt; ++t) {
        const double z_hi = 1.0 - t * dz, z_lo = 1.0 - (t + 1) * dz;
        const double th0 = std::acos(std::clamp(z_hi, -1.0, 1.0)), th1 = std::acos(std::clamp(z_lo, -1.0, 1.0));
        const double dth = (th1 - th0) / sub_t;
        for (int p = 0; p < np; ++p) {
            double acc = 0.0;
            for (int a = 0; a < sub_t; ++a) {
                const double th = th0 + (a + 0.5) * dth;
                const double z = std::cos(th), r = std::sin(th);
                for (int b = 0; b < o.substeps; ++b) {
                    double phi = (p + (b + 0.5) / o.substeps) * dphi;
                    Vec3 local(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
                    acc += pdf(local.x * t0 + local.y * t1 + local.z * ax) * r;
                }
            }
            double integral = acc * dth * (dphi / o.substeps);
            expected[static_cast<size_t>(t * np + p)] = integral * o.samples;
            total += integral;
        }
    }
    // The rest of the sphere, outside the zoomed cone, integrated on its own coarser grid.
    if (o.z_min > -1.0) {
        const int rz = 128, rp = 64;
        const double rdz = (o.z_min + 1.0) / rz, rdp = 2 * M_PI / rp;
        double acc = 0.0;
        for (int a = 0; a < rz; ++a)
            for (int b = 0; b < rp; ++b) {
                double z = o.z_min - (a + 0.5) * rdz, phi = (b + 0.5) * rdp;
                double r = std::sqrt(std::max(0.0, 1 - z * z));
                Vec3 local(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
                acc += pdf(local.x * t0 + local.y * t1 + local.z * ax);
            }
        double rest = acc * rdz * rdp;
        expected[static_cast<size_t>(nt * np)] = rest * o.samples;
        total += rest;
    }
    Chi2Result res;
    res.pdf_integral = total;
    // Samples where the pdf is zero are a hard failure (a few in 10^6 may land exactly on a
    // light's silhouette, where the ray cast that evaluates the pdf can round off the edge).
    if (zero_pdf > o.max_zero_pdf_fraction * o.samples) {
        res.message = std::to_string(zero_pdf) + " samples where the pdf is zero";
        return res;
    }
    // Pool small cells (sorted by expectation) until each pooled cell expects >= 5.
    std::vector<int> order(cells);
    for (int i = 0; i < cells; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
    double chsq = 0.0, pool_e = 0.0, pool_o = 0.0;
    int dof = 0;
    for (int i : order) {
        if (expected[i] == 0.0 && observed[i] == 0.0) continue;
        if (expected[i] < 5.0) {
            pool_e += expected[i];
            pool_o += observed[i];
            if (pool_e < 5.0) continue;
            chsq += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
            pool_e = pool_o = 0.0;
            ++dof;
            continue;
        }
        double d = observed[i] - expected[i];
        chsq += d * d / expected[i];
        ++dof;
    }
    if (pool_e > 0) {
        chsq += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        ++dof;
    }
    dof -= 1;
    if (dof < 1) {
        res.message = "too few degrees of freedom";
        return res;
    }
    res.p_value = gamma_q(dof / 2.0, chsq / 2.0);
    int worst = 0;
    double worst_d = -1;
    for (int c = 0; c < cells; ++c) {
        double d = expected[c] > 0 ? (observed[c] - expected[c]) * (observed[c] - expected[c]) / expected[c] : observed[c];
        if (d > worst_d) { worst_d = d; worst = c; }
    }
    std::string worst_s = " worst cell " + std::to_string(worst) + " observed " + std::to_string(observed[worst]) +
                          " expected " + std::to_string(expected[worst]);
    double alpha = 1.0 - std::pow(1.0 - o.significance, 1.0 / o.num_tests);
    res.passed = res.p_value >= alpha && failures < o.samples / 2 + 1;
    res.message = "chi2 " + std::to_string(chsq) + " dof " + std::to_string(dof) + " p " +
                  std::to_string(res.p_value) + " (alpha " + std::to_string(alpha) + ")" + worst_s;
    return res;
}

}  // namespace ptcr::test
