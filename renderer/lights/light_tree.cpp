#include "renderer/lights/light_tree.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ptcr {

namespace {

double safe_acos(double c) { return std::acos(std::clamp(c, -1.0, 1.0)); }
double safe_sqrt(double x) { return std::sqrt(std::fmax(0.0, x)); }

// pbrt-v4's cost of a node: power x solid-angle measure of the cone x box size x aspect, with
// the box's size measured by its squared half perimeter instead of its surface area: lights on
// a plane have flat boxes of near-zero area, and area-based costs then peel off one thin row
// at a time, giving deep trees in which every level wastes probability.
double node_cost(const LightBounds& b, int axis) {
    const double theta_o = safe_acos(b.cos_o), theta_e = safe_acos(b.cos_e);
    const double theta_w = std::fmin(theta_o + theta_e, M_PI);
    const double sin_o = safe_sqrt(1.0 - double(b.cos_o) * double(b.cos_o));
    const double m_omega = 2.0 * M_PI * (1.0 - double(b.cos_o)) +
                           M_PI / 2.0 * (2.0 * theta_w * sin_o - std::cos(theta_o - 2.0 * theta_w) -
                                         2.0 * theta_o * sin_o + double(b.cos_o));
    const Vec3 e = b.box.extent();
    const double emax = double(std::max({e.x, e.y, e.z}));
    const double kr = e[axis] > 0.0f ? emax / double(e[axis]) : 1.0;
    const double half_perimeter = double(e.x) + double(e.y) + double(e.z);
    return double(b.phi) * m_omega * kr * half_perimeter * half_perimeter;
}

}  // namespace

// Upper bound (up to a common factor) of the node's contribution at p, pbrt-v4's
// LightBounds::Importance: power x the cosine of the smallest possible angle between the cone
// and the direction to p, over the squared distance (clamped to the bounding sphere's radius).
// Float, from precomputed terms; the zero test keeps a margin of 1e-5 in the cosine, so rounding
// never rules out a light the exact bound would keep (the bound only has to be conservative).
float LightTree::Bound::importance(const Vec3& p) const {
    if (!(phi > 0.0f)) return 0.0f;
    const Vec3 d = p - c;
    const float dist2 = glm::dot(d, d);
    const float d2 = std::max(std::max(dist2, r2), 1e-30f);
    float cos_w = dist2 > 0.0f ? glm::dot(w, d) / std::sqrt(dist2) : 1.0f;
    if (two_sided) cos_w = std::fabs(cos_w);
    cos_w = std::clamp(cos_w, -1.0f, 1.0f);
    const float sin_w = std::sqrt(std::max(0.0f, 1.0f - cos_w * cos_w));
    const float cos_b = dist2 <= r2 ? -1.0f : std::sqrt(std::max(0.0f, 1.0f - r2 / dist2));
    const float sin_b = std::sqrt(std::max(0.0f, 1.0f - cos_b * cos_b));
    // cos and sin of max(0, theta_w - theta_o), then cos of max(0, that - theta_b).
    const bool inside_o = cos_w > cos_o;
    const float cos_x = inside_o ? 1.0f : cos_w * cos_o + sin_w * sin_o;
    const float sin_x = inside_o ? 0.0f : sin_w * cos_o - cos_w * sin_o;
    const float cos_p = cos_x > cos_b ? 1.0f : cos_x * cos_b + sin_x * sin_b;
    if (cos_p <= cos_e - 1e-5f) return 0.0f;
    const float imp = phi * std::max(cos_p, 0.0f) / d2;
    return std::isfinite(imp) ? imp : 0.0f;
}

LightBounds merge(const LightBounds& a, const LightBounds& b) {
    if (!(a.phi > 0.0f)) return b;
    if (!(b.phi > 0.0f)) return a;
    LightBounds m;
    m.box = a.box;
    m.box.grow(b.box);
    m.phi = a.phi + b.phi;
    m.cos_e = std::min(a.cos_e, b.cos_e);
    m.two_sided = a.two_sided || b.two_sided;
    // Cone union (pbrt-v4 DirectionCone Union).
    const double ta = safe_acos(a.cos_o), tb = safe_acos(b.cos_o);
    const double td = safe_acos(glm::dot(Vec3d(a.w), Vec3d(b.w)));
    if (std::fmin(td + tb, M_PI) <= ta) {
        m.w = a.w;
        m.cos_o = a.cos_o;
        return m;
    }
    if (std::fmin(td + ta, M_PI) <= tb) {
        m.w = b.w;
        m.cos_o = b.cos_o;
        return m;
    }
    const double to = 0.5 * (ta + td + tb);
    const Vec3d k = glm::cross(Vec3d(a.w), Vec3d(b.w));
    const double kl = glm::length(k);
    if (to >= M_PI || !(kl > 0.0)) {
        m.w = a.w;
        m.cos_o = -1.0f;
        return m;
    }
    const double tr = to - ta;
    const Vec3d kn = k / kl;
    const Vec3d wa(a.w);
    // Rotate a.w towards b.w by tr about kn (Rodrigues; kn is orthogonal to a.w).
    m.w = Vec3(glm::normalize(wa * std::cos(tr) + glm::cross(kn, wa) * std::sin(tr)));
    m.cos_o = static_cast<float>(std::cos(to));
    return m;
}

void LightTree::build(const std::vector<LightBounds>& lights) {
    nodes_.clear();
    depth_ = 0;
    leaf_of_.assign(lights.size(), -1);
    std::vector<uint32_t> ids;
    for (uint32_t i = 0; i < lights.size(); ++i)
        if (lights[i].phi > 0.0f && std::isfinite(lights[i].phi) && !lights[i].box.empty()) ids.push_back(i);
    if (ids.empty()) return;
    nodes_.reserve(2 * ids.size());
    nodes_.push_back(Node{});
    build_rec(0, ids, 0, ids.size(), 0, lights);
    for (Node& n : nodes_) {
        const LightBounds& b = n.b;
        Bound& q = n.q;
        q.phi = b.box.empty() ? 0.0f : b.phi;
        q.c = b.box.center();
        const float r = 0.5f * glm::length(b.box.extent());
        q.r2 = r * r;
        q.w = b.w;
        q.cos_o = b.cos_o;
        q.sin_o = std::sqrt(std::max(0.0f, 1.0f - b.cos_o * b.cos_o));
        q.cos_e = b.cos_e;
        q.two_sided = b.two_sided;
    }
}

void LightTree::build_rec(int32_t node, std::vector<uint32_t>& ids, size_t begin, size_t end, int depth,
                          const std::vector<LightBounds>& lights) {
    depth_ = std::max(depth_, depth);
    if (end - begin == 1) {
        nodes_[size_t(node)].b = lights[ids[begin]];
        nodes_[size_t(node)].light = ids[begin];
        leaf_of_[ids[begin]] = node;
        return;
    }
    Aabb cbox;
    for (size_t i = begin; i < end; ++i) cbox.grow(lights[ids[i]].box.center());
    // Binned split minimizing pbrt-v4's cost over small ranges; a spatial median split over
    // large ones (binning cones is the build's main cost), when binning fails or when deep.
    constexpr int kBins = 12;
    constexpr size_t kMaxBinned = 1024;
    size_t mid = begin + (end - begin) / 2;
    const Vec3 ce = cbox.extent();
    bool split = false;
    if (depth < 48 && end - begin <= kMaxBinned) {
        double best = INFINITY;
        int best_axis = -1, best_bin = -1;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(ce[axis] > 0.0f)) continue;
            std::array<LightBounds, kBins> bins;
            for (auto& b : bins) b.phi = 0.0f;
            for (size_t i = begin; i < end; ++i) {
                const LightBounds& lb = lights[ids[i]];
                int bi = int(float(kBins) * (lb.box.center()[axis] - cbox.lo[axis]) / ce[axis]);
                bi = std::clamp(bi, 0, kBins - 1);
                bins[size_t(bi)] = merge(bins[size_t(bi)], lb);
            }
            std::array<LightBounds, kBins> below;  // merged bins [0, i]
            below[0] = bins[0];
            for (int i = 1; i < kBins; ++i) below[size_t(i)] = merge(below[size_t(i - 1)], bins[size_t(i)]);
            LightBounds above;
            above.phi = 0.0f;
            for (int i = kBins - 1; i >= 1; --i) {
                above = merge(above, bins[size_t(i)]);
                const LightBounds& bl = below[size_t(i - 1)];
                if (!(bl.phi > 0.0f) || !(above.phi > 0.0f)) continue;
                const double c = node_cost(bl, axis) + node_cost(above, axis);
                if (c < best) {
                    best = c;
                    best_axis = axis;
                    best_bin = i;
                }
            }
        }
        if (best_axis >= 0) {
            auto it = std::partition(ids.begin() + long(begin), ids.begin() + long(end), [&](uint32_t id) {
                const float c = lights[id].box.center()[best_axis];
                int bi = int(float(kBins) * (c - cbox.lo[best_axis]) / ce[best_axis]);
                return std::clamp(bi, 0, kBins - 1) < best_bin;
            });
            const size_t m = size_t(it - ids.begin());
            if (m > begin && m < end) {
                mid = m;
                split = true;
            }
        }
    }
    if (!split) {
        const int axis = cbox.longest_axis();
        std::nth_element(ids.begin() + long(begin), ids.begin() + long(mid), ids.begin() + long(end),
                         [&](uint32_t x, uint32_t y) {
                             return lights[x].box.center()[axis] < lights[y].box.center()[axis];
                         });
    }
    const auto c = static_cast<int32_t>(nodes_.size());
    nodes_.push_back(Node{});
    nodes_.push_back(Node{});
    nodes_[size_t(node)].child = c;
    nodes_[size_t(c)].parent = node;
    nodes_[size_t(c + 1)].parent = node;
    build_rec(c, ids, begin, mid, depth + 1, lights);
    build_rec(c + 1, ids, mid, end, depth + 1, lights);
    nodes_[size_t(node)].b = merge(nodes_[size_t(c)].b, nodes_[size_t(c + 1)].b);
}

// The root's own bound is not tested: with two or more lights the children's bounds decide
// (both zero: nothing), with one the leaf's does.
std::optional<LightChoice> LightTree::sample(float u, const Vec3& p) const {
    if (nodes_.empty() || (nodes_[0].child < 0 && !(nodes_[0].q.importance(p) > 0.0f))) return std::nullopt;
    double uu = double(u);
    double pmf = 1.0;
    size_t n = 0;
    while (nodes_[n].child >= 0) {
        const auto c = size_t(nodes_[n].child);
        const double i0 = nodes_[c].q.importance(p), i1 = nodes_[c + 1].q.importance(p);
        if (!(i0 + i1 > 0.0)) return std::nullopt;
        const double p0 = i0 / (i0 + i1);
        if (uu < p0) {
            n = c;
            uu = std::fmin(uu / p0, 0x1.fffffffffffffp-1);
            pmf *= p0;
        } else {
            n = c + 1;
            uu = std::fmin((uu - p0) / (1.0 - p0), 0x1.fffffffffffffp-1);
            pmf *= 1.0 - p0;
        }
    }
    if (!(pmf > 0.0)) return std::nullopt;
    return LightChoice{nodes_[n].light, static_cast<float>(pmf)};
}

float LightTree::pmf(uint32_t light, const Vec3& p) const {
    if (light >= leaf_of_.size() || leaf_of_[light] < 0) return 0.0f;
    if (nodes_[0].child < 0 && !(nodes_[0].q.importance(p) > 0.0f)) return 0.0f;
    double pmf = 1.0;
    auto n = size_t(leaf_of_[light]);
    while (nodes_[n].parent >= 0) {
        const auto c = size_t(nodes_[size_t(nodes_[n].parent)].child);
        const double i0 = nodes_[c].q.importance(p), i1 = nodes_[c + 1].q.importance(p);
        if (!(i0 + i1 > 0.0)) return 0.0f;
        const double p0 = i0 / (i0 + i1);
        pmf *= n == c ? p0 : 1.0 - p0;
        n = size_t(nodes_[n].parent);
    }
    return static_cast<float>(pmf);
}

}  // namespace ptcr
