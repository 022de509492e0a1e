// glTF scene graph: node transforms (TRS, matrices, EXT_mesh_gpu_instancing) composed as
// parent * child, mesh instances, cameras (KHR cameras look down -Z) and KHR_lights_punctual.
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/loaders/gltf_internal.h"

namespace ptcr::gltf {

namespace {

bool finite_matrix(const Mat4d& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

/// T * R * S with R from a unit quaternion (x, y, z, w), as glTF composes node transforms.
Mat4d trs(const Vec3d& t, glm::dvec4 q, const Vec3d& s) {
    const double len = glm::length(q);
    q = len > 0.0 ? q / len : glm::dvec4(0, 0, 0, 1);
    const double x = q.x, y = q.y, z = q.z, w = q.w;
    Mat4d m(1.0);
    m[0] = glm::dvec4(1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0) * s.x;
    m[1] = glm::dvec4(2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0) * s.y;
    m[2] = glm::dvec4(2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0) * s.z;
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

Mat4d local_transform(Context& ctx, const tinygltf::Node& n, int index) {
    const std::string w = json_path("nodes", index);
    Mat4d m(1.0);
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) {
            ctx.warning(w + ".matrix: needs 16 numbers, has " + std::to_string(n.matrix.size()) +
                        "; using identity");
            return m;
        }
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = n.matrix[static_cast<size_t>(4 * c + r)];
        if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) {
            ctx.warning(w + ".matrix: not affine (last row is not 0 0 0 1); last row ignored");
            m[0][3] = m[1][3] = m[2][3] = 0.0;
            m[3][3] = 1.0;
        }
    } else {
        Vec3d t(0.0), s(1.0);
        glm::dvec4 q(0, 0, 0, 1);
        auto get = [&](const std::vector<double>& v, size_t size, const char* what, double* out) {
            if (v.empty()) return;
            if (v.size() != size) {
                ctx.warning(w + "." + what + ": needs " + std::to_string(size) +
                            " numbers; ignored");
                return;
            }
            std::copy(v.begin(), v.end(), out);
        };
        get(n.translation, 3, "translation", &t.x);
        get(n.rotation, 4, "rotation", &q.x);
        get(n.scale, 3, "scale", &s.x);
        if (!n.rotation.empty() && !(glm::length(q) > 0.0))
            ctx.warning(w + ".rotation: zero quaternion; using no rotation");
        m = trs(t, q, s);
    }
    if (!finite_matrix(m)) {
        ctx.warning(w + ": transform is not finite; using identity");
        m = Mat4d(1.0);
    }
    return m;
}

/// EXT_mesh_gpu_instancing: one local transform per instance (identity when the node has
/// none). Empty when the instancing data cannot be read (the node's mesh is then skipped).
std::vector<Mat4d> instance_transforms(Context& ctx, const tinygltf::Node& n, int index) {
    const tinygltf::Value* ext = find_extension(n.extensions, "EXT_mesh_gpu_instancing");
    if (!ext) return {Mat4d(1.0)};
    const std::string w = json_path("nodes", index) + ".extensions.EXT_mesh_gpu_instancing";
    const tinygltf::Value* attrs = member(*ext, "attributes");
    if (!attrs || !attrs->IsObject()) {
        ctx.warning(w + ": no attributes; instancing ignored");
        return {Mat4d(1.0)};
    }
    std::optional<FloatData> data[3];
    const char* names[3] = {"TRANSLATION", "ROTATION", "SCALE"};
    const int comps[3] = {3, 4, 3};
    size_t count = 0;
    bool any = false;
    for (int k = 0; k < 3; ++k) {
        int acc = integer(*attrs, names[k], -1);
        if (acc < 0) continue;
        const std::string aw = w + ".attributes." + names[k];
        data[k] = read_floats(ctx, acc, aw);
        if (!data[k]) return {};
        if (data[k]->components != comps[k] || (any && data[k]->count != count)) {
            ctx.error(aw + ": must be VEC" + std::to_string(comps[k]) + " with one element per " +
                      "instance; the node's mesh is skipped");
            return {};
        }
        count = data[k]->count;
        any = true;
    }
    std::vector<Mat4d> out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        Vec3d t(0.0), s(1.0);
        glm::dvec4 q(0, 0, 0, 1);
        if (data[0]) t = Vec3d(data[0]->at(i)[0], data[0]->at(i)[1], data[0]->at(i)[2]);
        if (data[1])
            q = glm::dvec4(data[1]->at(i)[0], data[1]->at(i)[1], data[1]->at(i)[2],
                           data[1]->at(i)[3]);
        if (data[2]) s = Vec3d(data[2]->at(i)[0], data[2]->at(i)[1], data[2]->at(i)[2]);
        Mat4d m = trs(t, q, s);
        out.push_back(finite_matrix(m) ? m : Mat4d(1.0));
    }
    return out;
}

/// The MeshId of meshes[mesh].primitives[prim] (built on first use; -1 when skipped).
MeshId primitive_mesh(Context& ctx, int mesh, int prim, MaterialId material) {
    MeshId& cached = ctx.primitive_meshes[static_cast<size_t>(mesh)][static_cast<size_t>(prim)];
    if (cached != Context::kUnset) return cached;
    const int uv_set = normal_map_uv_set(ctx.scene.materials[static_cast<size_t>(material)]);
    auto m = build_primitive(ctx, mesh, prim, uv_set);
    cached = m ? ctx.scene.add_mesh(std::move(*m)) : -1;
    return cached;
}

std::string node_name(const tinygltf::Node& n, int index) {
    return n.name.empty() ? json_path("nodes", index) : n.name;
}

void add_mesh_objects(Context& ctx, const tinygltf::Node& n, int index, const Mat4d& world) {
    const tinygltf::Model& model = ctx.model;
    if (n.mesh < 0) return;
    if (static_cast<size_t>(n.mesh) >= model.meshes.size()) {
        ctx.error(json_path("nodes", index) + ".mesh: mesh " + std::to_string(n.mesh) +
                  " does not exist (the file has " + std::to_string(model.meshes.size()) + ")");
        return;
    }
    const std::vector<Mat4d> instances = instance_transforms(ctx, n, index);
    const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(n.mesh)];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const int pi = static_cast<int>(p);
        const std::string pw = json_path("meshes", n.mesh) + json_path(".primitives", pi);
        MaterialId mat = material_id(ctx, mesh.primitives[p].material, pw + ".material");
        MeshId id = primitive_mesh(ctx, n.mesh, pi, mat);
        if (id < 0) continue;
        std::string name = node_name(n, index);
        if (mesh.primitives.size() > 1) name += "/" + std::to_string(p);
        for (size_t i = 0; i < instances.size(); ++i) {
            ObjectDesc o;
            o.name = instances.size() > 1 ? name + "#" + std::to_string(i) : name;
            o.shape = ShapeKind::Mesh;
            o.mesh = id;
            o.material = mat;
            o.transform = world * instances[i];
            ctx.scene.add_object(std::move(o));
        }
    }
}

/// A camera at the node; returns its view direction (for placing the target later).
std::optional<Vec3d> add_camera(Context& ctx, const tinygltf::Node& n, int index,
                                const Mat4d& world) {
    const tinygltf::Model& model = ctx.model;
    const std::string w = json_path("nodes", index) + ".camera";
    if (static_cast<size_t>(n.camera) >= model.cameras.size()) {
        ctx.warning(w + ": camera " + std::to_string(n.camera) + " does not exist; ignored");
        return std::nullopt;
    }
    const tinygltf::Camera& c = model.cameras[static_cast<size_t>(n.camera)];
    const std::string cw = json_path("cameras", n.camera);
    CameraDesc d;
    d.name = !c.name.empty() ? c.name : !n.name.empty() ? n.name : cw;
    // glTF cameras look down their local -Z with +Y up.
    const Vec3d pos = transform_point(world, Vec3d(0.0));
    Vec3d fwd = transform_vector(world, Vec3d(0, 0, -1));
    Vec3d up = transform_vector(world, Vec3d(0, 1, 0));
    const double lf = glm::length(fwd);
    up -= fwd * (glm::dot(up, fwd) / (lf * lf));
    const double lu = glm::length(up);
    if (!(lf > 0.0) || !(lu > 0.0) || !is_finite(pos) || !std::isfinite(lf) || !std::isfinite(lu)) {
        ctx.warning(json_path("nodes", index) + ": degenerate camera transform; camera ignored");
        return std::nullopt;
    }
    fwd /= lf;
    d.position = pos;
    d.target = pos + fwd;
    d.up = up / lu;
    if (c.type == "perspective") {
        const double yfov = c.perspective.yfov;
        if (yfov > 0.0 && yfov < 3.14159265358979323846)
            d.vfov_deg = glm::degrees(yfov);
        else
            ctx.warning(cw + ".perspective.yfov: must be in (0, pi); using 45 degrees");
        if (c.perspective.aspectRatio > 0.0) d.aspect = c.perspective.aspectRatio;
    } else if (c.type == "orthographic") {
        d.orthographic = true;
        const double xmag = std::fabs(c.orthographic.xmag), ymag = std::fabs(c.orthographic.ymag);
        if (ymag > 0.0 && std::isfinite(ymag))
            d.ortho_height = 2.0 * ymag;
        else
            ctx.warning(cw + ".orthographic.ymag: must be non-zero; using a height of 2");
        if (xmag > 0.0 && ymag > 0.0 && std::isfinite(xmag / ymag)) d.aspect = xmag / ymag;
    } else {
        ctx.warning(cw + ".type: unknown camera type '" + c.type + "'; camera ignored");
        return std::nullopt;
    }
    ctx.scene.add_camera(std::move(d));
    return fwd;
}

void add_light(Context& ctx, const tinygltf::Node& n, int index, const Mat4d& world) {
    const tinygltf::Value* ext = find_extension(n.extensions, "KHR_lights_punctual");
    if (!ext) return;
    const std::string w = json_path("nodes", index) + ".extensions.KHR_lights_punctual.light";
    const int li = integer(*ext, "light", -1);
    if (li < 0 || static_cast<size_t>(li) >= ctx.model.lights.size()) {
        ctx.warning(w + ": light " + std::to_string(li) + " does not exist; ignored");
        return;
    }
    const tinygltf::Light& l = ctx.model.lights[static_cast<size_t>(li)];
    const std::string lw = "extensions.KHR_lights_punctual." + json_path("lights", li);
    LightDesc d;
    d.name = !l.name.empty() ? l.name : !n.name.empty() ? n.name : json_path("lights", li);
    if (l.type == "point")
        d.kind = LightDesc::Kind::Point;
    else if (l.type == "spot")
        d.kind = LightDesc::Kind::Spot;
    else if (l.type == "directional")
        d.kind = LightDesc::Kind::Directional;
    else {
        ctx.warning(lw + ".type: unknown light type '" + l.type + "'; light ignored");
        return;
    }
    if (l.color.size() == 3) {
        d.color = Vec3(static_cast<float>(l.color[0]), static_cast<float>(l.color[1]),
                       static_cast<float>(l.color[2]));
    }
    if (!is_finite(d.color) || d.color.x < 0.0f || d.color.y < 0.0f || d.color.z < 0.0f) {
        ctx.warning(lw + ".color: must be non-negative; using white");
        d.color = Vec3(1.0f);
    }
    d.intensity = static_cast<float>(l.intensity);
    if (!(d.intensity >= 0.0f) || !std::isfinite(d.intensity)) {
        ctx.warning(lw + ".intensity: must be non-negative; using 1");
        d.intensity = 1.0f;
    }
    d.range = l.range > 0.0 && std::isfinite(l.range) ? static_cast<float>(l.range) : 0.0f;
    if (d.kind == LightDesc::Kind::Spot) {
        const float inner = static_cast<float>(l.spot.innerConeAngle);
        const float outer = static_cast<float>(l.spot.outerConeAngle);
        if (inner >= 0.0f && inner < outer && outer <= 0.5f * kPi) {
            d.inner_cone = inner;
            d.outer_cone = outer;
        } else {
            ctx.warning(lw + ".spot: needs 0 <= innerConeAngle < outerConeAngle <= pi/2; using " +
                        "the defaults (0, pi/4)");
        }
    }
    d.transform = world;
    ctx.scene.lights.push_back(std::move(d));
}

/// Walks the node tree from `roots` (iteratively, so deep trees cannot overflow the stack).
/// A node reached a second time (a cycle, or a second parent) is cut with a warning.
void walk_nodes(Context& ctx, const std::vector<int>& roots, const std::string& roots_path,
                std::vector<std::pair<CameraId, Vec3d>>* camera_dirs) {
    const auto& nodes = ctx.model.nodes;
    struct Item {
        int node;
        int parent;  // -1: a root of the scene
        Mat4d parent_world;
    };
    std::vector<int> parent_of(nodes.size(), -1);
    std::vector<uint8_t> visited(nodes.size(), 0);
    std::vector<Item> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, -1, Mat4d(1.0)});
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const std::string ref =
            item.parent < 0 ? roots_path : json_path("nodes", item.parent) + ".children";
        if (item.node < 0 || static_cast<size_t>(item.node) >= nodes.size()) {
            ctx.error(ref + ": node " + std::to_string(item.node) +
                      " does not exist (the file has " + std::to_string(nodes.size()) + " nodes)");
            continue;
        }
        const auto ni = static_cast<size_t>(item.node);
        if (visited[ni]) {
            bool cycle = false;
            for (int a = item.parent; a >= 0 && !cycle; a = parent_of[static_cast<size_t>(a)])
                cycle = a == item.node;
            ctx.warning(ref + ": " + json_path("nodes", item.node) +
                        (cycle ? " is its own ancestor (the node graph has a cycle)"
                               : " is already in the scene under another parent") +
                        "; this reference is cut");
            continue;
        }
        visited[ni] = 1;
        parent_of[ni] = item.parent;
        const tinygltf::Node& n = nodes[ni];
        const Mat4d world = item.parent_world * local_transform(ctx, n, item.node);
        add_mesh_objects(ctx, n, item.node, world);
        if (n.camera >= 0)
            if (auto dir = add_camera(ctx, n, item.node, world))
                camera_dirs->push_back({static_cast<CameraId>(ctx.scene.cameras.size() - 1), *dir});
        add_light(ctx, n, item.node, world);
        for (auto c = n.children.rbegin(); c != n.children.rend(); ++c)
            stack.push_back({*c, item.node, world});
    }
}

/// World bounds of every object (mesh bounds transformed corner by corner).
bool scene_bounds(const SceneDesc& s, Vec3d* lo, Vec3d* hi) {
    std::vector<std::pair<Vec3, Vec3>> mesh_box(s.meshes.size());
    for (size_t i = 0; i < s.meshes.size(); ++i) {
        Vec3 a(kInfinity), b(-kInfinity);
        for (const Vec3& p : s.meshes[i].positions) {
            a = glm::min(a, p);
            b = glm::max(b, p);
        }
        mesh_box[i] = {a, b};
    }
    *lo = Vec3d(std::numeric_limits<double>::infinity());
    *hi = -*lo;
    bool any = false;
    for (const ObjectDesc& o : s.objects) {
        if (o.mesh < 0 || static_cast<size_t>(o.mesh) >= s.meshes.size()) continue;
        const auto& [a, b] = mesh_box[static_cast<size_t>(o.mesh)];
        if (!(a.x <= b.x)) continue;
        for (int k = 0; k < 8; ++k) {
            Vec3d c(k & 1 ? b.x : a.x, k & 2 ? b.y : a.y, k & 4 ? b.z : a.z);
            Vec3d w = transform_point(o.transform, c);
            *lo = glm::min(*lo, w);
            *hi = glm::max(*hi, w);
            any = true;
        }
    }
    return any;
}

}  // namespace

void load_nodes(Context& ctx, const std::vector<int>& roots, const std::string& roots_path) {
    std::vector<std::pair<CameraId, Vec3d>> camera_dirs;
    walk_nodes(ctx, roots, roots_path, &camera_dirs);
    // Aim each camera's target at the depth of the scene's centre, so orbiting and depth of
    // field have a sensible pivot; the view direction is the file's either way.
    Vec3d lo, hi;
    if (camera_dirs.empty() || !scene_bounds(ctx.scene, &lo, &hi)) return;
    const Vec3d centre = 0.5 * (lo + hi);
    for (const auto& [id, dir] : camera_dirs) {
        CameraDesc& c = ctx.scene.cameras[static_cast<size_t>(id)];
        const double depth = glm::dot(centre - c.position, dir);
        if (depth > 1e-6 && std::isfinite(depth)) c.target = c.position + dir * depth;
    }
}

}  // namespace ptcr::gltf
