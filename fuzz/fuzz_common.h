#pragma once
// Shared helpers for the libFuzzer targets: the file loaders take paths, so each input is
// written to a temp file (in a private per-process directory) with the right extension.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "renderer/scene/render_scene.h"

namespace ptcr::fuzz {

inline const std::string& temp_dir() {
    static const std::string dir = [] {
        const char* base = std::getenv("TMPDIR");
        std::string tmpl = std::string(base && *base ? base : "/tmp") + "/ptcr_fuzz_" +
                           std::to_string(::getpid()) + "_XXXXXX";
        if (!::mkdtemp(tmpl.data())) {
            std::perror("mkdtemp");
            std::abort();
        }
        return tmpl;
    }();
    return dir;
}

/// Writes `data` to <temp dir>/input<ext>, overwriting it. Aborts if the write fails.
inline std::string write_input(const uint8_t* data, size_t size, const char* ext) {
    std::string path = temp_dir() + "/input" + ext;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        std::perror("fopen");
        std::abort();
    }
    if (size > 0 && std::fwrite(data, 1, size, f) != size) {
        std::perror("fwrite");
        std::abort();
    }
    std::fclose(f);
    return path;
}

/// Bakes the loaded scene (if any) so the baker is fuzzed too.
inline void bake_result(const LoadResult& result) {
    if (!result.scene) return;
    Diagnostics diag;
    auto baked = RenderScene::bake(*result.scene, {}, diag);
    (void)baked;
}

}  // namespace ptcr::fuzz
