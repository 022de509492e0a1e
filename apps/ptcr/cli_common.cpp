#include "cli_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace ptcr::cli {

bool report(const Diagnostics& d, bool quiet) {
    for (const Diagnostic& x : d.all()) {
        if (quiet && x.severity != Severity::Error) continue;
        std::fprintf(stderr, "%s\n", format_diagnostic(x).c_str());
    }
    return d.has_errors();
}

std::optional<SceneDesc> load_or_report(const std::string& spec, bool quiet, const LoadOptions& options) {
    LoadResult r = load_scene(spec, options);
    bool failed = report(r.diagnostics, quiet);
    if (failed || !r.scene) {
        if (!failed) std::fprintf(stderr, "error: %s: cannot load scene\n", spec.c_str());
        return std::nullopt;
    }
    return r.scene;
}

std::optional<CameraDesc> choose_camera(const SceneDesc& scene, const std::string& which,
                                        const Vec3d& lo, const Vec3d& hi, std::string* error) {
    if (which.empty()) {
        if (!scene.cameras.empty()) return scene.cameras.front();
        // No camera: look at the bounds from the front, far enough to see them whole.
        CameraDesc c;
        c.name = "auto";
        Vec3d center = 0.5 * (lo + hi);
        double radius = 0.5 * glm::length(hi - lo);
        if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;
        if (!is_finite(center)) center = Vec3d(0.0);
        c.vfov_deg = 40.0;
        double dist = radius / std::sin(glm::radians(c.vfov_deg / 2.0));
        c.target = center;
        c.position = center + Vec3d(0.0, 0.0, dist);
        // A model flat in Y (a ground plane, a sheet) is invisible edge-on: look down at it.
        const Vec3d ext = hi - lo;
        if (is_finite(ext) && ext.y <= 0.05 * std::max(ext.x, ext.z))
            c.position = center + dist * Vec3d(0.0, std::sin(glm::radians(50.0)), std::cos(glm::radians(50.0)));
        return c;
    }
    for (const CameraDesc& c : scene.cameras)
        if (c.name == which) return c;
    char* end = nullptr;
    long idx = std::strtol(which.c_str(), &end, 10);
    if (end && *end == '\0' && idx >= 0 && static_cast<size_t>(idx) < scene.cameras.size())
        return scene.cameras[static_cast<size_t>(idx)];
    std::string list;
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        list += (i ? ", " : "") + std::to_string(i) + " '" + scene.cameras[i].name + "'";
    if (error) *error = "no camera '" + which + "' in the scene (cameras: " + (list.empty() ? "none" : list) + ")";
    return std::nullopt;
}

std::optional<Vec3> parse_rgb(const std::string& s) {
    std::vector<float> v;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
        const char* b = item.c_str();
        char* end = nullptr;
        float f = std::strtof(b, &end);
        while (end && *end == ' ') ++end;
        if (end == b || *end != '\0' || !std::isfinite(f) || f < 0.0f) return std::nullopt;
        v.push_back(f);
    }
    if (v.size() == 1) return Vec3(v[0]);
    if (v.size() == 3) return Vec3(v[0], v[1], v[2]);
    return std::nullopt;
}

}  // namespace ptcr::cli
