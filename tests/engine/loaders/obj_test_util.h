#pragma once
// Helpers shared by the OBJ importer tests (test_obj*.cpp): scratch directories, diagnostics
// lookups and loading an OBJ (with its MTL) written from text.
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "temp_dir.h"
#include "engine/loaders/obj_loader.h"

namespace ptcr::obj_test {

namespace fs = std::filesystem;

using test::TempDir;  // tests/temp_dir.h

inline size_t triangle_count(const SceneDesc& s) {
    size_t n = 0;
    for (const MeshDesc& m : s.meshes) n += m.indices.size() / 3;
    return n;
}

/// The first diagnostic of `sev` whose message contains `text`, or null.
inline const Diagnostic* find_diag(const LoadResult& r, Severity sev, const std::string& text) {
    for (const Diagnostic& d : r.diagnostics.all())
        if (d.severity == sev && d.message.find(text) != std::string::npos) return &d;
    return nullptr;
}

inline std::string dump(const LoadResult& r) {
    std::string s;
    for (const Diagnostic& d : r.diagnostics.all()) s += format_diagnostic(d) + "\n";
    return s;
}

inline const MaterialDesc& material_named(const SceneDesc& s, const std::string& name) {
    for (const MaterialDesc& m : s.materials)
        if (m.name == name) return m;
    FAIL("no material " << name);
    return s.materials.front();
}

/// Loads one OBJ with its MTL (written as "m.mtl" next to it when `mtl` is not empty).
inline LoadResult load_text(const TempDir& dir, const std::string& obj, const std::string& mtl = "",
                            const std::string& name = "model.obj") {
    if (!mtl.empty()) dir.write("m.mtl", mtl);
    return load_obj(dir.write(name, obj));
}

inline const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

}  // namespace ptcr::obj_test
