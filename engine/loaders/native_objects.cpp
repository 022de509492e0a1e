// Native scene format, reading meshes (inline, or references to one mesh of a model file),
// whole model files, objects and cameras.
#include <cctype>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "engine/loaders/gltf_loader.h"
#include "engine/loaders/native_scene_internal.h"
#include "engine/loaders/obj_loader.h"

namespace ptcr::native {

std::optional<MeshDesc> read_mesh(Reader& rd, const json& o, const std::string& p) {
    static const char* const known[] = {"name", "positions", "normals", "tangents", "uvs",
                                        "uvs1", "colors", "indices"};
    rd.check_keys(o, p, known);
    MeshDesc m;
    rd.get(o, p, "name", m.name);
    std::vector<float> pos, nrm, tan, uv, uv1, col;
    bool ok = rd.float_array(o, p, "positions", 3, pos) & rd.float_array(o, p, "normals", 3, nrm) &
              rd.float_array(o, p, "tangents", 4, tan) & rd.float_array(o, p, "uvs", 2, uv) &
              rd.float_array(o, p, "uvs1", 2, uv1) & rd.float_array(o, p, "colors", 4, col);
    if (!ok) return std::nullopt;
    size_t n = pos.size() / 3;
    auto check = [&](const char* key, const std::vector<float>& a, size_t comps) {
        if (a.empty() || a.size() / comps == n) return true;
        rd.error(child(p, key), std::to_string(a.size() / comps) + " values for " +
                                    std::to_string(n) + " vertices");
        return false;
    };
    if (!(check("normals", nrm, 3) & check("tangents", tan, 4) & check("uvs", uv, 2) &
          check("uvs1", uv1, 2) & check("colors", col, 4)))
        return std::nullopt;
    for (size_t i = 0; i < n; ++i) {
        m.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
        if (!nrm.empty()) m.normals.emplace_back(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
        if (!tan.empty())
            m.tangents.emplace_back(tan[4 * i], tan[4 * i + 1], tan[4 * i + 2], tan[4 * i + 3]);
        if (!uv.empty()) m.uvs.emplace_back(uv[2 * i], uv[2 * i + 1]);
        if (!uv1.empty()) m.uvs1.emplace_back(uv1[2 * i], uv1[2 * i + 1]);
        if (!col.empty())
            m.colors.emplace_back(col[4 * i], col[4 * i + 1], col[4 * i + 2], col[4 * i + 3]);
    }
    if (const json* v = Reader::member(o, "indices")) {
        std::string kp = child(p, "indices");
        if (!v->is_array() || v->size() % 3 != 0) {
            rd.error(kp, "expected a flat array of vertex indices, three per triangle");
            return std::nullopt;
        }
        m.indices.reserve(v->size());
        for (size_t i = 0; i < v->size(); ++i) {
            const json& e = (*v)[i];
            if (!e.is_number_unsigned() || e.get<uint64_t>() >= n) {
                rd.error(kp, "element " + std::to_string(i) + " (" + e.dump() +
                                 ") is not a vertex index below " + std::to_string(n));
                return std::nullopt;
            }
            m.indices.push_back(static_cast<uint32_t>(e.get<uint64_t>()));
        }
    }
    return m;
}

void merge_scene(SceneDesc& dst, SceneDesc src) {
    auto shift = [](int32_t id, size_t offset) {
        return id < 0 ? id : id + static_cast<int32_t>(offset);
    };
    size_t img0 = dst.images.size(), tex0 = dst.textures.size(), mat0 = dst.materials.size(),
           mesh0 = dst.meshes.size();
    dst.images.append(std::move(src.images));
    for (TextureDesc& t : src.textures) {
        t.image = shift(t.image, img0);
        dst.textures.push_back(std::move(t));
    }
    for (MaterialDesc& m : src.materials) {
        for (const TextureSlotInfo& f : kTextureSlots) (m.*f.member).texture = shift((m.*f.member).texture, tex0);
        dst.materials.push_back(std::move(m));
    }
    dst.meshes.append(std::move(src.meshes));
    for (ObjectDesc& o : src.objects) {
        o.mesh = shift(o.mesh, mesh0);
        o.material = shift(o.material, mat0);
        dst.objects.push_back(std::move(o));
    }
    for (CameraDesc& c : src.cameras) dst.cameras.push_back(std::move(c));
    for (LightDesc& l : src.lights) dst.lights.push_back(std::move(l));
}

std::optional<SceneDesc> import_model(Reader& rd, const json& o, const std::string& p,
                                      const fs::path& dir) {
    static const char* const known[] = {"file", "scene"};
    rd.check_keys(o, p, known);
    std::string file;
    rd.get(o, p, "file", file);
    int scene = -1;
    rd.get_int(o, p, "scene", scene, -1, std::numeric_limits<int>::max());
    fs::path full = (dir / fs::path(file)).lexically_normal();
    std::string ext = full.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::error_code ec;
    std::string fp = child(p, "file");
    if (ext != ".gltf" && ext != ".glb" && ext != ".obj") {
        rd.error(fp, "model file '" + file + "' is not .gltf, .glb or .obj");
        return std::nullopt;
    }
    if (!fs::is_regular_file(full, ec)) {
        rd.error(fp, "model file '" + full.string() + "' not found");
        return std::nullopt;
    }
    if (ext == ".obj" && scene >= 0) rd.warning(child(p, "scene"), "OBJ files have no scenes");
    LoadResult r = ext == ".obj" ? load_obj(full.string()) : load_gltf(full.string(), {scene});
    rd.diag().append(r.diagnostics);
    if (!r.scene) {
        rd.error(fp, "cannot import model file '" + file + "'");
        return std::nullopt;
    }
    tag_mesh_sources(*r.scene, full.string(), ext == ".obj" ? -1 : scene);
    return std::move(r.scene);
}

std::optional<MeshDesc> read_mesh_reference(Reader& rd, const json& o, const std::string& p,
                                            const fs::path& dir, ModelCache& cache) {
    static const char* const known[] = {"name", "file", "scene", "mesh"};
    rd.check_keys(o, p, known);
    int index = -1;
    rd.get_int(o, p, "mesh", index, 0, std::numeric_limits<int>::max());
    if (index < 0) return std::nullopt;  // get_int reported the bad value
    std::string file;
    rd.get(o, p, "file", file);
    int scene = -1;
    rd.get_int(o, p, "scene", scene, -1, std::numeric_limits<int>::max());
    std::string key = (dir / fs::path(file)).lexically_normal().string();
    ModelCache::Entry* e = nullptr;
    for (auto& c : cache.entries)
        if (c.file == key && c.scene == scene) e = &c;
    if (!e) {
        json ref = json::object({{"file", o.at("file")}});
        if (scene >= 0) ref["scene"] = scene;
        cache.entries.push_back({key, scene, import_model(rd, ref, p, dir), {}});
        e = &cache.entries.back();
        if (e->model) e->taken.assign(e->model->meshes.size(), false);
    }
    if (!e->model) return std::nullopt;  // import_model reported why
    auto n = e->model->meshes.size();
    if (static_cast<size_t>(index) >= n) {
        rd.error(child(p, "mesh"), "model file '" + file + "' has " + std::to_string(n) +
                                        " meshes, not " + std::to_string(index + 1) +
                                        " (did it change since the scene was saved?)");
        return std::nullopt;
    }
    auto i = static_cast<size_t>(index);
    MeshDesc m = e->taken[i] ? e->model->meshes[i] : std::move(e->model->meshes[i]);
    e->taken[i] = true;
    if (Reader::member(o, "name")) rd.get(o, p, "name", m.name);
    return m;
}

ObjectDesc read_object(Reader& rd, const json& o, const std::string& p,
                       const std::vector<MeshId>& mesh_ids, size_t materials) {
    static const char* const known[] = {"name", "shape", "mesh", "material", "transform",
                                        "visible"};
    rd.check_keys(o, p, known);
    ObjectDesc ob;
    rd.get(o, p, "name", ob.name);
    int shape = static_cast<int>(ob.shape);
    rd.get_enum(o, p, "shape", shape, kShapes);
    ob.shape = static_cast<ShapeKind>(shape);
    int mesh = -1;
    rd.get_index(o, p, "mesh", mesh, mesh_ids.size(), "mesh");
    if (mesh >= 0) {
        ob.mesh = mesh_ids[static_cast<size_t>(mesh)];
        if (ob.mesh < 0)
            rd.error(child(p, "mesh"), "mesh " + std::to_string(mesh) +
                                           " is a model file: its own objects are imported");
    }
    if (ob.shape == ShapeKind::Mesh && ob.mesh < 0 && !Reader::member(o, "mesh"))
        rd.error(p, "shape \"mesh\" needs a \"mesh\" index");
    rd.get_index(o, p, "material", ob.material, materials, "material");
    rd.get_transform(o, p, "transform", ob.transform);
    rd.get(o, p, "visible", ob.visible);
    return ob;
}

CameraDesc read_camera(Reader& rd, const json& o, const std::string& p) {
    static const char* const known[] = {"name", "position", "target", "up", "orthographic",
                                        "ortho_height", "vfov_deg", "aspect", "aperture_radius",
                                        "fstop", "focus_distance"};
    rd.check_keys(o, p, known);
    CameraDesc c;
    rd.get(o, p, "name", c.name);
    rd.get_vec(o, p, "position", c.position);
    rd.get_vec(o, p, "target", c.target);
    rd.get_vec(o, p, "up", c.up);
    rd.get(o, p, "orthographic", c.orthographic);
    rd.get(o, p, "ortho_height", c.ortho_height);
    rd.get(o, p, "vfov_deg", c.vfov_deg);
    rd.get(o, p, "aspect", c.aspect);
    rd.get(o, p, "aperture_radius", c.aperture_radius);
    rd.get(o, p, "fstop", c.fstop);
    rd.get(o, p, "focus_distance", c.focus_distance);
    return c;
}

}  // namespace ptcr::native
