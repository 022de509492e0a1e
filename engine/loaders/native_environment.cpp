// Native scene format, reading what lights the scene besides emissive materials (punctual
// lights, background, sun), the fog and the render settings.
#include <algorithm>
#include <string>

#include "engine/background.h"
#include "engine/loaders/native_scene_internal.h"

namespace ptcr::native {

LightDesc read_light(Reader& rd, const json& o, const std::string& p) {
    static const char* const known[] = {"name", "kind", "color", "intensity", "range",
                                        "inner_cone", "outer_cone", "transform"};
    rd.check_keys(o, p, known);
    LightDesc l;
    rd.get(o, p, "name", l.name);
    int kind = static_cast<int>(l.kind);
    rd.get_enum(o, p, "kind", kind, kLightKinds);
    l.kind = static_cast<LightDesc::Kind>(kind);
    rd.get_vec(o, p, "color", l.color);
    rd.get(o, p, "intensity", l.intensity);
    rd.get(o, p, "range", l.range);
    rd.get(o, p, "inner_cone", l.inner_cone);
    rd.get(o, p, "outer_cone", l.outer_cone);
    rd.get_transform(o, p, "transform", l.transform);
    return l;
}

void read_background_and_sun(Reader& rd, const json& root, const fs::path& dir, SceneDesc& s) {
    auto non_negative = [&](const json& o, const std::string& p, const char* key, float& v) {
        float x = v;
        rd.get(o, p, key, x);
        if (x < 0.0f) rd.error(child(p, key), "must not be negative");
        else v = x;
    };
    BackgroundDesc& b = s.background;
    const json* bg = Reader::member(root, "background");
    if (bg && rd.is_object(*bg, "/background")) {
        const std::string p = "/background";
        static const char* const bknown[] = {"kind", "color", "path", "intensity", "rotation_deg",
                                             "turbidity", "ground_albedo"};
        rd.check_keys(*bg, p, bknown);
        int kind = static_cast<int>(b.kind);
        rd.get_enum(*bg, p, "kind", kind, kBackgroundKinds);
        b.kind = static_cast<BackgroundDesc::Kind>(kind);
        if (b.kind != BackgroundDesc::Kind::Constant) b.color = Vec3(1.0f);  // tint
        rd.get_vec(*bg, p, "color", b.color);
        non_negative(*bg, p, "intensity", b.intensity);
        rd.get(*bg, p, "rotation_deg", b.rotation_deg);
        float t = b.turbidity;
        rd.get(*bg, p, "turbidity", t);
        if (!(t >= 1.0f && t <= 20.0f)) rd.warning(child(p, "turbidity"), "outside [1, 20]: clamped");
        b.turbidity = std::clamp(t, 1.0f, 20.0f);
        rd.get_vec(*bg, p, "ground_albedo", b.ground_albedo);
        std::string path;
        rd.get(*bg, p, "path", path);
        if (b.kind == BackgroundDesc::Kind::Map) {
            if (path.empty()) {
                rd.warning(p, "kind \"map\" needs a \"path\": using a constant background");
                b.kind = BackgroundDesc::Kind::Constant;
            } else {
                set_background_map(s, (dir / fs::path(path)).lexically_normal().string(), rd.diag(),
                                   rd.at(child(p, "path")));
            }
        }
    }
    const json* sun = Reader::member(root, "sun");
    if (sun && rd.is_object(*sun, "/sun")) {
        const std::string p = "/sun";
        static const char* const known[] = {"enabled", "elevation_deg", "azimuth_deg", "angular_diameter_deg",
                                            "color", "irradiance", "from_sky"};
        rd.check_keys(*sun, p, known);
        SunDesc& u = s.sun;
        u.enabled = true;
        rd.get(*sun, p, "enabled", u.enabled);
        rd.get(*sun, p, "elevation_deg", u.elevation_deg);
        rd.get(*sun, p, "azimuth_deg", u.azimuth_deg);
        non_negative(*sun, p, "angular_diameter_deg", u.angular_diameter_deg);
        if (u.angular_diameter_deg > 180.0f) {
            rd.warning(child(p, "angular_diameter_deg"), "more than 180 degrees: clamped");
            u.angular_diameter_deg = 180.0f;
        }
        rd.get_vec(*sun, p, "color", u.color);
        non_negative(*sun, p, "irradiance", u.irradiance);
        rd.get(*sun, p, "from_sky", u.from_sky);
    }
}

void read_fog_and_settings(Reader& rd, const json& root, SceneDesc& s) {
    const json* fog = Reader::member(root, "fog");
    if (fog && rd.is_object(*fog, "/fog")) {
        static const char* const fknown[] = {"enabled", "sigma_a", "sigma_s", "g"};
        rd.check_keys(*fog, "/fog", fknown);
        rd.get(*fog, "/fog", "enabled", s.fog.enabled);
        rd.get_vec(*fog, "/fog", "sigma_a", s.fog.medium.sigma_a);
        rd.get_vec(*fog, "/fog", "sigma_s", s.fog.medium.sigma_s);
        rd.get(*fog, "/fog", "g", s.fog.medium.g);
        check_medium(rd, *fog, "/fog", "sigma_a", s.fog.medium.sigma_a, "g", s.fog.medium.g);
        check_medium(rd, *fog, "/fog", "sigma_s", s.fog.medium.sigma_s, "g", 0.0f);
    }
    const json* st = Reader::member(root, "settings");
    if (st && rd.is_object(*st, "/settings")) {
        static const char* const sknown[] = {"spp", "max_bounces", "roulette_depth", "width", "height", "sampler"};
        rd.check_keys(*st, "/settings", sknown);
        rd.get_int(*st, "/settings", "spp", s.settings.spp, 1, 1 << 24);
        rd.get_int(*st, "/settings", "max_bounces", s.settings.max_bounces, 0, 1 << 16);
        rd.get_int(*st, "/settings", "roulette_depth", s.settings.roulette_depth, -1, 1 << 16);
        int sampler = static_cast<int>(s.settings.sampler);
        rd.get_enum(*st, "/settings", "sampler", sampler, kSamplers);
        s.settings.sampler = static_cast<SamplerKind>(sampler);
        rd.get_int(*st, "/settings", "width", s.settings.width, 0, 1 << 16);
        rd.get_int(*st, "/settings", "height", s.settings.height, 0, 1 << 16);
    }
}

}  // namespace ptcr::native
