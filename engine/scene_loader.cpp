#include "engine/scene_loader.h"

#include <filesystem>
#include <system_error>

#include <algorithm>
#include <cctype>

#include "engine/builtin_scenes.h"
#include "engine/loaders/gltf_loader.h"
#include "engine/loaders/obj_loader.h"

namespace ptcr {

namespace {
constexpr std::string_view kBuiltinPrefix = "builtin:";

std::string known_builtins() {
    std::string s;
    for (const auto& b : builtin_scenes()) s += (s.empty() ? "" : ", ") + b.name;
    return s;
}
}  // namespace

LoadResult load_scene(const std::string& spec) {
    LoadResult r;
    if (spec.rfind(kBuiltinPrefix, 0) == 0) {
        std::string name = spec.substr(kBuiltinPrefix.size());
        r.scene = make_builtin_scene(name);
        if (!r.scene)
            r.diagnostics.error({spec, 0}, "unknown built-in scene '" + name +
                                               "' (known: " + known_builtins() + ")");
        return r;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path path(spec);
    if (!fs::exists(path, ec)) {
        r.diagnostics.error({spec, 0}, "no such file");
        return r;
    }
    if (fs::is_directory(path, ec)) {
        r.diagnostics.error({spec, 0}, "is a directory, not a scene file");
        return r;
    }
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".gltf" || ext == ".glb") return load_gltf(spec);
    if (ext == ".obj") return load_obj(spec);
    r.diagnostics.error({spec, 0}, "unsupported scene format '" + ext +
                                       "' (supported: .gltf, .glb, .obj, builtin:NAME)");
    return r;
}

}  // namespace ptcr
