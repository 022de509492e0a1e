#pragma once
// Helpers shared by the OBJ importer tests (test_obj*.cpp): scratch directories, diagnostics
// lookups and loading an OBJ (with its MTL) written from text.
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/loaders/obj_loader.h"

namespace ptcr::obj_test {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed when the test ends.
class TempDir {
  public:
    TempDir() {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() /
                ("ptcr_obj_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    /// Writes `text` to `name` (subdirectories created) and returns its path.
    std::string write(const std::string& name, const std::string& text) const {
        fs::path p = path_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    fs::path path() const { return path_; }

  private:
    fs::path path_;
};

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
