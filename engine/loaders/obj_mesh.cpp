// OBJ meshes: attribute checks, vertex welding per (position, normal, texcoord), generated
// normals by smoothing group (engine/loaders/obj_internal.h).
#include <cmath>

#include "engine/loaders/obj_internal.h"

namespace ptcr::obj {

namespace {

/// Longest chain walked when de-duplicating: a position used with more distinct
/// (texcoord, normal) pairs than this just gets duplicate vertices (harmless), which bounds the
/// work for pathological files.
constexpr int kMaxChain = 64;

}  // namespace

AttribValidity check_attributes(const tinyobj::attrib_t& a, const ObjScan& scan) {
    AttribValidity v;
    const size_t nv = a.vertices.size() / 3, nn = a.normals.size() / 3, nt = a.texcoords.size() / 2;
    v.position.assign(nv, 1);
    v.normal.assign(nn, 1);
    v.texcoord.assign(nt, 1);
    for (size_t i = 0; i < nv; ++i) {
        const float* p = &a.vertices[3 * i];
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) v.position[i] = 0;
    }
    for (size_t i = 0; i < nn; ++i) {
        const float* n = &a.normals[3 * i];
        const glm::dvec3 d(n[0], n[1], n[2]);
        const double l2 = glm::dot(d, d);
        const bool ok = std::isfinite(l2) && l2 > 0.0;
        if (!ok) v.normal[i] = 0;
    }
    for (size_t i = 0; i < nt; ++i)
        if (!(std::isfinite(a.texcoords[2 * i]) && std::isfinite(a.texcoords[2 * i + 1])))
            v.texcoord[i] = 0;
    for (const BadAttr& b : scan.bad_v)
        if (b.ordinal < nv) v.position[b.ordinal] = 0;
    for (const BadAttr& b : scan.bad_vn)
        if (b.ordinal < nn) v.normal[b.ordinal] = 0;
    for (const BadAttr& b : scan.bad_vt)
        if (b.ordinal < nt) v.texcoord[b.ordinal] = 0;
    for (uint8_t ok : v.position) v.bad_positions += !ok;
    for (uint8_t ok : v.normal) v.bad_normals += !ok;
    for (uint8_t ok : v.texcoord) v.bad_texcoords += !ok;
    return v;
}

MeshDesc build_mesh(const tinyobj::attrib_t& a, const tinyobj::mesh_t& m,
                    const std::vector<uint32_t>* faces, const AttribValidity& ok,
                    MeshScratch& scratch, BuildStats& stats) {
    const int64_t nv = static_cast<int64_t>(a.vertices.size() / 3);
    const int64_t nn = static_cast<int64_t>(a.normals.size() / 3);
    const int64_t nt = static_cast<int64_t>(a.texcoords.size() / 2);
    const bool has_colors = a.colors.size() == a.vertices.size() && nv > 0;
    const bool has_groups = m.smoothing_group_ids.size() == m.num_face_vertices.size();
    const size_t nfaces = faces ? faces->size() : m.num_face_vertices.size();
    auto face_at = [&](size_t i) -> size_t { return faces ? (*faces)[i] : i; };
    bool smooth_all = true;
    if (has_groups)
        for (size_t i = 0; i < nfaces && smooth_all; ++i)
            smooth_all = m.smoothing_group_ids[face_at(i)] == 0;

    if (scratch.vertex_head.size() < static_cast<size_t>(nv)) {
        scratch.vertex_head.assign(static_cast<size_t>(nv), -1);
        scratch.slot_head.assign(static_cast<size_t>(nv), -1);
    }

    MeshDesc out;
    // Closed triangle meshes have about half as many vertices as triangles.
    const size_t guess = nfaces / 2 + 16;
    out.positions.reserve(guess);
    out.normals.reserve(guess);
    out.indices.reserve(nfaces * 3);
    std::vector<uint32_t> v_pos;  // OBJ position of each vertex
    std::vector<int32_t> v_tex;   // OBJ texcoord, -1 = none
    std::vector<int64_t> v_key;   // OBJ normal (>= 0) or -1 - smoothing group (generated)
    std::vector<int32_t> v_next;  // next vertex using the same position
    std::vector<int32_t> v_slot;  // smoothing slot (generated normals), -1 = none
    v_pos.reserve(guess);
    v_tex.reserve(guess);
    v_key.reserve(guess);
    v_next.reserve(guess);
    v_slot.reserve(guess);
    std::vector<uint32_t> s_group;  // smoothing slots: (position, group) -> summed face normals
    std::vector<int32_t> s_next;
    std::vector<Vec3> s_sum;
    bool any_uv = false;

    auto slot_for = [&](uint32_t pos, uint32_t group) -> int32_t {
        int walked = 0;
        for (int32_t s = scratch.slot_head[pos]; s >= 0 && walked < kMaxChain;
             s = s_next[static_cast<size_t>(s)], ++walked)
            if (s_group[static_cast<size_t>(s)] == group) return s;
        auto s = static_cast<int32_t>(s_group.size());
        s_group.push_back(group);
        s_next.push_back(scratch.slot_head[pos]);
        s_sum.push_back(Vec3(0.0f));
        scratch.slot_head[pos] = s;
        return s;
    };

    for (size_t i = 0; i < nfaces; ++i) {
        const size_t f = face_at(i);
        const tinyobj::index_t* idx = &m.indices[3 * f];
        bool in_range = true, finite = true;
        for (int k = 0; k < 3; ++k) {
            const int64_t vi = idx[k].vertex_index;
            if (vi < 0 || vi >= nv)
                in_range = false;
            else if (!ok.position[static_cast<size_t>(vi)])
                finite = false;
        }
        if (!in_range) {
            ++stats.bad_index_faces;
            continue;
        }
        if (!finite) {
            ++stats.bad_position_faces;
            continue;
        }
        Vec3 p[3];
        for (int k = 0; k < 3; ++k) {
            const float* q = &a.vertices[3 * static_cast<size_t>(idx[k].vertex_index)];
            p[k] = Vec3(q[0], q[1], q[2]);
        }
        const Vec3 fn = glm::cross(p[1] - p[0], p[2] - p[0]);  // |fn| = 2 x area
        const uint32_t group = has_groups && !smooth_all ? m.smoothing_group_ids[f] : 0u;
        const bool flat = !smooth_all && group == 0;

        for (int k = 0; k < 3; ++k) {
            const auto pos = static_cast<uint32_t>(idx[k].vertex_index);
            const int64_t ni = idx[k].normal_index, ti = idx[k].texcoord_index;
            const bool has_n = ni >= 0 && ni < nn && ok.normal[static_cast<size_t>(ni)];
            const bool has_t = ti >= 0 && ti < nt && ok.texcoord[static_cast<size_t>(ti)];
            if (ni != -1 && !has_n) ++stats.bad_normal_refs;
            if (ti != -1 && !has_t) ++stats.bad_texcoord_refs;
            const int32_t tex = has_t ? static_cast<int32_t>(ti) : -1;
            const int64_t key = has_n ? ni : -1 - int64_t(group);
            const bool shared = has_n || !flat;  // flat generated vertices belong to one face

            int32_t found = -1;
            if (shared) {
                int walked = 0;
                for (int32_t v = scratch.vertex_head[pos]; v >= 0 && walked < kMaxChain;
                     v = v_next[static_cast<size_t>(v)], ++walked) {
                    if (v_tex[static_cast<size_t>(v)] == tex &&
                        v_key[static_cast<size_t>(v)] == key) {
                        found = v;
                        break;
                    }
                }
            }
            if (found < 0) {
                found = static_cast<int32_t>(out.positions.size());
                out.positions.push_back(p[k]);
                if (has_n) {
                    // In double: a tiny but valid float normal must not underflow to 0/0.
                    const float* q = &a.normals[3 * static_cast<size_t>(ni)];
                    out.normals.push_back(Vec3(glm::normalize(glm::dvec3(q[0], q[1], q[2]))));
                } else {
                    // Flat: this face's normal now; smooth: summed below, filled at the end.
                    const float len = glm::length(fn);
                    out.normals.push_back(flat && len > 0.0f ? fn / len : Vec3(0.0f, 0.0f, 1.0f));
                }
                if (has_t && !any_uv) {
                    out.uvs.reserve(out.positions.capacity());
                    out.uvs.resize(out.positions.size() - 1, Vec2(0.0f));
                    any_uv = true;
                }
                if (any_uv) {
                    const float* q = has_t ? &a.texcoords[2 * static_cast<size_t>(ti)] : nullptr;
                    out.uvs.push_back(q ? Vec2(q[0], 1.0f - q[1])
                                        : Vec2(0.0f));  // OBJ bottom-left -> top-left
                }
                if (has_colors) {
                    const float* c = &a.colors[3 * static_cast<size_t>(pos)];
                    out.colors.push_back(Vec4(clamp01(c[0]), clamp01(c[1]), clamp01(c[2]), 1.0f));
                }
                v_pos.push_back(pos);
                v_tex.push_back(tex);
                v_key.push_back(key);
                v_slot.push_back(!has_n && !flat ? slot_for(pos, group) : -1);
                v_next.push_back(shared ? scratch.vertex_head[pos] : -1);
                if (shared) scratch.vertex_head[pos] = found;
            }
            out.indices.push_back(static_cast<uint32_t>(found));
            const int32_t slot = v_slot[static_cast<size_t>(found)];
            if (slot >= 0) s_sum[static_cast<size_t>(slot)] += fn;
        }
    }

    // Smooth generated normals. A sum that cancels out (a sheet folded onto itself, or only
    // degenerate faces) takes the normal of the first non-degenerate face using the vertex.
    bool cancelled = false;
    for (size_t v = 0; v < v_slot.size(); ++v) {
        if (v_slot[v] < 0) continue;
        const Vec3 sum = s_sum[static_cast<size_t>(v_slot[v])];
        const float len = glm::length(sum);
        if (len > 0.0f && std::isfinite(len))
            out.normals[v] = sum / len;
        else
            cancelled = true;
    }
    if (cancelled) {
        std::vector<uint8_t> fixed(out.positions.size(), 0);
        for (size_t t = 0; t + 2 < out.indices.size(); t += 3) {
            const uint32_t* tri = &out.indices[t];
            const Vec3 fn = glm::cross(out.positions[tri[1]] - out.positions[tri[0]],
                                       out.positions[tri[2]] - out.positions[tri[0]]);
            const float len = glm::length(fn);
            if (!(len > 0.0f) || !std::isfinite(len)) continue;
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = tri[k];
                if (fixed[v] || v_slot[v] < 0) continue;
                const float sl = glm::length(s_sum[static_cast<size_t>(v_slot[v])]);
                if (sl > 0.0f && std::isfinite(sl)) continue;
                out.normals[v] = fn / len;
                fixed[v] = 1;
            }
        }
    }
    for (uint32_t pos : v_pos) scratch.vertex_head[pos] = scratch.slot_head[pos] = -1;
    return out;
}

void ensure_triangles(tinyobj::mesh_t& m) {
    bool all3 = true;
    for (unsigned char n : m.num_face_vertices) all3 = all3 && n == 3;
    if (all3 && m.indices.size() == 3 * m.num_face_vertices.size()) return;
    tinyobj::mesh_t t;
    size_t off = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
        const size_t n = m.num_face_vertices[f];
        if (off + n > m.indices.size()) break;
        for (size_t k = 1; k + 1 < n; ++k) {  // fan
            t.indices.push_back(m.indices[off]);
            t.indices.push_back(m.indices[off + k]);
            t.indices.push_back(m.indices[off + k + 1]);
            t.num_face_vertices.push_back(3);
            t.material_ids.push_back(f < m.material_ids.size() ? m.material_ids[f] : -1);
            t.smoothing_group_ids.push_back(
                f < m.smoothing_group_ids.size() ? m.smoothing_group_ids[f] : 0);
        }
        off += n;
    }
    m = std::move(t);
}

}  // namespace ptcr::obj
