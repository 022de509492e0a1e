#pragma once
// Helpers shared by the glTF importer tests (test_gltf*.cpp): a small builder that writes glTF
// documents (JSON through nlohmann, binary data as data URIs, external .bin files or a GLB
// assembled here) into a scratch folder, and checks on the diagnostics of a load.
#include <stb_image_write.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/loaders/gltf_loader.h"
#include "engine/scene_loader.h"

namespace ptcr::gltf_test {

using json = nlohmann::json;
namespace fs = std::filesystem;

inline constexpr int kI8 = 5120, kU8 = 5121, kI16 = 5122, kU16 = 5123, kU32 = 5125, kF32 = 5126;

/// This run's scratch folder, removed when the test program exits.
struct TempRoot {
    fs::path path = fs::temp_directory_path() / ("ptcr_gltf_tests_" + std::to_string(getpid()));
    ~TempRoot() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

inline fs::path temp_dir(const std::string& name) {
    static TempRoot root;
    fs::path d = root.path / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

inline std::string base64(const std::vector<uint8_t>& b) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string s;
    for (size_t i = 0; i < b.size(); i += 3) {
        uint32_t v = uint32_t(b[i]) << 16;
        if (i + 1 < b.size()) v |= uint32_t(b[i + 1]) << 8;
        if (i + 2 < b.size()) v |= b[i + 2];
        s += t[(v >> 18) & 63];
        s += t[(v >> 12) & 63];
        s += i + 1 < b.size() ? t[(v >> 6) & 63] : '=';
        s += i + 2 < b.size() ? t[v & 63] : '=';
    }
    return s;
}

inline void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

inline void put32(std::vector<uint8_t>& v, uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(static_cast<uint8_t>(x >> (8 * i)));
}

/// A GLB container: 12-byte header, JSON chunk (space padded), BIN chunk (zero padded).
inline std::vector<uint8_t> make_glb(std::string text, std::vector<uint8_t> bin) {
    while (text.size() % 4) text.push_back(' ');
    while (bin.size() % 4) bin.push_back(0);
    std::vector<uint8_t> out;
    const size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
    // Magic "glTF". Written as a word: inserting {'g', 'l', 'T', 'F'} into the empty vector
    // trips a false -Wstringop-overflow in GCC 12 now that this function is inline.
    put32(out, 0x46546C67u);
    put32(out, 2);
    put32(out, static_cast<uint32_t>(total));
    put32(out, static_cast<uint32_t>(text.size()));
    put32(out, 0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        put32(out, static_cast<uint32_t>(bin.size()));
        put32(out, 0x004E4942u);
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

/// A 2x1 RGB PNG: red, then green.
inline std::vector<uint8_t> tiny_png() {
    const uint8_t px[6] = {255, 0, 0, 0, 255, 0};
    std::vector<uint8_t> out;
    stbi_write_png_to_func(
        [](void* ctx, void* data, int size) {
            auto* v = static_cast<std::vector<uint8_t>*>(ctx);
            v->insert(v->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
        },
        &out, 2, 1, 3, px, 6);
    return out;
}

enum class Container { DataUri, External, Glb };

inline int components(const std::string& type) {
    return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "MAT4" ? 16 : 4;
}

/// Builds a glTF document and its single binary buffer.
struct Gltf {
    json j = {{"asset", {{"version", "2.0"}}}};
    std::vector<uint8_t> bin;

    size_t append(const void* p, size_t n) {
        while (bin.size() % 4) bin.push_back(0);
        const size_t off = bin.size();
        const auto* b = static_cast<const uint8_t*>(p);
        bin.insert(bin.end(), b, b + n);
        return off;
    }
    int push(const char* array, json v) {
        j[array].push_back(std::move(v));
        return static_cast<int>(j[array].size()) - 1;
    }
    int view(size_t off, size_t len, int stride = 0) {
        json v = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", len}};
        if (stride) v["byteStride"] = stride;
        return push("bufferViews", v);
    }
    int accessor(int bv, int ctype, size_t count, const std::string& type, size_t offset = 0,
                 bool normalized = false) {
        json a = {{"componentType", ctype}, {"count", count}, {"type", type}};
        if (bv >= 0) {
            a["bufferView"] = bv;
            a["byteOffset"] = offset;
        }
        if (normalized) a["normalized"] = true;
        return push("accessors", a);
    }
    template <typename T>
    int data(const std::vector<T>& v, int ctype, const std::string& type, bool normalized = false) {
        const size_t off = append(v.data(), v.size() * sizeof(T));
        const int bv = view(off, v.size() * sizeof(T));
        return accessor(bv, ctype, v.size() / static_cast<size_t>(components(type)), type, 0,
                        normalized);
    }
    int floats(const std::vector<float>& v, const std::string& type) { return data(v, kF32, type); }
    int mesh(json prims) {
        if (!prims.is_array()) prims = json::array({prims});
        return push("meshes", {{"primitives", prims}});
    }
    int node(json n) { return push("nodes", std::move(n)); }
    void scene(std::vector<int> roots) {
        j["scenes"] = json::array({{{"nodes", roots}}});
        j["scene"] = 0;
    }

    std::string write(const fs::path& dir, const std::string& name,
                      Container c = Container::DataUri) const {
        json doc = j;
        if (!bin.empty()) {
            json buf = {{"byteLength", bin.size()}};
            if (c == Container::DataUri)
                buf["uri"] = "data:application/octet-stream;base64," + base64(bin);
            if (c == Container::External) {
                buf["uri"] = name + ".bin";
                write_bytes(dir / (name + ".bin"), bin);
            }
            doc["buffers"] = json::array({buf});
        }
        fs::path p = dir / (name + (c == Container::Glb ? ".glb" : ".gltf"));
        if (c == Container::Glb)
            write_bytes(p, make_glb(doc.dump(), bin));
        else
            std::ofstream(p) << doc.dump(2);
        return p.string();
    }
};

/// One triangle in the XY plane, counter-clockwise seen from +Z: (0,0,0), (1,0,0), (0,1,0).
inline const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

/// A scene with one node showing one triangle (indexed with `ctype`, or not when 0).
inline Gltf triangle_gltf(int ctype = kU16) {
    Gltf g;
    json prim = {{"attributes", {{"POSITION", g.floats(kTriangle, "VEC3")}}}};
    if (ctype == kU8) prim["indices"] = g.data(std::vector<uint8_t>{0, 1, 2}, kU8, "SCALAR");
    if (ctype == kU16) prim["indices"] = g.data(std::vector<uint16_t>{0, 1, 2}, kU16, "SCALAR");
    if (ctype == kU32) prim["indices"] = g.data(std::vector<uint32_t>{0, 1, 2}, kU32, "SCALAR");
    g.mesh(prim);
    g.scene({g.node({{"mesh", 0}})});
    return g;
}

inline std::string all_text(const LoadResult& r) {
    std::string s;
    for (const Diagnostic& d : r.diagnostics.all()) s += format_diagnostic(d) + "\n";
    return s;
}

/// A diagnostic of severity `s` whose formatted text contains every one of `needles`.
inline bool has(const LoadResult& r, Severity s, std::initializer_list<std::string> needles) {
    for (const Diagnostic& d : r.diagnostics.all()) {
        if (d.severity != s) continue;
        const std::string text = format_diagnostic(d);
        bool all = true;
        for (const std::string& n : needles) all = all && text.find(n) != std::string::npos;
        if (all) return true;
    }
    return false;
}

inline size_t count(const LoadResult& r, Severity s) {
    size_t n = 0;
    for (const Diagnostic& d : r.diagnostics.all()) n += d.severity == s;
    return n;
}

inline bool near(const Vec3d& a, const Vec3d& b, double eps = 1e-6) {
    return glm::length(a - b) < eps;
}
inline bool near(const Vec3& a, const Vec3& b, float eps = 1e-6f) {
    return glm::length(a - b) < eps;
}

}  // namespace ptcr::gltf_test
