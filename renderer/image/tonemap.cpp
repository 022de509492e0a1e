#include "renderer/image/tonemap.h"

#include <algorithm>

namespace ptcr {

std::optional<ToneMap> parse_tonemap(const std::string& name) {
    if (name == "none" || name == "clamp") return ToneMap::None;
    if (name == "reinhard") return ToneMap::Reinhard;
    if (name == "aces") return ToneMap::AcesFitted;
    if (name == "neutral" || name == "pbr-neutral") return ToneMap::PbrNeutral;
    if (name == "agx") return ToneMap::Agx;
    return std::nullopt;
}

const char* tonemap_name(ToneMap t) {
    switch (t) {
        case ToneMap::None: return "none";
        case ToneMap::Reinhard: return "reinhard";
        case ToneMap::AcesFitted: return "aces";
        case ToneMap::PbrNeutral: return "neutral";
        case ToneMap::Agx: return "agx";
    }
    return "none";
}

namespace {

// Khronos PBR Neutral (https://github.com/KhronosGroup/ToneMapping, reference GLSL).
Vec3 pbr_neutral(Vec3 c) {
    const float start = 0.8f - 0.04f, desat = 0.15f;
    float x = std::min(c.x, std::min(c.y, c.z));
    float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    c -= offset;
    float peak = std::max(c.x, std::max(c.y, c.z));
    if (peak < start) return c;
    const float d = 1.0f - start;
    float new_peak = 1.0f - d * d / (peak + d - start);
    c *= new_peak / peak;
    float g = 1.0f - 1.0f / (desat * (peak - new_peak) + 1.0f);
    return glm::mix(c, Vec3(new_peak), g);
}

// ACES filmic fit by Stephen Hill (sRGB -> ACES AP1 RRT+ODT fit -> sRGB).
Vec3 aces_fitted(Vec3 c) {
    const glm::mat3 in(0.59719f, 0.07600f, 0.02840f, 0.35458f, 0.90834f, 0.13383f, 0.04823f, 0.01566f,
                       0.83777f);
    const glm::mat3 out(1.60475f, -0.10208f, -0.00327f, -0.53108f, 1.10813f, -0.07276f, -0.07367f,
                        -0.00605f, 1.07602f);
    c = in * c;
    Vec3 a = c * (c + 0.0245786f) - 0.000090537f;
    Vec3 b = c * (0.983729f * c + 0.4329510f) + 0.238081f;
    c = a / b;
    return out * c;
}

// AgX (Troy Sobotka) as the minimal polynomial fit by Benjamin Wrensch: inset matrix, log2
// encoding over [-12.47, 4.03] EV, a sigmoid polynomial, outset matrix, gamma 2.2 decode.
Vec3 agx(Vec3 c) {
    const glm::mat3 inset(0.842479062253094f, 0.0423282422610123f, 0.0423756549057051f,
                          0.0784335999999992f, 0.878468636469772f, 0.0784336f,
                          0.0792237451477643f, 0.0791661274605434f, 0.879142973793104f);
    const glm::mat3 outset(1.19687900512017f, -0.0528968517574562f, -0.0529716355144438f,
                           -0.0980208811401368f, 1.15190312990417f, -0.0980434501171241f,
                           -0.0990297440797205f, -0.0989611768448433f, 1.15107367264116f);
    const float min_ev = -12.47393f, max_ev = 4.026069f;
    c = inset * c;
    for (int k = 0; k < 3; ++k)
        c[k] = (glm::clamp(std::log2(std::max(c[k], 1e-10f)), min_ev, max_ev) - min_ev) / (max_ev - min_ev);
    Vec3 x2 = c * c, x4 = x2 * x2;
    c = 15.5f * x4 * x2 - 40.14f * x4 * c + 31.96f * x4 - 6.868f * x2 * c + 0.4298f * x2 + 0.1191f * c - 0.00232f;
    c = outset * c;
    for (int k = 0; k < 3; ++k) c[k] = std::pow(std::max(c[k], 0.0f), 2.2f);
    return c;
}

}  // namespace

Vec3 apply_tonemap(const Vec3& radiance, float exposure_ev, ToneMap op) {
    Vec3 c = glm::max(radiance, Vec3(0.0f)) * std::exp2(exposure_ev);
    switch (op) {
        case ToneMap::None: break;
        case ToneMap::Reinhard: c = c / (Vec3(1.0f) + c); break;
        case ToneMap::AcesFitted: c = aces_fitted(c); break;
        case ToneMap::PbrNeutral: c = pbr_neutral(c); break;
        case ToneMap::Agx: c = agx(c); break;
    }
    return glm::clamp(c, Vec3(0.0f), Vec3(1.0f));
}

}  // namespace ptcr
