// glTF mesh primitives to MeshDesc: triangle topologies, attributes, validation, and the
// normals and tangents the spec asks importers to generate when a file leaves them out.
#include <algorithm>
#include <cmath>

#include "engine/loaders/gltf_internal.h"

namespace ptcr::gltf {

namespace {

const char* mode_name(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return "POINTS";
        case TINYGLTF_MODE_LINE:
            return "LINES";
        case TINYGLTF_MODE_LINE_LOOP:
            return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP:
            return "LINE_STRIP";
        case TINYGLTF_MODE_TRIANGLES:
            return "TRIANGLES";
        case TINYGLTF_MODE_TRIANGLE_STRIP:
            return "TRIANGLE_STRIP";
        case TINYGLTF_MODE_TRIANGLE_FAN:
            return "TRIANGLE_FAN";
        default:
            return "unknown";
    }
}

/// Triangle list from the primitive's vertex order (glTF 2.0 spec, "Topology types").
/// Triangles with a repeated vertex have no area (strips use them as restarts) and are dropped.
std::vector<uint32_t> to_triangle_list(const std::vector<uint32_t>& v, int mode) {
    std::vector<uint32_t> out;
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
        if (a == b || b == c || a == c) return;
        out.push_back(a);
        out.push_back(b);
        out.push_back(c);
    };
    const size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        out.reserve(n);
        for (size_t i = 0; i + 2 < n; i += 3) add(v[i], v[i + 1], v[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        out.reserve(n >= 3 ? 3 * (n - 2) : 0);
        // Odd triangles swap their last two vertices so every triangle keeps the strip's winding.
        for (size_t i = 0; i + 2 < n; ++i) {
            if (i % 2 == 0)
                add(v[i], v[i + 1], v[i + 2]);
            else
                add(v[i], v[i + 2], v[i + 1]);
        }
    } else {  // TRIANGLE_FAN
        out.reserve(n >= 3 ? 3 * (n - 2) : 0);
        for (size_t i = 1; i + 1 < n; ++i) add(v[i], v[i + 1], v[0]);
    }
    return out;
}

/// Reads an attribute with `min_c`..`max_c` components per vertex and `n` vertices. Reports
/// problems under `where` and returns nullopt, or the data with non-finite values zeroed.
std::optional<FloatData> read_attribute(Context& ctx, const tinygltf::Primitive& prim,
                                        const char* name, int min_c, int max_c, size_t n,
                                        const std::string& where) {
    auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return std::nullopt;
    const std::string w = where + ".attributes." + name;
    auto d = read_floats(ctx, it->second, w);
    if (!d) {
        ctx.info(w + ": attribute ignored");
        return std::nullopt;
    }
    if (d->components < min_c || d->components > max_c) {
        ctx.warning(w + ": has " + std::to_string(d->components) + " components per element " +
                    "(expected " + std::to_string(min_c) +
                    (max_c > min_c ? " or " + std::to_string(max_c) : std::string()) +
                    "); attribute ignored");
        return std::nullopt;
    }
    if (d->count != n) {
        ctx.warning(w + ": count " + std::to_string(d->count) + " differs from POSITION's " +
                    std::to_string(n) + "; attribute ignored");
        return std::nullopt;
    }
    size_t bad = 0;
    for (float& x : d->values)
        if (!std::isfinite(x)) {
            x = 0.0f;
            ++bad;
        }
    if (bad) ctx.warning(w + ": " + std::to_string(bad) + " non-finite values replaced by 0");
    return d;
}

/// Appends a copy of vertex `v` (every attribute) and returns the copy's index.
uint32_t copy_vertex(MeshDesc& m, uint32_t v) {
    auto dup = [v](auto& a) {
        if (!a.empty()) a.push_back(a[v]);
    };
    dup(m.positions);
    dup(m.normals);
    dup(m.tangents);
    dup(m.uvs);
    dup(m.uvs1);
    dup(m.colors);
    return static_cast<uint32_t>(m.positions.size() - 1);
}

Vec3 any_perpendicular(const Vec3& n) {
    Vec3 a = std::fabs(n.x) < 0.9f ? Vec3(1.0f, 0.0f, 0.0f) : Vec3(0.0f, 1.0f, 0.0f);
    Vec3 t = glm::cross(n, a);
    float l = glm::length(t);
    return l > 0.0f ? t / l : Vec3(1.0f, 0.0f, 0.0f);
}

/// Angle at `p` between the edges to `a` and `b` (MikkTSpace weights tangents by it).
float corner_angle(const Vec3& p, const Vec3& a, const Vec3& b) {
    Vec3 u = a - p, v = b - p;
    float lu = glm::length(u), lv = glm::length(v);
    if (!(lu > 0.0f) || !(lv > 0.0f)) return 0.0f;
    return std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0f, 1.0f));
}

}  // namespace

void generate_flat_normals(MeshDesc& m) {
    MeshDesc out;
    out.name = std::move(m.name);
    const size_t nt = m.indices.size() / 3;
    out.positions.reserve(3 * nt);
    out.normals.reserve(3 * nt);
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* tri = &m.indices[3 * t];
        Vec3 fn = glm::cross(m.positions[tri[1]] - m.positions[tri[0]],
                             m.positions[tri[2]] - m.positions[tri[0]]);
        float l = glm::length(fn);
        fn = l > 0.0f && std::isfinite(l) ? fn / l : Vec3(0.0f, 0.0f, 1.0f);
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = tri[k];
            out.positions.push_back(m.positions[v]);
            out.normals.push_back(fn);
            if (!m.uvs.empty()) out.uvs.push_back(m.uvs[v]);
            if (!m.uvs1.empty()) out.uvs1.push_back(m.uvs1[v]);
            if (!m.colors.empty()) out.colors.push_back(m.colors[v]);
            out.indices.push_back(static_cast<uint32_t>(3 * t + static_cast<size_t>(k)));
        }
    }
    // Spec: with generated normals, provided tangents must be ignored.
    m = std::move(out);
}

void generate_tangents(MeshDesc& m, int uv_set) {
    const std::vector<Vec2>& uv = uv_set == 1 ? m.uvs1 : m.uvs;
    const size_t n = m.positions.size();
    if (m.normals.size() != n || uv.size() != n) return;
    const size_t nt = m.indices.size() / 3;
    // Two accumulators per vertex: one for unmirrored triangles, one for mirrored ones.
    std::vector<Vec3> acc(2 * n, Vec3(0.0f));
    std::vector<uint8_t> used(2 * n, 0);
    std::vector<uint8_t> mirrored(nt, 0);
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* tri = &m.indices[3 * t];
        const Vec3 &p0 = m.positions[tri[0]], &p1 = m.positions[tri[1]], &p2 = m.positions[tri[2]];
        const Vec3 e1 = p1 - p0, e2 = p2 - p0;
        const Vec2 d1 = uv[tri[1]] - uv[tri[0]], d2 = uv[tri[2]] - uv[tri[0]];
        const float r = d1.x * d2.y - d2.x * d1.y;
        if (!(std::fabs(r) > 1e-20f)) continue;  // no UV area: the tangent is undefined
        const Vec3 dpdu = (e1 * d2.y - e2 * d1.y) / r;
        const Vec3 dpdv = (e2 * d1.x - e1 * d2.x) / r;
        const float lu = glm::length(dpdu);
        if (!(lu > 0.0f) || !std::isfinite(lu)) continue;
        // glTF's v grows downwards, so the bitangent (texture "up", +Y of a normal map) is
        // -dP/dv; the triangle is mirrored when it disagrees with cross(normal, tangent).
        const Vec3 nsum = m.normals[tri[0]] + m.normals[tri[1]] + m.normals[tri[2]];
        const bool mir = glm::dot(glm::cross(nsum, dpdu), -dpdv) < 0.0f;
        mirrored[t] = mir;
        const Vec3 tdir = dpdu / lu;
        const Vec3* p[3] = {&p0, &p1, &p2};
        for (int k = 0; k < 3; ++k) {
            const size_t slot = 2 * size_t(tri[k]) + (mir ? 1 : 0);
            acc[slot] += tdir * corner_angle(*p[k], *p[(k + 1) % 3], *p[(k + 2) % 3]);
            used[slot] = 1;
        }
    }
    // A vertex used by both kinds of triangle is split: mirrored triangles get a copy.
    std::vector<uint32_t> mirror_copy(n, UINT32_MAX);
    for (size_t v = 0; v < n; ++v)
        if (used[2 * v] && used[2 * v + 1])
            mirror_copy[v] = copy_vertex(m, static_cast<uint32_t>(v));
    for (size_t t = 0; t < nt; ++t) {
        if (!mirrored[t]) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t& v = m.indices[3 * t + static_cast<size_t>(k)];
            if (v < n && mirror_copy[v] != UINT32_MAX) v = mirror_copy[v];
        }
    }
    const size_t total = m.positions.size();
    m.tangents.assign(total, Vec4(1.0f, 0.0f, 0.0f, 1.0f));
    auto finish = [&](size_t v, const Vec3& a, float w) {
        const Vec3 nv = m.normals[v];
        Vec3 t = a - nv * glm::dot(nv, a);  // Gram-Schmidt
        float l = glm::length(t);
        t = l > 1e-12f && std::isfinite(l) ? t / l : any_perpendicular(nv);
        m.tangents[v] = Vec4(t, w);
    };
    for (size_t v = 0; v < n; ++v) {
        const bool pos = used[2 * v], neg = used[2 * v + 1];
        if (pos) finish(v, acc[2 * v], 1.0f);
        if (neg) finish(pos ? mirror_copy[v] : v, acc[2 * v + 1], -1.0f);
        if (!pos && !neg) finish(v, Vec3(0.0f), 1.0f);
    }
}

std::optional<MeshDesc> build_primitive(Context& ctx, int mesh_index, int prim_index,
                                        int tangent_uv_set) {
    const tinygltf::Mesh& mesh = ctx.model.meshes[static_cast<size_t>(mesh_index)];
    const tinygltf::Primitive& prim = mesh.primitives[static_cast<size_t>(prim_index)];
    const std::string where =
        json_path("meshes", mesh_index) + json_path(".primitives", prim_index);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP)
            ctx.warning(where + ": mode " + mode_name(mode) + " is not rendered (only " +
                        "triangles are); primitive skipped");
        else
            ctx.error(where + ": unknown mode " + std::to_string(mode) + "; primitive skipped");
        return std::nullopt;
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
        ctx.warning(where + ".attributes: no POSITION; primitive skipped");
        return std::nullopt;
    }
    auto pos = read_floats(ctx, pos_it->second, where + ".attributes.POSITION");
    if (!pos || pos->components != 3) {
        if (pos)
            ctx.error(where + ".attributes.POSITION: must be VEC3; primitive skipped");
        else
            ctx.info(where + ": primitive skipped");
        return std::nullopt;
    }
    const size_t n = pos->count;
    MeshDesc m;
    m.name = mesh.name.empty() ? json_path("mesh", mesh_index) : mesh.name;
    if (mesh.primitives.size() > 1) m.name += "/" + std::to_string(prim_index);
    m.positions.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const float* p = pos->at(i);
        m.positions[i] = Vec3(p[0], p[1], p[2]);
        if (!is_finite(m.positions[i])) {
            ctx.error(where + ".attributes.POSITION: vertex " + std::to_string(i) +
                      " is not finite (NaN or infinity); primitive skipped");
            return std::nullopt;
        }
    }
    pos.reset();

    std::vector<uint32_t> order;
    if (prim.indices >= 0) {
        auto idx = read_uints(ctx, prim.indices, where + ".indices");
        if (!idx) {
            ctx.info(where + ": primitive skipped");
            return std::nullopt;
        }
        for (size_t k = 0; k < idx->size(); ++k)
            if ((*idx)[k] >= n) {
                ctx.error(where + ".indices: element " + std::to_string(k) + " = " +
                          std::to_string((*idx)[k]) + " is out of range (POSITION has " +
                          std::to_string(n) + " vertices); primitive skipped");
                return std::nullopt;
            }
        order = std::move(*idx);
    } else {
        order.resize(n);
        for (size_t i = 0; i < n; ++i) order[i] = static_cast<uint32_t>(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && order.size() % 3 != 0)
        ctx.warning(where + ": " + std::to_string(order.size()) + " vertices is not a multiple " +
                    "of 3; the last " + std::to_string(order.size() % 3) + " are ignored");
    m.indices = to_triangle_list(order, mode);
    order = {};
    if (m.indices.empty()) {
        ctx.warning(where + ": no triangles with three distinct vertices; primitive skipped");
        return std::nullopt;
    }

    if (auto d = read_attribute(ctx, prim, "NORMAL", 3, 3, n, where)) {
        m.normals.resize(n);
        for (size_t i = 0; i < n; ++i) m.normals[i] = Vec3(d->at(i)[0], d->at(i)[1], d->at(i)[2]);
    }
    if (auto d = read_attribute(ctx, prim, "TANGENT", 4, 4, n, where)) {
        m.tangents.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const float* t = d->at(i);
            m.tangents[i] = Vec4(t[0], t[1], t[2], t[3] < 0.0f ? -1.0f : 1.0f);
        }
    }
    const char* uv_names[2] = {"TEXCOORD_0", "TEXCOORD_1"};
    for (int s = 0; s < 2; ++s)
        if (auto d = read_attribute(ctx, prim, uv_names[s], 2, 2, n, where)) {
            std::vector<Vec2>& uv = s == 0 ? m.uvs : m.uvs1;
            uv.resize(n);
            for (size_t i = 0; i < n; ++i) uv[i] = Vec2(d->at(i)[0], d->at(i)[1]);
        }
    if (auto d = read_attribute(ctx, prim, "COLOR_0", 3, 4, n, where)) {
        m.colors.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const float* c = d->at(i);
            m.colors[i] = Vec4(c[0], c[1], c[2], d->components == 4 ? c[3] : 1.0f);
        }
    }

    if (m.normals.empty()) generate_flat_normals(m);
    if (tangent_uv_set >= 0 && m.tangents.empty()) {
        const bool has_uv = !(tangent_uv_set == 1 ? m.uvs1 : m.uvs).empty();
        if (has_uv)
            generate_tangents(m, tangent_uv_set);
        else
            ctx.warning(where + ": the material's normal map uses TEXCOORD_" +
                        std::to_string(tangent_uv_set) + ", which the primitive lacks; " +
                        "no tangents generated");
    }
    return m;
}

}  // namespace ptcr::gltf
