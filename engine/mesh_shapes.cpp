#include "engine/mesh_shapes.h"

#include <cmath>

namespace ptcr {

MeshDesc make_quad_mesh() {
    return make_quad_from_corners({-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1});
}

MeshDesc make_quad_from_corners(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    MeshDesc m;
    m.name = "quad";
    m.positions = {a, b, c, d};
    Vec3 n = glm::normalize(glm::cross(b - a, c - a));
    m.normals = {n, n, n, n};
    m.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

MeshDesc make_box_mesh() {
    MeshDesc m;
    m.name = "box";
    // For each face: outward normal n and two tangents u, v with u x v = n.
    const Vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const Vec3& n : normals) {
        Vec3 u = std::fabs(n.x) > 0.5f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
        Vec3 v = glm::cross(n, u);
        u = glm::cross(v, n);
        auto base = static_cast<uint32_t>(m.positions.size());
        const float s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const auto& st : s) {
            m.positions.push_back(n + st[0] * u + st[1] * v);
            m.normals.push_back(n);
            m.uvs.push_back({0.5f * (st[0] + 1), 0.5f * (st[1] + 1)});
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return m;
}

namespace {
float hash_to_unit(uint32_t x) {
    x ^= x >> 16; x *= 0x7feb352dU; x ^= x >> 15; x *= 0x846ca68bU; x ^= x >> 16;
    return static_cast<float>(x >> 8) * 0x1p-24f;
}
}  // namespace

MeshDesc make_sphere_mesh(float radius, int rings, int segments, float jitter, uint32_t seed) {
    MeshDesc m;
    m.name = "sphere";
    if (rings < 2) rings = 2;
    if (segments < 3) segments = 3;
    auto jittered = [&](Vec3 dir, uint32_t id) {
        float r = radius * (1.0f + jitter * (2.0f * hash_to_unit(id * 2654435761U + seed) - 1.0f));
        return dir * r;
    };
    uint32_t id = 0;
    m.positions.push_back(jittered({0, 1, 0}, id++));  // north pole
    for (int i = 1; i < rings; ++i) {
        double theta = M_PI * i / rings;
        for (int j = 0; j < segments; ++j) {
            double phi = 2.0 * M_PI * j / segments;
            Vec3 dir(static_cast<float>(std::sin(theta) * std::cos(phi)),
                     static_cast<float>(std::cos(theta)),
                     static_cast<float>(std::sin(theta) * std::sin(phi)));
            m.positions.push_back(jittered(dir, id++));
        }
    }
    m.positions.push_back(jittered({0, -1, 0}, id++));  // south pole
    const auto south = static_cast<uint32_t>(m.positions.size() - 1);
    auto ring_vertex = [&](int ring, int seg) {
        return static_cast<uint32_t>(1 + (ring - 1) * segments + (seg % segments));
    };
    for (int j = 0; j < segments; ++j)  // outward winding: counter-clockwise seen from outside
        m.indices.insert(m.indices.end(), {0u, ring_vertex(1, j + 1), ring_vertex(1, j)});
    for (int i = 1; i < rings - 1; ++i)
        for (int j = 0; j < segments; ++j) {
            uint32_t a = ring_vertex(i, j), b = ring_vertex(i, j + 1);
            uint32_t c = ring_vertex(i + 1, j), d = ring_vertex(i + 1, j + 1);
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    for (int j = 0; j < segments; ++j)
        m.indices.insert(m.indices.end(), {south, ring_vertex(rings - 1, j), ring_vertex(rings - 1, j + 1)});
    return m;
}

}  // namespace ptcr
