// The native scene format's loading: file checks, nesting depth, JSON parse errors with
// their lines, the version key and the top-level arrays in order.
#include "engine/loaders/native_scene.h"

#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "engine/loaders/native_scene_internal.h"

namespace ptcr {

using namespace native;

namespace {

std::optional<SceneDesc> read_scene(Reader& rd, const json& root, const fs::path& dir) {
    if (!root.is_object()) {
        rd.error("", std::string("expected a JSON object, found ") + root.type_name());
        return std::nullopt;
    }
    static const char* const known[] = {"ptcr", "name", "meshes", "materials", "textures",
                                        "images", "objects", "cameras", "lights", "background",
                                        "sun", "fog", "settings"};
    const json* version = Reader::member(root, "ptcr");
    if (!version) {
        rd.error("", "not a PTCR scene file (no \"ptcr\": 1 version key)");
        return std::nullopt;
    }
    if (!version->is_number_integer() || version->get<int64_t>() != kVersion) {
        rd.error("/ptcr",
                 "unsupported format version " + version->dump() + " (this build reads 1)");
        return std::nullopt;
    }
    rd.check_keys(root, "", known);
    SceneDesc s;
    rd.get(root, "", "name", s.name);
    const json* images = top_array(rd, root, "images");
    const json* textures = top_array(rd, root, "textures");
    const json* materials = top_array(rd, root, "materials");
    const json* meshes = top_array(rd, root, "meshes");
    const json* objects = top_array(rd, root, "objects");
    const json* cameras = top_array(rd, root, "cameras");
    const json* lights = top_array(rd, root, "lights");
    if (!images || !textures || !materials || !meshes || !objects || !cameras || !lights)
        return std::nullopt;
    // Inline entries first, in file order, so their indices are the file's indices; imported
    // model contents are appended after them.
    for (size_t i = 0; i < images->size(); ++i) {
        std::string p = child("/images", i);
        if (!rd.is_object((*images)[i], p)) continue;
        if (auto img = read_image(rd, (*images)[i], p, dir)) s.images.push_back(std::move(*img));
    }
    for (size_t i = 0; i < textures->size(); ++i) {
        std::string p = child("/textures", i);
        if (rd.is_object((*textures)[i], p))
            s.textures.push_back(read_texture(rd, (*textures)[i], p, images->size()));
    }
    for (size_t i = 0; i < materials->size(); ++i) {
        std::string p = child("/materials", i);
        if (rd.is_object((*materials)[i], p))
            s.materials.push_back(read_material(rd, (*materials)[i], p, textures->size()));
    }
    std::vector<MeshId> mesh_ids(meshes->size(), -1);
    std::vector<size_t> model_entries;
    ModelCache models;
    for (size_t i = 0; i < meshes->size(); ++i) {
        std::string p = child("/meshes", i);
        const json& e = (*meshes)[i];
        if (!rd.is_object(e, p)) continue;
        if (Reader::member(e, "file") && Reader::member(e, "mesh")) {
            if (auto m = read_mesh_reference(rd, e, p, dir, models)) {
                mesh_ids[i] = static_cast<MeshId>(s.meshes.size());
                s.meshes.push_back(std::move(*m));
            }
        } else if (Reader::member(e, "file")) {
            model_entries.push_back(i);
        } else if (auto m = read_mesh(rd, e, p)) {
            mesh_ids[i] = static_cast<MeshId>(s.meshes.size());
            s.meshes.push_back(std::move(*m));
        }
    }
    for (size_t i = 0; i < objects->size(); ++i) {
        std::string p = child("/objects", i);
        if (rd.is_object((*objects)[i], p))
            s.objects.push_back(read_object(rd, (*objects)[i], p, mesh_ids, materials->size()));
    }
    for (size_t i = 0; i < cameras->size(); ++i) {
        std::string p = child("/cameras", i);
        if (rd.is_object((*cameras)[i], p)) s.cameras.push_back(read_camera(rd, (*cameras)[i], p));
    }
    for (size_t i = 0; i < lights->size(); ++i) {
        std::string p = child("/lights", i);
        if (rd.is_object((*lights)[i], p)) s.lights.push_back(read_light(rd, (*lights)[i], p));
    }
    for (size_t i : model_entries)
        if (auto m = import_model(rd, (*meshes)[i], child("/meshes", i), dir))
            merge_scene(s, std::move(*m));
    read_background_and_sun(rd, root, dir, s);
    read_fog_and_settings(rd, root, s);
    if (rd.diag().has_errors()) return std::nullopt;
    return s;
}

// Parses the text of a scene file called `path` (in diagnostics) into `r`.
void load_text(LoadResult& r, const std::string& text, const std::string& path, const fs::path& dir) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
        r.diagnostics.error({path, 1}, "empty file (expected a JSON object with \"ptcr\": 1)");
        return;
    }
    // A scene is a few levels deep; refuse absurd nesting before anything walks it (path
    // bookkeeping grows with depth, so a hostile file would otherwise cost quadratic time).
    {
        constexpr int kMaxDepth = 256;
        int depth = 0, line = 1;
        bool in_string = false;
        for (size_t i = 0; i < text.size(); ++i) {
            char c = text[i];
            if (c == '\n') ++line;
            if (in_string) {
                if (c == '\\') ++i;
                else if (c == '"') in_string = false;
                continue;
            }
            if (c == '"') in_string = true;
            else if (c == '{' || c == '[') {
                if (++depth > kMaxDepth) {
                    r.diagnostics.error({path, line}, "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
                    return;
                }
            } else if (c == '}' || c == ']') {
                --depth;
            }
        }
    }
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        // Strip nlohmann's "[json.exception.parse_error.101] parse error at line L, column
        // C: " prefix: the line goes into the location.
        std::string msg = e.what();
        size_t colon = msg.find("column");
        colon = colon == std::string::npos ? std::string::npos : msg.find(": ", colon);
        if (colon != std::string::npos) msg = msg.substr(colon + 2);
        r.diagnostics.error({path, line_of(text, e.byte)}, "invalid JSON: " + msg);
        return;
    } catch (const json::out_of_range& e) {
        // A number too large for a double ("number overflow parsing '1e999'") carries no
        // position: find the token in the text for its line.
        std::string msg = e.what();
        size_t q = msg.find("parsing '");
        int line = 0;
        if (q != std::string::npos) {
            std::string token = msg.substr(q + 9, msg.rfind('\'') - q - 9);
            size_t at = token.empty() ? std::string::npos : text.find(token);
            if (at != std::string::npos) line = line_of(text, at + 1);
        }
        size_t bracket = msg.find("] ");
        if (bracket != std::string::npos) msg = msg.substr(bracket + 2);
        r.diagnostics.error({path, line}, "not a finite number: " + msg);
        return;
    }
    Reader rd(path, text, r.diagnostics);
    r.scene = read_scene(rd, root, dir);
}

}  // namespace

LoadResult load_native_scene(const std::string& path) {
    LoadResult r;
    try {
        std::error_code ec;
        if (fs::is_directory(path, ec)) {
            r.diagnostics.error({path, 0}, "is a directory, not a scene file");
            return r;
        }
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            r.diagnostics.error({path, 0}, "cannot open file");
            return r;
        }
        std::stringstream buf;
        buf << in.rdbuf();
        load_text(r, buf.str(), path, fs::absolute(fs::path(path), ec).parent_path());
    } catch (const std::exception& e) {
        r.scene.reset();
        r.diagnostics.error({path, 0}, std::string("cannot load scene: ") + e.what());
    }
    return r;
}

LoadResult load_native_scene_text(const std::string& text, const std::string& file,
                                  const std::string& dir) {
    LoadResult r;
    try {
        load_text(r, text, file, fs::path(dir));
    } catch (const std::exception& e) {
        r.scene.reset();
        r.diagnostics.error({file, 0}, std::string("cannot load scene: ") + e.what());
    }
    return r;
}

}  // namespace ptcr
