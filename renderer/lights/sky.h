#pragma once
// The analytic daylight sky: single scattering in a spherical Rayleigh + Mie (aerosol) + ozone
// atmosphere, integrated numerically along each view ray (Nishita et al. 1993, with Bruneton's
// 2017 coefficients and transmittance parametrization). Turbidity sets the aerosol amount
// with Preetham's Angstrom formula: beta = 0.04608 T - 0.04586, tau(lambda) = beta lambda^-1.3.
// Multiple scattering is added with Hillaire's (2020) isotropic approximation: a small table
// Psi_ms(h, mu_sun) of second-order light times 1 / (1 - f_ms), baked with the model.
// Radiance is computed at three wavelengths (680, 550, 440 nm) taken as linear sRGB R, G, B,
// for a white sun of unit irradiance at the top of the atmosphere. Below the horizon is a
// Lambertian ground of the given albedo lit by the transmitted sun and the sky.
#include <vector>

#include "engine/math.h"
#include "engine/scene_desc.h"
#include "renderer/lights/environment.h"

namespace ptcr {

class SkyModel {
public:
    /// `multiple_scattering` false skips baking the multiple-scattering table (enough for
    /// sun_transmittance).
    explicit SkyModel(float turbidity, Vec3 ground_albedo = Vec3(0.3f), bool multiple_scattering = true);
    /// Transmittance from the ground to space along unit direction `d` (0 below the horizon).
    Vec3 sun_transmittance(const Vec3& d) const;
    /// Sky radiance along unit view direction `view` (upper hemisphere) for the sun in unit
    /// direction `sun`, per unit solar irradiance at the top of the atmosphere.
    Vec3 radiance(const Vec3& view, const Vec3& sun) const;

private:
    Vec3 transmittance_to_top(double r, double mu) const;  // LUT lookup
    Vec3 optical_depth_to_top(double r, double mu, int steps) const;
    Vec3 multiple_scattering(double r, double mu_s) const;  // Psi_ms lookup
    void bake_multiple_scattering(Vec3 ground_albedo);
    Vec3 beta_mie_ext_, beta_mie_sca_;
    std::vector<Vec3> lut_;  // kLutMu x kLutR
    std::vector<Vec3> ms_;   // kMsMu x kMsR
};

/// The sky (background tint x intensity) for the sun of `sun` (its direction and, as the
/// solar irradiance above the atmosphere, its `irradiance`), tabulated as an environment.
EnvironmentMap bake_sky(const BackgroundDesc& bg, const SunDesc& sun, int width = 512, int height = 256);

/// The sun's irradiance at the ground for a Sky background with `from_sky`: irradiance x
/// colour x atmospheric transmittance; zero below the horizon.
Vec3 sky_sun_irradiance(const BackgroundDesc& bg, const SunDesc& sun);

}  // namespace ptcr
