#include "engine/scene_loader.h"

#include <filesystem>
#include <system_error>

#include "engine/builtin_scenes.h"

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
    r.diagnostics.error({spec, 0}, "unsupported scene format '" + ext +
                                       "' (this build reads built-in scenes: builtin:NAME)");
    return r;
}

}  // namespace ptcr
