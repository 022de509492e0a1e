// `.scn` params and what is resolved once the whole file is read: fog, the objects'
// materials, camera, background and render settings (engine/loaders/scn_translator.h). What
// the seed's keys meant is docs/history.md#fog, docs/history.md#camera and
// docs/history.md#sky.
#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/image.h"
#include "engine/loaders/scn_translator.h"
#include "engine/loaders/text_util.h"

namespace ptcr::scn {

namespace {

/// PTCR 2.0's aperture used a 43.2 mm "full-frame" diagonal and radius = f / N; ours uses a
/// 24 mm sensor height and radius = f / (2N). Same blur when N_ours = N_seed * 24 / (2 * 43.2).
constexpr double kFstopScale = 0.024 / (2.0 * 0.0432);

/// Swaps each row of `im` end for end (u -> 1 - u).
void mirror_rows(Image& im) {
    const auto ch = static_cast<size_t>(im.channels), w = static_cast<size_t>(im.width);
    for (size_t y = 0; y < static_cast<size_t>(im.height); ++y)
        for (size_t x = 0; x < w / 2; ++x)
            for (size_t c = 0; c < ch; ++c) {
                size_t i = (y * w + x) * ch + c, j = (y * w + (w - 1 - x)) * ch + c;
                if (im.is_float()) std::swap(im.f32[i], im.f32[j]);
                else std::swap(im.u8[i], im.u8[j]);
            }
}

}  // namespace

/// `key=value`. Every key of the seed's saver is known; the ones about acceleration, the UI
/// and navigation are accepted and ignored, unknown ones warn.
void Translator::param(const ParamStatement& st) {
    here_ = st.loc;
    if (!st.has_equals) {
        error("expected 'key=value' in the params section");
        return;
    }
    const std::string& key = st.key;
    const std::string& val = st.value;
    std::vector<double> v;
    double f = 0.0;
    int d = 0;
    auto vec3 = [&](Vec3& out) {
        if (text::parse_number_list(val, 3, v))
            out = to_vec3(v);
        else
            error("bad '" + key + "=" + val + "' (expected three numbers)");
    };
    auto vec3d = [&](Vec3d& out) {
        if (text::parse_number_list(val, 3, v))
            out = Vec3d(v[0], v[1], v[2]);
        else
            error("bad '" + key + "=" + val + "' (expected three numbers)");
    };
    auto num = [&](double& out) {
        if (text::parse_double(val, f))
            out = f;
        else
            error("bad '" + key + "=" + val + "' (expected a number)");
    };
    auto flag = [&](bool& out) {
        if (text::parse_int(val, d))
            out = d != 0;
        else
            error("bad '" + key + "=" + val + "' (expected 0 or 1)");
    };
    auto integer = [&](int& out, int lo) {
        if (text::parse_int(val, d) && d >= lo)
            out = d;
        else
            error("bad '" + key + "=" + val + "' (expected an integer >= " + std::to_string(lo) +
                  ")");
    };
    SeedParams& p = params_;
    // The seed's keys, grouped by value type.
    const std::pair<const char*, Vec3*> colours[] = {
        {"ambient", &p.ambient},   {"sky_noon", &p.sky_noon}, {"sky_dawn", &p.sky_dawn},
        {"sun_noon", &p.sun_noon}, {"sun_dawn", &p.sun_dawn}, {"fog_col", &p.fog_col}};
    const std::pair<const char*, Vec3d*> vectors[] = {
        {"sun_pos", &p.sun_rot}, {"cam_pos", &p.cam_pos}, {"cam_rot", &p.cam_rot}};
    const std::pair<const char*, double*> numbers[] = {{"fog_dens", &p.fog_dens},
                                                       {"cam_fov", &p.fov},
                                                       {"cam_fstop", &p.fstop},
                                                       {"cam_exp", &p.exposure},
                                                       {"cam_foc_t", &p.foc_t}};
    const std::pair<const char*, bool*> flags[] = {{"en_fog", &p.fog},
                                                   {"en_sky", &p.sky},
                                                   {"en_box", &p.skybox_on},
                                                   {"cam_blur", &p.bokeh},
                                                   {"cam_auto", &p.autofocus}};
    // Acceleration, UI and navigation settings: nothing to render.
    const char* const ignored[] = {"en_bvh", "select", "outline", "cam_collision", "cam_speed"};
    if (key == "skybox") {  // naming a skybox also turned it on
        p.skybox = val;
        p.skybox_on = true;
        return;
    }
    if (key == "bounces") return integer(p.bounces, 0);
    if (key == "samples") return integer(p.samples, 1);
    for (const auto& [k, dst] : colours)
        if (key == k) return vec3(*dst);
    for (const auto& [k, dst] : vectors)
        if (key == k) return vec3d(*dst);
    for (const auto& [k, dst] : numbers)
        if (key == k) return num(*dst);
    for (const auto& [k, dst] : flags)
        if (key == k) return flag(*dst);
    for (const char* k : ignored)
        if (key == k) return;
    warning("unknown parameter '" + key + "': ignored");
}

void Translator::finish() {
    add_fog();
    add_objects();
    add_camera();
    add_background();
    add_settings();
}

/// The seed's fog: a homogeneous medium of mean free path |fog_dens| and single-scattering
/// albedo fog_col, isotropic, outside objects and inside those with fog=1.
void Translator::add_fog() {
    const SeedParams& p = params_;
    if (!p.fog) return;
    const FileLoc file{path_, 0};
    const double mfp = std::fabs(p.fog_dens);
    if (!(mfp > 0.0) || !std::isfinite(mfp)) {
        diag_.warning(file, "fog_dens=" + text::format_g(p.fog_dens) +
                                " is not a usable mean free path: fog off");
        return;
    }
    const auto sigma_t = static_cast<float>(1.0 / mfp);
    const Vec3 albedo = glm::clamp(p.fog_col, Vec3(0.0f), Vec3(1.0f));
    if (albedo != p.fog_col) warning("fog_col clamped to [0, 1] (it is an albedo)");
    scene_.fog.enabled = true;
    scene_.fog.medium.sigma_s = albedo * sigma_t;
    scene_.fog.medium.sigma_a = (Vec3(1.0f) - albedo) * sigma_t;
    scene_.fog.medium.g = 0.0f;
    diag_.info(file, "fog: mean free path " + text::format_g(mfp) + ", albedo " +
                         text::format_g(albedo.x) + "," + text::format_g(albedo.y) + "," +
                         text::format_g(albedo.z) + " (isotropic)");
}

/// The objects, in file order, with their material indices checked (an unknown index and the
/// seed's "no material" -1 get the default material) and fog=1 applied.
void Translator::add_objects() {
    std::map<int, MaterialId> foggy;  // seed material -> its copy with the fog inside
    const int nmat = static_cast<int>(scene_.materials.size());
    for (PendingObject& p : objects_) {
        int m = p.seed_material;
        if (m < -1 || m >= nmat) {
            diag_.warning({path_, p.line}, "material index " + std::to_string(m) +
                                               " does not exist (" + std::to_string(nmat) +
                                               " materials): using the default material");
            m = -1;
        } else if (m == -1) {
            diag_.warning({path_, p.line},
                          "mat=-1: PTCR 2.0 drew a magenta checker; using the default material");
        }
        p.obj.material = m;
        if (p.fog && scene_.fog.enabled) p.obj.material = foggy_material(m, foggy, p.line);
        scene_.add_object(std::move(p.obj));
    }
}

/// The material for an object with fog=1 and seed material `m` (-1: none): a copy of a
/// transparent volume material with the global fog inside as well (one copy per material,
/// kept in `foggy`), else `m` itself with a warning: an opaque interior is never reached.
MaterialId Translator::foggy_material(int m, std::map<int, MaterialId>& foggy, int line) {
    const MaterialDesc* md = m >= 0 ? &scene_.materials[static_cast<size_t>(m)] : nullptr;
    if (!md || !(md->transmission > 0.0f && md->thickness > 0.0f)) {
        diag_.warning({path_, line}, "fog=1 on an object that is not transparent: "
                                     "its interior is never reached, ignored");
        return m;
    }
    if (auto it = foggy.find(m); it != foggy.end()) return it->second;
    // The same fog fills the interior, on top of the glass's own absorption.
    MaterialDesc f = *md;
    f.name += " (fog inside)";
    Vec3 sa = scene_.fog.medium.sigma_a;
    if (std::isfinite(f.attenuation_distance) && f.attenuation_distance > 0.0f)
        sa += -glm::log(glm::max(f.attenuation_color, Vec3(1e-6f))) / f.attenuation_distance;
    f.attenuation_distance = 1.0f;
    f.attenuation_color = glm::exp(-sa);
    f.interior_scattering = scene_.fog.medium.sigma_s;
    f.interior_g = 0.0f;
    return foggy[m] = scene_.add_material(std::move(f));
}

/// The seed's camera looks down -Z with +Y up in its own space (a primary ray through (x, y)
/// points at (x * tan(fov/2) * aspect, -y * tan(fov/2), -1)), rotated by the Euler angles
/// cam_rot (A.x roll, A.y yaw, A.z pitch) and placed at cam_pos.
void Translator::add_camera() {
    const SeedParams& p = params_;
    const FileLoc file{path_, 0};
    CameraDesc cam;
    cam.name = "scn camera";
    Mat4d r = seed_rotation(p.cam_rot);
    Vec3d fwd = glm::normalize(transform_vector(r, {0, 0, -1}));
    cam.position = p.cam_pos;
    cam.up = glm::normalize(transform_vector(r, {0, 1, 0}));
    cam.vfov_deg = std::clamp(p.fov, 0.1, 179.9);  // a vertical FOV, clamped as the seed did
    // The focal plane is z = -foc_t in camera space: the target sits on it.
    double foc = p.foc_t > 0.0 ? p.foc_t : 1.0;
    cam.target = cam.position + fwd * foc;
    cam.focus_distance = foc;
    if (p.bokeh && p.fstop > 0.0) cam.fstop = p.fstop * kFstopScale;
    if (p.bokeh && p.autofocus)
        diag_.info(file, "autofocus: PTCR 2.0 refocused every frame; focusing at cam_foc_t=" +
                             text::format_g(foc));
    if (p.exposure != 1.0 && p.exposure > 0.0)
        diag_.warning(file, "cam_exp=" + text::format_g(p.exposure) +
                                " is not stored in the scene; render with "
                                "--exposure " +
                                text::format_g(2.0 * std::log2(p.exposure)) +
                                " (it was applied squared)");
    scene_.add_camera(std::move(cam));
}

/// Sky off: the ambient colour (black unless set), squared. Else the skybox when one is named
/// and on, else the procedural sky.
void Translator::add_background() {
    const SeedParams& p = params_;
    if (!p.sky)
        scene_.background.color = squared(p.ambient);
    else if (p.skybox_on && !p.skybox.empty())
        add_skybox();
    else
        add_sky();
}

/// The seed looked its equirectangular skybox up at u = (atan2(z, -x) + pi) / 2pi,
/// v = acos(y) / pi: our convention (docs/lights.md) mirrored in u and turned by 180 degrees.
/// Its 8-bit samples were squared; we decode them from sRGB (close to it).
void Translator::add_skybox() {
    const std::string& name = params_.skybox;
    std::optional<std::string> p = find_texture(name);
    ImageLoadResult img;
    if (p) img = load_image_file(*p);
    if (!img.image || img.image->width <= 0 || img.image->channels <= 0) {
        diag_.warning({path_, 0},
                      "skybox '" + name + "' not found or unreadable: black background");
        return;
    }
    Image& im = *img.image;
    mirror_rows(im);
    im.name = *p + " (mirrored)";
    scene_.background.kind = BackgroundDesc::Kind::Map;
    scene_.background.color = Vec3(1.0f);
    scene_.background.rotation_deg = 180.0f;
    scene_.background.path = *p;
    scene_.background.image = scene_.add_image(std::move(im));
}

/// The procedural sky becomes the physically based sky and its sun, in the direction sun_pos
/// gave (+Y rotated by its Euler angles). The seed's colour parameters belonged to its ad-hoc
/// model and have no counterpart.
void Translator::add_sky() {
    const SeedParams& p = params_;
    Vec3d a = glm::normalize(transform_vector(seed_rotation(p.sun_rot), {0, 1, 0}));
    scene_.background.kind = BackgroundDesc::Kind::Sky;
    scene_.background.color = Vec3(1.0f);
    scene_.sun.enabled = true;
    scene_.sun.from_sky = true;
    scene_.sun.elevation_deg =
        static_cast<float>(glm::degrees(std::asin(std::clamp(a.y, -1.0, 1.0))));
    scene_.sun.azimuth_deg = static_cast<float>(glm::degrees(std::atan2(a.x, a.z)));
    if (p.sky_noon != Vec3(0.6f, 0.7f, 1.0f) || p.sky_dawn != Vec3(0.5f, 0.05f, 0.1f) ||
        p.sun_noon != Vec3(30, 25, 12) || p.sun_dawn != Vec3(18, 2, 0))
        diag_.info({path_, 0}, "sky_noon/sky_dawn/sun_noon/sun_dawn are not used: the sky is the "
                               "physically based daylight model (docs/lights.md)");
}

/// The seed's bounce cap allowed `bounces` scattering events (bounces + 1 surface
/// interactions): our max_bounces. Its `samples` was a per-frame count.
void Translator::add_settings() {
    const SeedParams& p = params_;
    scene_.settings.max_bounces = p.bounces;
    if (p.samples > 0) {
        scene_.settings.spp = p.samples;
        diag_.info({path_, 0}, "samples=" + std::to_string(p.samples) +
                                   " was PTCR 2.0's per-frame count (it "
                                   "accumulated frames); --spp sets the total");
    }
}

}  // namespace ptcr::scn
