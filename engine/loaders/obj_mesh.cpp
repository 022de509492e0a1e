// OBJ meshes: attribute checks, vertex welding per (position, normal, texcoord), generated
// normals by smoothing group (engine/loaders/obj_internal.h).
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/loaders/obj_internal.h"

namespace ptcr::obj {

namespace {

/// Longest chain walked when de-duplicating: a position used with more distinct
/// (texcoord, normal) pairs than this just gets duplicate vertices (harmless), which bounds the
/// work for pathological files.
constexpr int kMaxChain = 64;

/// One face corner: its OBJ indices, which of them are usable, and the key it is welded by.
struct Corner {
    uint32_t pos;    ///< OBJ position
    int64_t ni, ti;  ///< OBJ normal and texcoord indices as written (-1 = none)
    bool has_n, has_t;
    int32_t tex;  ///< OBJ texcoord, -1 = none or unusable
    int64_t key;  ///< OBJ normal (>= 0) or -1 - smoothing group (generated)
    bool shared;  ///< may be welded with other faces' corners (flat generated ones are not)
};

/// The state of one build_mesh call: the mesh so far, where each of its vertices came from, and
/// the smoothing slots that sum face normals for generated normals.
class MeshBuilder {
  public:
    MeshBuilder(const tinyobj::attrib_t& a, const tinyobj::mesh_t& m,
                const std::vector<uint32_t>* faces, const AttribValidity& ok, MeshScratch& scratch,
                BuildStats& stats);

    /// Adds every face whose positions are in range and usable; counts the others.
    void add_faces();
    /// Normalises the summed generated normals; a sum that cancels out takes a face normal.
    void finish_normals();
    /// Clears the scratch entries this mesh used and hands the mesh over.
    MeshDesc take();

  private:
    size_t face_at(size_t i) const { return faces_ ? (*faces_)[i] : i; }
    bool usable(const tinyobj::index_t* idx);
    void add_face(size_t f);
    Corner corner_of(const tinyobj::index_t& ix, uint32_t group, bool flat);
    int32_t find_vertex(const Corner& c) const;
    int32_t add_vertex(const Corner& c, const Vec3& p, const Vec3& fn, uint32_t group, bool flat);
    int32_t slot_for(uint32_t pos, uint32_t group);
    void fix_cancelled_normals();

    const tinyobj::attrib_t& a_;
    const tinyobj::mesh_t& m_;
    const std::vector<uint32_t>* faces_;
    const AttribValidity& ok_;
    MeshScratch& scratch_;
    BuildStats& stats_;
    int64_t nv_, nn_, nt_;
    bool has_colors_, has_groups_, smooth_all_ = true;
    size_t nfaces_;

    MeshDesc out_;
    std::vector<uint32_t> v_pos_;    // OBJ position of each vertex
    std::vector<int32_t> v_tex_;     // OBJ texcoord, -1 = none
    std::vector<int64_t> v_key_;     // OBJ normal (>= 0) or -1 - smoothing group (generated)
    std::vector<int32_t> v_next_;    // next vertex using the same position
    std::vector<int32_t> v_slot_;    // smoothing slot (generated normals), -1 = none
    std::vector<uint32_t> s_group_;  // smoothing slots: (position, group) -> summed face normals
    std::vector<int32_t> s_next_;
    std::vector<Vec3> s_sum_;
    bool any_uv_ = false;
};

/// Reads the counts, decides whether the whole mesh is smoothed, and reserves the output.
MeshBuilder::MeshBuilder(const tinyobj::attrib_t& a, const tinyobj::mesh_t& m,
                         const std::vector<uint32_t>* faces, const AttribValidity& ok,
                         MeshScratch& scratch, BuildStats& stats)
    : a_(a),
      m_(m),
      faces_(faces),
      ok_(ok),
      scratch_(scratch),
      stats_(stats),
      nv_(static_cast<int64_t>(a.vertices.size() / 3)),
      nn_(static_cast<int64_t>(a.normals.size() / 3)),
      nt_(static_cast<int64_t>(a.texcoords.size() / 2)),
      has_colors_(a.colors.size() == a.vertices.size() && nv_ > 0),
      has_groups_(m.smoothing_group_ids.size() == m.num_face_vertices.size()),
      nfaces_(faces ? faces->size() : m.num_face_vertices.size()) {
    if (has_groups_)
        for (size_t i = 0; i < nfaces_ && smooth_all_; ++i)
            smooth_all_ = m_.smoothing_group_ids[face_at(i)] == 0;

    if (scratch_.vertex_head.size() < static_cast<size_t>(nv_)) {
        scratch_.vertex_head.assign(static_cast<size_t>(nv_), -1);
        scratch_.slot_head.assign(static_cast<size_t>(nv_), -1);
    }

    // Closed triangle meshes have about half as many vertices as triangles.
    const size_t guess = nfaces_ / 2 + 16;
    out_.positions.reserve(guess);
    out_.normals.reserve(guess);
    out_.indices.reserve(nfaces_ * 3);
    v_pos_.reserve(guess);
    v_tex_.reserve(guess);
    v_key_.reserve(guess);
    v_next_.reserve(guess);
    v_slot_.reserve(guess);
}

/// The smoothing slot of (position, group), made when new.
int32_t MeshBuilder::slot_for(uint32_t pos, uint32_t group) {
    int walked = 0;
    for (int32_t s = scratch_.slot_head[pos]; s >= 0 && walked < kMaxChain;
         s = s_next_[static_cast<size_t>(s)], ++walked)
        if (s_group_[static_cast<size_t>(s)] == group) return s;
    auto s = static_cast<int32_t>(s_group_.size());
    s_group_.push_back(group);
    s_next_.push_back(scratch_.slot_head[pos]);
    s_sum_.push_back(Vec3(0.0f));
    scratch_.slot_head[pos] = s;
    return s;
}

void MeshBuilder::add_faces() {
    for (size_t i = 0; i < nfaces_; ++i) add_face(face_at(i));
}

/// Whether the face's positions are in range and usable, counting it in the stats when not.
bool MeshBuilder::usable(const tinyobj::index_t* idx) {
    bool in_range = true, finite = true;
    for (int k = 0; k < 3; ++k) {
        const int64_t vi = idx[k].vertex_index;
        if (vi < 0 || vi >= nv_)
            in_range = false;
        else if (!ok_.position[static_cast<size_t>(vi)])
            finite = false;
    }
    if (!in_range) {
        ++stats_.bad_index_faces;
        return false;
    }
    if (!finite) {
        ++stats_.bad_position_faces;
        return false;
    }
    return true;
}

/// Adds triangle `f`: a vertex per corner (welded when one matches) and its face normal.
void MeshBuilder::add_face(size_t f) {
    const tinyobj::index_t* idx = &m_.indices[3 * f];
    if (!usable(idx)) return;
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) {
        const float* q = &a_.vertices[3 * static_cast<size_t>(idx[k].vertex_index)];
        p[k] = Vec3(q[0], q[1], q[2]);
    }
    const Vec3 fn = glm::cross(p[1] - p[0], p[2] - p[0]);  // |fn| = 2 x area
    const uint32_t group = has_groups_ && !smooth_all_ ? m_.smoothing_group_ids[f] : 0u;
    const bool flat = !smooth_all_ && group == 0;

    for (int k = 0; k < 3; ++k) {
        const Corner c = corner_of(idx[k], group, flat);
        int32_t found = c.shared ? find_vertex(c) : -1;
        if (found < 0) found = add_vertex(c, p[k], fn, group, flat);
        out_.indices.push_back(static_cast<uint32_t>(found));
        const int32_t slot = v_slot_[static_cast<size_t>(found)];
        if (slot >= 0) s_sum_[static_cast<size_t>(slot)] += fn;
    }
}

/// The corner `ix` of a face of smoothing `group`, counting unusable normal and texcoord refs.
Corner MeshBuilder::corner_of(const tinyobj::index_t& ix, uint32_t group, bool flat) {
    Corner c;
    c.pos = static_cast<uint32_t>(ix.vertex_index);
    c.ni = ix.normal_index;
    c.ti = ix.texcoord_index;
    c.has_n = c.ni >= 0 && c.ni < nn_ && ok_.normal[static_cast<size_t>(c.ni)];
    c.has_t = c.ti >= 0 && c.ti < nt_ && ok_.texcoord[static_cast<size_t>(c.ti)];
    if (c.ni != -1 && !c.has_n) ++stats_.bad_normal_refs;
    if (c.ti != -1 && !c.has_t) ++stats_.bad_texcoord_refs;
    c.tex = c.has_t ? static_cast<int32_t>(c.ti) : -1;
    c.key = c.has_n ? c.ni : -1 - int64_t(group);
    c.shared = c.has_n || !flat;  // flat generated vertices belong to one face
    return c;
}

/// A vertex already made for the corner's position, texcoord and key, or -1.
int32_t MeshBuilder::find_vertex(const Corner& c) const {
    int walked = 0;
    for (int32_t v = scratch_.vertex_head[c.pos]; v >= 0 && walked < kMaxChain;
         v = v_next_[static_cast<size_t>(v)], ++walked) {
        if (v_tex_[static_cast<size_t>(v)] == c.tex && v_key_[static_cast<size_t>(v)] == c.key)
            return v;
    }
    return -1;
}

/// Appends a vertex for corner `c` at `p` (face normal `fn`) and returns its index.
int32_t MeshBuilder::add_vertex(const Corner& c, const Vec3& p, const Vec3& fn, uint32_t group,
                                bool flat) {
    const auto found = static_cast<int32_t>(out_.positions.size());
    out_.positions.push_back(p);
    if (c.has_n) {
        // In double: a tiny but valid float normal must not underflow to 0/0.
        const float* q = &a_.normals[3 * static_cast<size_t>(c.ni)];
        out_.normals.push_back(Vec3(glm::normalize(glm::dvec3(q[0], q[1], q[2]))));
    } else {
        // Flat: this face's normal now; smooth: summed below, filled at the end.
        const float len = glm::length(fn);
        out_.normals.push_back(flat && len > 0.0f ? fn / len : Vec3(0.0f, 0.0f, 1.0f));
    }
    if (c.has_t && !any_uv_) {
        out_.uvs.reserve(out_.positions.capacity());
        out_.uvs.resize(out_.positions.size() - 1, Vec2(0.0f));
        any_uv_ = true;
    }
    if (any_uv_) {
        const float* q = c.has_t ? &a_.texcoords[2 * static_cast<size_t>(c.ti)] : nullptr;
        out_.uvs.push_back(q ? Vec2(q[0], 1.0f - q[1])
                             : Vec2(0.0f));  // OBJ bottom-left -> top-left
    }
    if (has_colors_) {
        const float* col = &a_.colors[3 * static_cast<size_t>(c.pos)];
        out_.colors.push_back(Vec4(clamp01(col[0]), clamp01(col[1]), clamp01(col[2]), 1.0f));
    }
    v_pos_.push_back(c.pos);
    v_tex_.push_back(c.tex);
    v_key_.push_back(c.key);
    v_slot_.push_back(!c.has_n && !flat ? slot_for(c.pos, group) : -1);
    v_next_.push_back(c.shared ? scratch_.vertex_head[c.pos] : -1);
    if (c.shared) scratch_.vertex_head[c.pos] = found;
    return found;
}

void MeshBuilder::finish_normals() {
    bool cancelled = false;
    for (size_t v = 0; v < v_slot_.size(); ++v) {
        if (v_slot_[v] < 0) continue;
        const Vec3 sum = s_sum_[static_cast<size_t>(v_slot_[v])];
        const float len = glm::length(sum);
        if (len > 0.0f && std::isfinite(len))
            out_.normals[v] = sum / len;
        else
            cancelled = true;
    }
    if (cancelled) fix_cancelled_normals();
}

/// Gives each vertex whose summed normal cancelled out (a sheet folded onto itself, or only
/// degenerate faces) the normal of the first non-degenerate face using it.
void MeshBuilder::fix_cancelled_normals() {
    std::vector<uint8_t> fixed(out_.positions.size(), 0);
    for (size_t t = 0; t + 2 < out_.indices.size(); t += 3) {
        const uint32_t* tri = &out_.indices[t];
        const Vec3 fn = glm::cross(out_.positions[tri[1]] - out_.positions[tri[0]],
                                   out_.positions[tri[2]] - out_.positions[tri[0]]);
        const float len = glm::length(fn);
        if (!(len > 0.0f) || !std::isfinite(len)) continue;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = tri[k];
            if (fixed[v] || v_slot_[v] < 0) continue;
            const float sl = glm::length(s_sum_[static_cast<size_t>(v_slot_[v])]);
            if (sl > 0.0f && std::isfinite(sl)) continue;
            out_.normals[v] = fn / len;
            fixed[v] = 1;
        }
    }
}

MeshDesc MeshBuilder::take() {
    for (uint32_t pos : v_pos_) scratch_.vertex_head[pos] = scratch_.slot_head[pos] = -1;
    return std::move(out_);
}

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
    MeshBuilder b(a, m, faces, ok, scratch, stats);
    b.add_faces();
    b.finish_normals();
    return b.take();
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
