#pragma once
// Display transforms: exposure, tone mapping operators and sRGB encoding. The same formulas
// are used by the viewer's fragment shader (shaders/) and by PNG output.
#include <cmath>
#include <optional>
#include <string>

#include "engine/math.h"

namespace ptcr {

enum class ToneMap { None, Reinhard, AcesFitted, PbrNeutral, Agx };

std::optional<ToneMap> parse_tonemap(const std::string& name);
const char* tonemap_name(ToneMap t);

/// Applies exposure (in EV: radiance * 2^ev) and the operator; the result is linear in [0, 1].
Vec3 apply_tonemap(const Vec3& radiance, float exposure_ev, ToneMap op);

/// The sRGB transfer function (linear [0,1] to encoded [0,1]).
inline float srgb_encode(float x) {
    x = glm::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}
inline float srgb_decode(float x) {
    x = glm::clamp(x, 0.0f, 1.0f);
    return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

}  // namespace ptcr
