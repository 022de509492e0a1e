#include "engine/procedural.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {
constexpr double kTwoPi = 6.283185307179586;

// A smooth, periodic (period 1 in x and y) height field.
double height(NormalPattern pattern, double x, double y) {
    if (pattern == NormalPattern::Waves) {
        // Integer wave vectors keep it tileable.
        static const int k[5][2] = {{3, 1}, {-2, 3}, {5, -2}, {1, 6}, {-7, -4}};
        static const double amp[5] = {1.0, 0.8, 0.5, 0.35, 0.2}, phase[5] = {0.1, 1.7, 2.9, 4.1, 5.3};
        double h = 0;
        for (int i = 0; i < 5; ++i)
            h += amp[i] / std::hypot(k[i][0], k[i][1]) * std::sin(kTwoPi * (k[i][0] * x + k[i][1] * y) + phase[i]);
        return h;
    }
    // Bumps: products of sines at a few integer frequencies.
    double h = 0;
    static const int f[4] = {4, 7, 11, 17};
    for (int i = 0; i < 4; ++i) {
        double a = 1.0 / f[i];
        h += a * std::sin(kTwoPi * f[i] * x + i) * std::sin(kTwoPi * f[i] * y + 2.0 * i);
    }
    return h;
}

// Smooth value noise on the unit sphere: a sum of a few random-direction cosine waves.
struct SphereNoise {
    Vec3d dirs[12];
    double freq[12], phase[12];
    explicit SphereNoise(uint32_t seed) {
        uint64_t z = seed * 0x9e3779b97f4a7c15ULL + 1;
        auto next = [&]() {
            z ^= z >> 12; z ^= z << 25; z ^= z >> 27;
            return static_cast<double>((z * 2685821657736338717ULL) >> 11) * 0x1p-53;
        };
        for (int i = 0; i < 12; ++i) {
            double u = 2 * next() - 1, phi = kTwoPi * next();
            double s = std::sqrt(1 - u * u);
            dirs[i] = {s * std::cos(phi), s * std::sin(phi), u};
            freq[i] = 1.5 + 5.0 * next();
            phase[i] = kTwoPi * next();
        }
    }
    double operator()(const Vec3d& p) const {
        double v = 0;
        for (int i = 0; i < 12; ++i) v += std::cos(freq[i] * glm::dot(dirs[i], p) + phase[i]) / freq[i];
        return v / 2.0;
    }
};

// Smooth per-vertex normals from a grid mesh's faces (area-weighted).
void smooth_normals(MeshDesc& m) {
    m.normals.assign(m.positions.size(), Vec3(0.0f));
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
        Vec3 n = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
        m.normals[a] += n;
        m.normals[b] += n;
        m.normals[c] += n;
    }
    for (Vec3& n : m.normals) {
        float l = glm::length(n);
        n = l > 0 ? n / l : Vec3(0, 1, 0);
    }
}

// Triangles of a (rows + 1) x (cols + 1) vertex grid, wrapping in columns.
void grid_indices(MeshDesc& m, int rows, int cols, bool wrap_rows) {
    auto at = [&](int r, int c) { return static_cast<uint32_t>(r * (cols + 1) + c); };
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            int r1 = (wrap_rows && r + 1 == rows) ? 0 : r + 1;
            uint32_t a = at(r, c), b = at(r, c + 1), d = at(r1, c), e = at(r1, c + 1);
            m.indices.insert(m.indices.end(), {a, d, e, a, e, b});
        }
}
}  // namespace

Image make_normal_map_image(const std::string& name, NormalPattern pattern, int size, float strength) {
    Image img;
    img.name = name + " (procedural)";
    img.width = img.height = size;
    img.channels = 3;
    img.u8.resize(static_cast<size_t>(size) * static_cast<size_t>(size) * 3);
    const double h = 1.0 / size;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            double u = (x + 0.5) * h, v = (y + 0.5) * h;
            double dx = (height(pattern, u + h, v) - height(pattern, u - h, v)) / (2 * h);
            double dy = (height(pattern, u, v + h) - height(pattern, u, v - h)) / (2 * h);
            // Slopes per texture repeat, scaled to a pleasant relief.
            const double k = 0.05 * static_cast<double>(strength);
            Vec3d n = glm::normalize(Vec3d(-k * dx, k * dy, 1.0));
            size_t i = 3 * (static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x));
            for (int c = 0; c < 3; ++c)
                img.u8[i + static_cast<size_t>(c)] = static_cast<uint8_t>(std::clamp(std::lround((0.5 + 0.5 * n[c]) * 255.0), 0l, 255l));
        }
    return img;
}

MeshDesc make_blob_mesh(int rings, int segments, float amplitude, uint32_t seed) {
    MeshDesc m;
    m.name = "blob";
    rings = std::max(rings, 3);
    segments = std::max(segments, 3);
    SphereNoise noise(seed);
    for (int r = 0; r <= rings; ++r) {
        double theta = M_PI * r / rings;
        for (int c = 0; c <= segments; ++c) {
            double phi = kTwoPi * c / segments;
            Vec3d d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            double radius = 1.0 + static_cast<double>(amplitude) * noise(d);
            m.positions.emplace_back(Vec3(d * radius));
            m.uvs.emplace_back(static_cast<float>(c) / segments, static_cast<float>(r) / rings);
        }
    }
    grid_indices(m, rings, segments, false);
    // Drop the degenerate triangles at the poles.
    std::vector<uint32_t> kept;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const Vec3 &a = m.positions[m.indices[t]], &b = m.positions[m.indices[t + 1]], &c = m.positions[m.indices[t + 2]];
        // (swapped: counter-clockwise seen from outside)
        if (glm::length(glm::cross(b - a, c - a)) > 0.0f) kept.insert(kept.end(), {m.indices[t], m.indices[t + 2], m.indices[t + 1]});
    }
    m.indices = std::move(kept);
    smooth_normals(m);
    return m;
}

MeshDesc make_torus_knot_mesh(int p, int q, float big_r, float tube_r, int segments, int sides) {
    MeshDesc m;
    m.name = "torus knot (" + std::to_string(p) + ", " + std::to_string(q) + ")";
    segments = std::max(segments, 8);
    sides = std::max(sides, 3);
    const double R = big_r;
    auto curve = [&](double t) {
        double r = R * (2.0 + std::cos(q * t)) / 3.0;
        return Vec3d(r * std::cos(p * t), r * std::sin(p * t), -R * std::sin(q * t) / 3.0);
    };
    for (int i = 0; i <= segments; ++i) {
        double t = kTwoPi * i / segments;
        Vec3d c = curve(t), next = curve(t + 1e-4), prev = curve(t - 1e-4);
        Vec3d tangent = glm::normalize(next - prev);
        Vec3d normal = glm::normalize(next + prev - 2.0 * c);  // towards the centre of curvature
        if (!std::isfinite(normal.x)) normal = glm::normalize(glm::cross(tangent, Vec3d(0, 0, 1)));
        Vec3d binormal = glm::normalize(glm::cross(tangent, normal));
        normal = glm::cross(binormal, tangent);
        for (int j = 0; j <= sides; ++j) {
            double a = kTwoPi * j / sides;
            Vec3d off = std::cos(a) * normal + std::sin(a) * binormal;
            m.positions.emplace_back(Vec3(c + static_cast<double>(tube_r) * off));
            m.uvs.emplace_back(static_cast<float>(i) / segments * 8.0f, static_cast<float>(j) / sides);
        }
    }
    // Rows are segments along the curve, columns the sides of the tube; the last row repeats
    // the first, so the tube is closed without wrapping.
    grid_indices(m, segments, sides, false);
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
    smooth_normals(m);
    return m;
}

}  // namespace ptcr
