// glTF 2.0 import: reads the file, checks GLB framing, parses with tinygltf (images kept
// encoded, decoded later by the engine), checks extensions and picks the scene. The node
// tree, accessors, meshes and materials are converted in gltf_scene.cpp, gltf_accessor.cpp,
// gltf_mesh.cpp and gltf_material.cpp.
#include "engine/loaders/gltf_loader.h"
#include "engine/memory_budget.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>

#include "engine/loaders/gltf_internal.h"

namespace ptcr {

namespace {

using gltf::Context;
using gltf::json_path;

/// Extensions this importer maps; an unknown one in extensionsRequired fails the load.
constexpr const char* kSupportedExtensions[] = {
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_clearcoat",
    "KHR_materials_sheen",
    "KHR_materials_unlit",
    "KHR_texture_transform",
    "KHR_lights_punctual",
    "EXT_mesh_gpu_instancing",
    "KHR_mesh_quantization",
};

bool is_supported(const std::string& name) {
    for (const char* s : kSupportedExtensions)
        if (name == s) return true;
    return false;
}

std::optional<std::vector<unsigned char>> read_file(const std::string& path, std::string* err) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        *err = "is a directory, not a glTF file";
        return std::nullopt;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        *err = std::string("cannot open: ") + std::strerror(errno);
        return std::nullopt;
    }
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size < 0) {
        *err = "cannot read (not a regular file?)";
        return std::nullopt;
    }
    // tinygltf takes 32-bit lengths; GLB cannot exceed 4 GiB either.
    if (static_cast<uint64_t>(size) > std::numeric_limits<uint32_t>::max()) {
        *err = "file is too large (4 GiB at most)";
        return std::nullopt;
    }
    std::vector<unsigned char> data(static_cast<size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(data.data()), size)) {
        *err = "read error";
        return std::nullopt;
    }
    return data;
}

uint32_t le32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

/// Checks the GLB header and chunk framing with byte offsets (tinygltf only says "invalid").
/// Returns the length the header declares, or 0 with `*err` set.
size_t check_glb(const std::vector<unsigned char>& d, std::string* err) {
    const size_t n = d.size();
    if (n < 12) {
        *err = "truncated GLB: " + std::to_string(n) + " bytes, shorter than the 12-byte header";
        return 0;
    }
    if (uint32_t version = le32(&d[4]); version != 2) {
        *err = "GLB container version " + std::to_string(version) + " is not supported (only 2)";
        return 0;
    }
    const size_t length = le32(&d[8]);
    if (length > n) {
        *err = "truncated GLB: the header declares " + std::to_string(length) +
               " bytes but the file has " + std::to_string(n);
        return 0;
    }
    if (length < 20) {
        *err = "GLB too short for its JSON chunk header (byte offset 12)";
        return 0;
    }
    const size_t json_len = le32(&d[12]);
    if (le32(&d[16]) != 0x4E4F534Au) {
        *err = "GLB: the first chunk (byte offset 12) is not JSON";
        return 0;
    }
    if (json_len == 0 || json_len > length - 20) {
        *err = "truncated GLB: the JSON chunk (" + std::to_string(json_len) +
               " bytes at byte offset 20) does not fit in the " + std::to_string(length) +
               " bytes declared";
        return 0;
    }
    const size_t off = 20 + json_len;
    if (off < length) {
        if (length - off < 8) {
            *err = "truncated GLB: incomplete chunk header at byte offset " + std::to_string(off);
            return 0;
        }
        const size_t bin_len = le32(&d[off]);
        if (bin_len > length - off - 8) {
            *err = "truncated GLB: the chunk at byte offset " + std::to_string(off) + " declares " +
                   std::to_string(bin_len) + " bytes but only " + std::to_string(length - off - 8) +
                   " follow";
            return 0;
        }
    }
    return length;
}

/// tinygltf reports several problems per string, one per line.
std::vector<std::string> lines_of(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start < s.size()) {
        size_t end = s.find('\n', start);
        if (end == std::string::npos) end = s.size();
        std::string line = s.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) out.push_back(line);
        start = end + 1;
    }
    return out;
}

/// tinygltf's image warnings are reported again, better, when the image is decoded.
bool is_image_warning(const std::string& line) {
    return line.rfind("File not found", 0) == 0 || line.rfind("File read error", 0) == 0 ||
           line.rfind("File is empty", 0) == 0 || line.find("for image[") != std::string::npos;
}

/// nlohmann's "parse error at line L, column C" gives the diagnostic a line.
int json_error_line(const std::string& msg) {
    const std::string key = "at line ";
    size_t p = msg.find(key);
    return p == std::string::npos ? 0 : std::atoi(msg.c_str() + p + key.size());
}

void report_tinygltf(Diagnostics& diag, const std::string& path, bool glb, bool ok,
                     const std::string& err, const std::string& warn) {
    for (const std::string& line : lines_of(warn))
        if (!is_image_warning(line)) diag.warning({path, 0}, line);
    for (const std::string& line : lines_of(err)) {
        if (ok) {
            diag.warning({path, 0}, line);  // tinygltf notes problems it recovered from here too
            continue;
        }
        const bool json = line.find("parse_error") != std::string::npos;
        diag.error({path, json && !glb ? json_error_line(line) : 0},
                   json ? (glb ? "invalid JSON chunk: " : "invalid JSON: ") + line : line);
    }
}

// Refuses, before decoding, a model whose primitives' vertices and indices would not fit in
// memory (engine/memory_budget.h). Accessors that do not fit their buffer view (or have none)
// are refused with their own error when decoded; only the ones that would decode count here.
std::optional<std::string> check_model_memory(const tinygltf::Model& model, uint64_t budget) {
    auto count = [&](int a) -> uint64_t {
        if (a < 0 || static_cast<size_t>(a) >= model.accessors.size()) return 0;
        const tinygltf::Accessor& acc = model.accessors[static_cast<size_t>(a)];
        if (acc.bufferView < 0 || static_cast<size_t>(acc.bufferView) >= model.bufferViews.size()) return 0;
        const int comp = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(acc.componentType));
        const int n = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
        if (comp <= 0 || n <= 0) return 0;
        const uint64_t span = uint64_t(acc.count) * uint64_t(comp) * uint64_t(n);
        return span <= model.bufferViews[static_cast<size_t>(acc.bufferView)].byteLength ? acc.count : 0;
    };
    uint64_t vertices = 0, indices = 0;
    for (const auto& m : model.meshes)
        for (const auto& p : m.primitives) {
            auto it = p.attributes.find("POSITION");
            const uint64_t v = it == p.attributes.end() ? 0 : count(it->second);
            vertices += v;
            indices += p.indices >= 0 ? count(p.indices) : v;
        }
    return check_memory(vertices * kLoadBytesPerVertex + indices * kLoadBytesPerIndex, budget,
                        "loading " + std::to_string(vertices) + " vertices and " + std::to_string(indices / 3) +
                            " triangles");
}

void load(const std::string& path, const GltfOptions& options, LoadResult& r) {
    Diagnostics& diag = r.diagnostics;
    const FileLoc loc{path, 0};
    std::string err;
    auto bytes = read_file(path, &err);
    if (!bytes) {
        diag.error(loc, err);
        return;
    }
    const std::string base_dir = std::filesystem::path(path).parent_path().string();
    const bool glb = bytes->size() >= 4 && std::memcmp(bytes->data(), "glTF", 4) == 0;
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(&gltf::keep_encoded_image, nullptr);
    tinygltf::Model model;
    std::string terr, twarn;
    bool ok = false;
    if (glb) {
        const size_t length = check_glb(*bytes, &err);
        if (length == 0) {
            diag.error(loc, err);
            return;
        }
        ok = parser.LoadBinaryFromMemory(&model, &terr, &twarn, bytes->data(),
                                         static_cast<unsigned>(length), base_dir);
    } else {
        if (bytes->empty()) {
            diag.error(loc, "empty file");
            return;
        }
        ok = parser.LoadASCIIFromString(&model, &terr, &twarn,
                                        reinterpret_cast<const char*>(bytes->data()),
                                        static_cast<unsigned>(bytes->size()), base_dir);
    }
    bytes.reset();
    report_tinygltf(diag, path, glb, ok, terr, twarn);
    if (!ok) {
        if (!diag.has_errors()) diag.error(loc, "cannot parse the glTF file");
        return;
    }
    if (model.asset.version.rfind("2.", 0) != 0) {
        diag.error(loc,
                   "asset.version: glTF " + model.asset.version + " is not supported (only 2.x)");
        return;
    }

    bool unsupported = false;
    for (const std::string& e : model.extensionsRequired)
        if (!is_supported(e)) {
            diag.error(loc, "extensionsRequired: extension '" + e + "' is not supported");
            unsupported = true;
        }
    if (unsupported) return;
    for (const std::string& e : model.extensionsUsed)
        if (!is_supported(e))
            diag.info(loc, "extensionsUsed: extension '" + e + "' is not supported; ignored");

    if (auto e = check_model_memory(model, options.memory_budget)) {
        diag.error(loc, *e);
        return;
    }

    SceneDesc scene;
    scene.name = std::filesystem::path(path).stem().string();
    Context ctx{model, path, base_dir, scene, diag};
    ctx.image_ids.assign(model.images.size(), Context::kUnset);
    ctx.texture_ids.assign(model.textures.size(), Context::kUnset);
    ctx.material_ids.assign(model.materials.size(), Context::kUnset);
    ctx.primitive_meshes.resize(model.meshes.size());
    for (size_t i = 0; i < model.meshes.size(); ++i)
        ctx.primitive_meshes[i].assign(model.meshes[i].primitives.size(), Context::kUnset);

    bool morphs = false;
    for (const auto& m : model.meshes)
        for (const auto& p : m.primitives) morphs = morphs || !p.targets.empty();
    if (!model.skins.empty() || !model.animations.empty() || morphs)
        diag.info(loc,
                  "skins, morph targets and animations are ignored: meshes are loaded in "
                  "their bind pose, with their nodes' transforms");

    std::vector<int> roots;
    std::string roots_path;
    int si = options.scene;
    if (si >= 0 && static_cast<size_t>(si) >= model.scenes.size()) {
        diag.error(loc, "scene " + std::to_string(si) + " does not exist (the file has " +
                            std::to_string(model.scenes.size()) + " scenes)");
        return;
    }
    if (si < 0) {
        si = model.defaultScene;
        if (si >= 0 && static_cast<size_t>(si) >= model.scenes.size()) {
            diag.warning(loc,
                         "scene: scene " + std::to_string(si) + " does not exist; using scene 0");
            si = -1;
        }
        if (si < 0 && !model.scenes.empty()) si = 0;
    }
    if (si >= 0) {
        roots = model.scenes[static_cast<size_t>(si)].nodes;
        roots_path = json_path("scenes", si) + ".nodes";
    } else if (!model.nodes.empty()) {
        // No scene at all: show every node that is nobody's child.
        std::vector<uint8_t> is_child(model.nodes.size(), 0);
        for (const auto& n : model.nodes)
            for (int c : n.children)
                if (c >= 0 && static_cast<size_t>(c) < is_child.size())
                    is_child[static_cast<size_t>(c)] = 1;
        for (size_t i = 0; i < model.nodes.size(); ++i)
            if (!is_child[i]) roots.push_back(static_cast<int>(i));
        roots_path = "nodes";
        diag.info(loc, "the file has no scenes; loading every root node");
    }
    gltf::load_nodes(ctx, roots, roots_path);
    if (scene.objects.empty())
        diag.warning(loc, (si >= 0 ? json_path("scenes", si) : std::string("the file")) +
                              " has no triangle meshes to render");
    r.scene = std::move(scene);
}

}  // namespace

LoadResult load_gltf(const std::string& path, const GltfOptions& options) {
    LoadResult r;
    // Nothing may escape the API: allocation failures and library exceptions become errors.
    try {
        load(path, options, r);
    } catch (const std::bad_alloc&) {
        r.scene.reset();
        r.diagnostics.error({path, 0}, "out of memory while loading");
    } catch (const std::exception& e) {
        r.scene.reset();
        r.diagnostics.error({path, 0}, std::string("cannot load: ") + e.what());
    } catch (...) {
        r.scene.reset();
        r.diagnostics.error({path, 0}, "cannot load: unknown failure");
    }
    return r;
}

}  // namespace ptcr

// Until engine/CMakeLists.txt lists the importer's other sources (and defines
// PTCR_GLTF_SPLIT_SOURCES for this file), they are compiled as part of this one.
#ifndef PTCR_GLTF_SPLIT_SOURCES
#include "engine/loaders/gltf_accessor.cpp"  // NOLINT(bugprone-suspicious-include)
#include "engine/loaders/gltf_material.cpp"  // NOLINT(bugprone-suspicious-include)
#include "engine/loaders/gltf_mesh.cpp"      // NOLINT(bugprone-suspicious-include)
#include "engine/loaders/gltf_scene.cpp"     // NOLINT(bugprone-suspicious-include)
#endif
