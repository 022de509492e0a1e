#pragma once
// An exact text fingerprint of every field of a SceneDesc (floats printed to round-trip), so
// that tests can compare whole scenes without depending on what a file format stores. Meshes
// and images appear as their names, sizes and a content hash.
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "engine/scene_desc.h"

namespace ptcr::test {

class Fingerprint {
public:
    Fingerprint() { out_ << std::setprecision(9); }
    std::string str() const { return out_.str(); }

    Fingerprint& f(const char* key, double v) { out_ << key << '=' << v << ' '; return *this; }
    Fingerprint& f(const char* key, float v) { return f(key, double(v)); }
    Fingerprint& f(const char* key, int v) { out_ << key << '=' << v << ' '; return *this; }
    Fingerprint& f(const char* key, bool v) { out_ << key << '=' << v << ' '; return *this; }
    Fingerprint& f(const char* key, const std::string& v) { out_ << key << "='" << v << "' "; return *this; }
    Fingerprint& f(const char* key, Vec2 v) { return f(key, v.x).f("", v.y); }
    Fingerprint& f(const char* key, Vec3 v) { return f(key, v.x).f("", v.y).f("", v.z); }
    Fingerprint& f(const char* key, Vec3d v) { return f(key, v.x).f("", v.y).f("", v.z); }
    Fingerprint& f(const char* key, const Mat4d& m) {
        out_ << key << "=[";
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) out_ << std::setprecision(17) << m[c][r] << std::setprecision(9) << ' ';
        out_ << "] ";
        return *this;
    }
    template <class E>
    Fingerprint& e(const char* key, E v) { return f(key, static_cast<int>(v)); }
    Fingerprint& nl() { out_ << '\n'; return *this; }

    Fingerprint& slot(const char* key, const TextureSlot& s) {
        out_ << key << ':';
        return f("tex", s.texture).f("uv", s.texcoord).f("scale", s.scale).f("off", s.transform.offset)
            .f("rot", s.transform.rotation).f("sc", s.transform.scale);
    }

private:
    std::ostringstream out_;
};

template <class T>
uint64_t hash_bytes(const std::vector<T>& v) {
    uint64_t h = 1469598103934665603ull;
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    for (size_t i = 0; i < v.size() * sizeof(T); ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

inline std::string fingerprint(const SceneDesc& s) {
    Fingerprint p;
    p.f("name", s.name).nl();
    for (const MeshDesc& m : s.meshes)
        p.f("mesh", m.name).f("pos", int(m.positions.size())).f("h", int(hash_bytes(m.positions) & 0x7fffffff))
            .f("n", int(hash_bytes(m.normals) & 0x7fffffff)).f("t", int(m.tangents.size()))
            .f("uv", int(hash_bytes(m.uvs) & 0x7fffffff)).f("uv1", int(m.uvs1.size())).f("col", int(m.colors.size()))
            .f("idx", int(hash_bytes(m.indices) & 0x7fffffff)).nl();
    for (const Image& i : s.images)
        p.f("image", i.name).f("w", i.width).f("h", i.height).f("c", i.channels)
            .f("u8", int(hash_bytes(i.u8) & 0x7fffffff)).f("f32", int(hash_bytes(i.f32) & 0x7fffffff)).nl();
    for (const TextureDesc& t : s.textures)
        p.f("texture", t.name).e("kind", t.kind).f("image", t.image).e("ws", t.wrap_s).e("wt", t.wrap_t)
            .e("filter", t.filter).f("ca", t.checker_a).f("cb", t.checker_b).f("cs", t.checker_scale).nl();
    for (const MaterialDesc& m : s.materials) {
        p.f("material", m.name).f("base", m.base_color).f("emission", m.emission).f("2se", m.two_sided_emission)
            .f("cose", m.cosine_emission).f("edge", m.edge_tint).f("alpha", m.alpha).f("metal", m.metallic)
            .f("rough", m.roughness).e("amode", m.alpha_mode).f("cut", m.alpha_cutoff).f("2s", m.double_sided)
            .f("unlit", m.unlit).f("ior", m.ior).f("spec", m.specular).f("specc", m.specular_color)
            .f("trans", m.transmission).f("thick", m.thickness).f("attd", m.attenuation_distance)
            .f("attc", m.attenuation_color).f("iscat", m.interior_scattering).f("ig", m.interior_g)
            .f("cc", m.clearcoat).f("ccr", m.clearcoat_roughness).f("sheen", m.sheen_color)
            .f("sheenr", m.sheen_roughness).nl();
        p.slot("bc", m.base_color_texture).slot("mr", m.metallic_roughness_texture).slot("n", m.normal_texture)
            .slot("occ", m.occlusion_texture).slot("em", m.emissive_texture).slot("sp", m.specular_texture)
            .slot("spc", m.specular_color_texture).slot("tr", m.transmission_texture)
            .slot("th", m.thickness_texture).slot("cc", m.clearcoat_texture)
            .slot("ccr", m.clearcoat_roughness_texture).slot("ccn", m.clearcoat_normal_texture)
            .slot("sh", m.sheen_color_texture).slot("shr", m.sheen_roughness_texture).nl();
    }
    for (const ObjectDesc& o : s.objects)
        p.f("object", o.name).e("shape", o.shape).f("mesh", o.mesh).f("mat", o.material).f("xf", o.transform)
            .f("vis", o.visible).nl();
    for (const CameraDesc& c : s.cameras)
        p.f("camera", c.name).f("pos", c.position).f("tgt", c.target).f("up", c.up).f("ortho", c.orthographic)
            .f("oh", c.ortho_height).f("fov", c.vfov_deg).f("asp", c.aspect).f("ap", c.aperture_radius)
            .f("fs", c.fstop).f("fd", c.focus_distance).nl();
    for (const LightDesc& l : s.lights)
        p.f("light", l.name).e("kind", l.kind).f("col", l.color).f("int", l.intensity).f("range", l.range)
            .f("in", l.inner_cone).f("out", l.outer_cone).f("xf", l.transform).nl();
    const BackgroundDesc& b = s.background;
    p.e("bg", b.kind).f("col", b.color).f("img", b.image).f("path", b.path).f("int", b.intensity)
        .f("rot", b.rotation_deg).f("turb", b.turbidity).f("ground", b.ground_albedo).nl();
    const SunDesc& u = s.sun;
    p.f("sun", u.enabled).f("el", u.elevation_deg).f("az", u.azimuth_deg).f("size", u.angular_diameter_deg)
        .f("col", u.color).f("irr", u.irradiance).f("sky", u.from_sky).nl();
    p.f("fog", s.fog.enabled).f("sa", s.fog.medium.sigma_a).f("ss", s.fog.medium.sigma_s).f("g", s.fog.medium.g).nl();
    p.f("spp", s.settings.spp).f("bounces", s.settings.max_bounces).f("roulette", s.settings.roulette_depth).e("sampler", s.settings.sampler)
        .f("w", s.settings.width).f("h", s.settings.height).nl();
    return p.str();
}

}  // namespace ptcr::test
