#include "renderer/lights/sky.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {
constexpr double kR = 6360e3, kRa = 6420e3;  // ground and top of the atmosphere, metres
constexpr double kHR = 8000.0, kHM = 1200.0;  // scale heights
const Vec3 kBetaR(5.802e-6f, 13.558e-6f, 33.1e-6f);   // Rayleigh scattering at 680/550/440 nm
const Vec3 kBetaO(0.650e-6f, 1.881e-6f, 0.085e-6f);   // ozone absorption (tent 10..40 km)
constexpr float kMieG = 0.76f, kMieAlbedo = 0.9f;
constexpr int kLutMu = 256, kLutR = 64, kViewSteps = 40, kMsMu = 32, kMsR = 32;
const double kH = std::sqrt(kRa * kRa - kR * kR);

struct Density { double r, m, o; };
Density density(double h) {
    return {std::exp(-h / kHR), std::exp(-h / kHM), std::max(0.0, 1.0 - std::fabs(h - 25e3) / 15e3)};
}
double dist_to_top(double r, double mu) {
    return std::max(0.0, -r * mu + std::sqrt(std::max(0.0, r * r * (mu * mu - 1.0) + kRa * kRa)));
}
bool hits_ground(double r, double mu) { return mu < 0.0 && r * r * (mu * mu - 1.0) + kR * kR >= 0.0; }
float rayleigh_phase(float nu) { return 3.0f / (16.0f * kPi) * (1.0f + nu * nu); }
float mie_phase(float nu) {  // Cornette-Shanks
    const float g = kMieG, k = 3.0f / (8.0f * kPi) * (1.0f - g * g) / (2.0f + g * g);
    return k * (1.0f + nu * nu) / std::pow(1.0f + g * g - 2.0f * g * nu, 1.5f);
}
}  // namespace

SkyModel::SkyModel(float turbidity, Vec3 ground_albedo, bool multiple_scattering) {
    const float t = std::clamp(std::isfinite(turbidity) ? turbidity : 3.0f, 1.0f, 20.0f);
    const double beta = std::max(0.0, 0.04608 * double(t) - 0.04586);
    const double lambda[3] = {0.680, 0.550, 0.440};
    for (int c = 0; c < 3; ++c) {
        // Vertical optical depth beta lambda^-1.3, spread over the aerosol scale height.
        beta_mie_ext_[c] = static_cast<float>(beta * std::pow(lambda[c], -1.3) / kHM);
    }
    beta_mie_sca_ = beta_mie_ext_ * kMieAlbedo;
    lut_.resize(size_t(kLutMu) * kLutR);
    for (int j = 0; j < kLutR; ++j)
        for (int i = 0; i < kLutMu; ++i) {
            // Bruneton's parametrization: x_r = rho / H, x_mu along [d_min, d_max].
            double xr = double(j) / (kLutR - 1), xm = double(i) / (kLutMu - 1);
            double rho = kH * xr, r = std::sqrt(rho * rho + kR * kR);
            double dmin = kRa - r, dmax = rho + kH, d = dmin + xm * (dmax - dmin);
            double mu = d == 0.0 ? 1.0 : (kH * kH - rho * rho - d * d) / (2.0 * r * d);
            mu = std::clamp(mu, -1.0, 1.0);
            lut_[size_t(j) * kLutMu + size_t(i)] = glm::exp(-optical_depth_to_top(r, mu, 64));
        }
    if (multiple_scattering) bake_multiple_scattering(ground_albedo);
    else ms_.assign(size_t(kMsMu) * kMsR, Vec3(0.0f));
}

// Hillaire 2020, section 5.5: at each (height, sun cosine), light scattered twice with an
// isotropic phase (L2) and the fraction f_ms re-scattered; Psi = L2 / (1 - f_ms) sums all
// orders >= 2. Per unit solar irradiance at the top of the atmosphere.
void SkyModel::bake_multiple_scattering(Vec3 ground_albedo) {
    ms_.assign(size_t(kMsMu) * kMsR, Vec3(0.0f));
    const int kDirs = 64, kSteps = 20;
    const float pu = 1.0f / (4.0f * kPi);
    for (int j = 0; j < kMsR; ++j)
        for (int i = 0; i < kMsMu; ++i) {
            const double r = kR + 1.0 + (kRa - kR - 2.0) * (double(j) / (kMsR - 1));
            const double mu_s = -1.0 + 2.0 * double(i) / (kMsMu - 1);
            const Vec3 sun(float(std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s))), float(mu_s), 0.0f);
            Vec3 l2(0.0f), fms(0.0f);
            for (int k = 0; k < kDirs; ++k) {
                // Fibonacci sphere directions (uniform, deterministic).
                const double z = 1.0 - (2.0 * k + 1.0) / kDirs, phi = k * 2.399963229728653;
                const double sr = std::sqrt(std::max(0.0, 1.0 - z * z));
                const Vec3 w(float(sr * std::cos(phi)), float(z), float(sr * std::sin(phi)));
                const double mu = double(w.y);
                const bool ground = hits_ground(r, mu);
                const double len = ground ? -r * mu - std::sqrt(std::max(0.0, r * r * (mu * mu - 1.0) + kR * kR))
                                          : dist_to_top(r, mu);
                const double dt = len / kSteps;
                Vec3 depth(0.0f), tr(1.0f);
                for (int n = 0; n < kSteps; ++n) {
                    const double t = (n + 0.5) * dt;
                    const double rp = std::sqrt(r * r + t * t + 2.0 * r * mu * t);
                    const Density de = density(rp - kR);
                    const Vec3 ext = kBetaR * float(de.r) + beta_mie_ext_ * float(de.m) + kBetaO * float(de.o);
                    const Vec3 sca = kBetaR * float(de.r) + beta_mie_sca_ * float(de.m);
                    tr = glm::exp(-(depth + ext * float(0.5 * dt)));
                    depth += ext * float(dt);
                    const Vec3 pos(float(double(w.x) * t), float(r + double(w.y) * t), float(double(w.z) * t));
                    const double mus_p = double(glm::dot(pos, sun)) / rp;
                    const Vec3 ts = transmittance_to_top(rp, std::clamp(mus_p, -1.0, 1.0));
                    l2 += tr * sca * ts * (pu * float(dt));
                    fms += tr * sca * float(dt);
                }
                if (ground) {  // the lit ground, Lambertian
                    const Vec3 tg = glm::exp(-depth);
                    const Vec3 pg(float(double(w.x) * len), float(r + double(w.y) * len), float(double(w.z) * len));
                    const double mus_g = double(glm::dot(pg, sun)) / kR;
                    l2 += tg * transmittance_to_top(kR, mus_g) * float(std::max(0.0, mus_g)) * ground_albedo * kInvPi;
                }
            }
            const float dw = 4.0f * kPi / kDirs;
            l2 *= dw * pu;  // integrated over directions with the isotropic phase
            fms *= dw * pu;
            ms_[size_t(j) * kMsMu + size_t(i)] = l2 / glm::max(Vec3(1.0f) - fms, Vec3(1e-3f));
        }
}

Vec3 SkyModel::multiple_scattering(double r, double mu_s) const {
    double fx = std::clamp((mu_s + 1.0) / 2.0, 0.0, 1.0) * (kMsMu - 1);
    double fy = std::clamp((r - kR - 1.0) / (kRa - kR - 2.0), 0.0, 1.0) * (kMsR - 1);
    int x0 = std::min(int(fx), kMsMu - 2), y0 = std::min(int(fy), kMsR - 2);
    float tx = float(fx - x0), ty = float(fy - y0);
    auto at = [&](int x, int y) { return ms_[size_t(y) * kMsMu + size_t(x)]; };
    return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) + ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

Vec3 SkyModel::optical_depth_to_top(double r, double mu, int steps) const {
    const double len = dist_to_top(r, mu), dt = len / steps;
    double dr = 0, dm = 0, dO = 0;
    for (int k = 0; k < steps; ++k) {
        double t = (k + 0.5) * dt;
        double h = std::sqrt(r * r + t * t + 2.0 * r * mu * t) - kR;
        Density de = density(h);
        dr += de.r; dm += de.m; dO += de.o;
    }
    return kBetaR * float(dr * dt) + beta_mie_ext_ * float(dm * dt) + kBetaO * float(dO * dt);
}

Vec3 SkyModel::transmittance_to_top(double r, double mu) const {
    if (hits_ground(r, mu)) return Vec3(0.0f);
    r = std::clamp(r, kR, kRa);
    double rho = std::sqrt(std::max(0.0, r * r - kR * kR));
    double d = dist_to_top(r, mu), dmin = kRa - r, dmax = rho + kH;
    double xm = dmax > dmin ? (d - dmin) / (dmax - dmin) : 0.0, xr = rho / kH;
    double fx = std::clamp(xm, 0.0, 1.0) * (kLutMu - 1), fy = std::clamp(xr, 0.0, 1.0) * (kLutR - 1);
    int x0 = std::min(int(fx), kLutMu - 2), y0 = std::min(int(fy), kLutR - 2);
    float tx = float(fx - x0), ty = float(fy - y0);
    auto at = [&](int x, int y) { return lut_[size_t(y) * kLutMu + size_t(x)]; };
    return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) + ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

Vec3 SkyModel::sun_transmittance(const Vec3& d) const {
    if (!(d.y >= 0.0f)) return Vec3(0.0f);
    return glm::exp(-optical_depth_to_top(kR + 1.0, double(d.y), 256));
}

Vec3 SkyModel::radiance(const Vec3& view, const Vec3& sun) const {
    const double r0 = kR + 1.0, mu = std::max(double(view.y), 0.0);
    const double len = dist_to_top(r0, mu);
    const float nu = glm::dot(view, sun);
    Vec3 sum_r(0.0f), sum_m(0.0f), sum_ms(0.0f);
    double depth_r = 0, depth_m = 0, depth_o = 0, prev_t = 0;
    Density prev = density(r0 - kR);
    for (int k = 1; k <= kViewSteps; ++k) {
        // Steps grow quadratically: dense near the ground, where the air is.
        double s = double(k) / kViewSteps, t = len * s * s, dt = t - prev_t;
        double h = std::sqrt(r0 * r0 + t * t + 2.0 * r0 * mu * t) - kR;
        Density de = density(h);
        depth_r += 0.5 * (de.r + prev.r) * dt;
        depth_m += 0.5 * (de.m + prev.m) * dt;
        depth_o += 0.5 * (de.o + prev.o) * dt;
        Vec3 tv = glm::exp(-(kBetaR * float(depth_r) + beta_mie_ext_ * float(depth_m) + kBetaO * float(depth_o)));
        // The sun as seen from the sample point (zero in the planet's shadow).
        double rp = h + kR;
        Vec3 pos(float(double(view.x) * t), float(r0 + double(view.y) * t), float(double(view.z) * t));
        double mu_s = double(glm::dot(pos, sun)) / rp;
        Vec3 ts = transmittance_to_top(rp, std::clamp(mu_s, -1.0, 1.0));
        Vec3 w = tv * ts * float(dt);
        sum_r += w * float(de.r);
        sum_m += w * float(de.m);
        sum_ms += tv * multiple_scattering(rp, mu_s) * (kBetaR * float(de.r) + beta_mie_sca_ * float(de.m)) * float(dt);
        prev = de;
        prev_t = t;
    }
    return sum_r * kBetaR * rayleigh_phase(nu) + sum_m * beta_mie_sca_ * mie_phase(nu) + sum_ms;
}

Vec3 sky_sun_irradiance(const BackgroundDesc& bg, const SunDesc& sun) {
    SkyModel model(bg.turbidity, Vec3(0.3f), false);
    return model.sun_transmittance(sun_direction(sun)) * sun.color * std::max(0.0f, sun.irradiance);
}

EnvironmentMap bake_sky(const BackgroundDesc& bg, const SunDesc& sun, int width, int height) {
    Vec3 albedo = glm::clamp(bg.ground_albedo, Vec3(0.0f), Vec3(1.0f));
    if (!is_finite(albedo)) albedo = Vec3(0.3f);
    SkyModel model(bg.turbidity, albedo);
    const Vec3 sd = sun_direction(sun);
    const float e0 = std::isfinite(sun.irradiance) ? std::max(0.0f, sun.irradiance) : 0.0f;
    // The table is in the sky's own frame; rotation_deg turns it (and so the sun used here is
    // the sun direction rotated back).
    const double rr = glm::radians(double(bg.rotation_deg));
    const float c = float(std::cos(rr)), s = float(std::sin(rr));
    const Vec3 sun_local(c * sd.x - s * sd.z, sd.y, s * sd.x + c * sd.z);
    std::vector<Vec3> t(size_t(width) * size_t(height), Vec3(0.0f));
    const int horizon = height / 2;  // rows at or below the horizon (centres below it) are ground
#pragma omp parallel for schedule(dynamic, 4)
    for (int y = 0; y < horizon; ++y)
        for (int x = 0; x < width; ++x) {
            Vec3 d = EnvironmentMap::uv_to_dir({(float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height)});
            t[size_t(y) * size_t(width) + size_t(x)] = model.radiance(glm::normalize(d), sun_local) * e0;
        }
    // Ground: Lambertian, lit by the transmitted sun and by the sky's irradiance.
    double e_sky[3] = {0, 0, 0};
    for (int y = 0; y < horizon; ++y) {
        double th = M_PI * (y + 0.5) / height;
        double w = std::cos(th) * std::sin(th) * (M_PI / height) * (2.0 * M_PI / width);
        for (int x = 0; x < width; ++x)
            for (int k = 0; k < 3; ++k) e_sky[k] += double(t[size_t(y) * size_t(width) + size_t(x)][k]) * w;
    }
    Vec3 e_ground = model.sun_transmittance(sun_local) * e0 * std::max(0.0f, sun_local.y) +
                    Vec3(float(e_sky[0]), float(e_sky[1]), float(e_sky[2]));
    const Vec3 ground = albedo * e_ground * kInvPi;
    for (int y = horizon; y < height; ++y)
        for (int x = 0; x < width; ++x) t[size_t(y) * size_t(width) + size_t(x)] = ground;
    const float k = std::isfinite(bg.intensity) ? std::max(0.0f, bg.intensity) : 0.0f;
    return EnvironmentMap(std::move(t), width, height, bg.color * k, bg.rotation_deg);
}

}  // namespace ptcr
