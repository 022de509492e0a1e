#pragma once
// How the path tracer combines its two ways of finding light: sampling the BSDF (or phase
// function) and hitting an emitter, and next-event estimation (a shadow ray to a sampled light
// point). Every strategy is unbiased: for each direction the two weights sum to 1, except that
// delta lights, which BSDF sampling never hits, are always light-sampled with weight 1.
#include <cmath>

#include "renderer/sampling/sampling.h"

namespace ptcr {

enum class LightStrategy {
    Mis,       ///< NEE + BSDF sampling, power heuristic (the default)
    BsdfOnly,  ///< emitters only count when a BSDF-sampled path hits them (delta lights: NEE)
    NeeOnly,   ///< emitters only count through shadow rays (unsampled emitters: when hit)
    Mixture,   ///< NEE + BSDF sampling, balance heuristic: the multi-sample form of the
               ///< seed's 50/50 mixture pdf (both techniques, equal counts)
};

inline float balance_heuristic(float pdf_a, float pdf_b) {
    if (std::isinf(pdf_a)) return 1.0f;
    if (std::isinf(pdf_b)) return 0.0f;
    return (pdf_a + pdf_b) > 0.0f ? pdf_a / (pdf_a + pdf_b) : 0.0f;
}

/// Weight of an emitter reached by BSDF / phase sampling with density `pdf_bsdf`, where light
/// sampling would have produced the same direction with density `pdf_light`.
inline float bsdf_hit_weight(LightStrategy s, float pdf_bsdf, float pdf_light) {
    switch (s) {
        case LightStrategy::BsdfOnly: return 1.0f;
        case LightStrategy::NeeOnly: return 0.0f;
        case LightStrategy::Mixture: return balance_heuristic(pdf_bsdf, pdf_light);
        case LightStrategy::Mis: break;
    }
    return power_heuristic(pdf_bsdf, pdf_light);
}

/// Weight of a light sample with density `pdf_light` that the BSDF would sample with `pdf_bsdf`.
/// Zero means the shadow ray need not be traced.
inline float light_sample_weight(LightStrategy s, float pdf_light, float pdf_bsdf, bool delta) {
    if (delta) return 1.0f;
    switch (s) {
        case LightStrategy::BsdfOnly: return 0.0f;
        case LightStrategy::NeeOnly: return 1.0f;
        case LightStrategy::Mixture: return balance_heuristic(pdf_light, pdf_bsdf);
        case LightStrategy::Mis: break;
    }
    return power_heuristic(pdf_light, pdf_bsdf);
}

}  // namespace ptcr
