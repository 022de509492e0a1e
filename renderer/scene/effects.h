#pragma once
// The set of effects a scene calls for. The renderer records it when baking so that the
// integrator can skip what is absent, and `ptcr info` / `--stats` can report it.
#include <cstdint>
#include <string>
#include <vector>

namespace ptcr {

enum class Effect : uint32_t {
    EmissiveGeometry = 1u << 0,
    Background = 1u << 1,  ///< a non-black constant environment
    DepthOfField = 1u << 2,
    Spheres = 1u << 3,     ///< analytic spheres
    ShadingNormals = 1u << 4,
    Textures = 1u << 5,
    NormalMaps = 1u << 6,
    Alpha = 1u << 7,          ///< alpha mask or blend
    Transmission = 1u << 8,
    Volumes = 1u << 9,        ///< absorbing interiors (Beer-Lambert)
    Specular = 1u << 10,      ///< glossy or mirror lobes (metal, specular, clearcoat)
    Sheen = 1u << 11,
    Unlit = 1u << 12,
    PunctualLights = 1u << 13,
    EnvironmentMap = 1u << 14,  ///< an HDR environment map, importance-sampled
    Sky = 1u << 15,             ///< the analytic daylight sky
    Sun = 1u << 16,             ///< the sun disk (or a delta sun)
    Media = 1u << 17,         ///< scattering media: fog or scattering interiors (renderer/media/medium.h)
};

class EffectSet {
public:
    void add(Effect e) { bits_ |= static_cast<uint32_t>(e); }
    bool has(Effect e) const { return (bits_ & static_cast<uint32_t>(e)) != 0; }
    uint32_t bits() const { return bits_; }
    /// Stable lower-case names of the effects present, e.g. "emissive_geometry".
    std::vector<std::string> names() const;

private:
    uint32_t bits_ = 0;
};

inline std::vector<std::string> EffectSet::names() const {
    static const std::pair<Effect, const char*> kNames[] = {
        {Effect::EmissiveGeometry, "emissive_geometry"}, {Effect::Background, "background"},
        {Effect::DepthOfField, "depth_of_field"},       {Effect::Spheres, "analytic_spheres"},
        {Effect::ShadingNormals, "shading_normals"},       {Effect::Textures, "textures"},
        {Effect::NormalMaps, "normal_maps"},               {Effect::Alpha, "alpha"},
        {Effect::Transmission, "transmission"},           {Effect::Volumes, "volumes"},
        {Effect::Specular, "specular"},                   {Effect::Sheen, "sheen"},
        {Effect::Unlit, "unlit"},                         {Effect::PunctualLights, "punctual_lights"},
        {Effect::EnvironmentMap, "environment_map"},     {Effect::Sky, "sky"},
        {Effect::Sun, "sun"},
        {Effect::Media, "media"},
    };
    std::vector<std::string> out;
    for (const auto& [e, name] : kNames)
        if (has(e)) out.emplace_back(name);
    return out;
}

}  // namespace ptcr
