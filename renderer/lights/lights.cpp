#include "renderer/lights/lights.h"

#include <algorithm>
#include <cmath>

#include "renderer/scene/render_scene.h"
#include "renderer/lights/scene_lighting.h"
#include "renderer/geometry/triangle.h"

namespace ptcr {

double Light::power() const {
    if (!is_area()) return flux;
    // Radiance L over a hemisphere: pi L per unit area, or 2 pi L / 3 when it scales with cos.
    const double per_area = cosine ? 2.0 * M_PI / 3.0 : M_PI;
    return (two_sided ? 2.0 : 1.0) * per_area * area * double(luminance(emission));
}

std::optional<LightBounds> light_bounds(const Light& light, const LightShapes& shapes) {
    LightBounds b;
    const double power = light.power();
    b.phi = std::isfinite(power) ? static_cast<float>(std::fmin(power, 1e30)) : 0.0f;
    switch (light.kind) {
    case LightKind::Triangle: {
        const TriangleVerts& t = shapes.triangles[light.index];
        b.box.grow(t.p0);
        b.box.grow(t.p1);
        b.box.grow(t.p2);
        const Vec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
        const float len = glm::length(n);
        if (len > 0.0f && std::isfinite(len)) {
            b.w = n / len;
            b.cos_o = 1.0f;
            b.two_sided = light.two_sided;
        } else {
            b.cos_o = -1.0f;
        }
        b.cos_e = 0.0f;  // emits into the hemisphere around the normal
        return b;
    }
    case LightKind::Sphere:
        b.box = shapes.spheres[light.index].bounds();
        b.cos_o = -1.0f;
        b.cos_e = 0.0f;
        return b;
    case LightKind::Punctual: {
        const PunctualLight& p = shapes.punctual[light.index];
        if (p.kind == LightDesc::Kind::Directional) return std::nullopt;
        b.box.grow(p.position);
        if (p.kind == LightDesc::Kind::Spot) {
            b.w = p.direction;
            b.cos_o = 1.0f;
            b.cos_e = std::clamp(p.cos_outer, -1.0f, 0.999999f);
        } else {
            b.cos_o = -1.0f;
            b.cos_e = 0.0f;
        }
        return b;
    }
    case LightKind::Sun:
    case LightKind::Environment: return std::nullopt;
    }
    return std::nullopt;
}

void LightSampler::build(const std::vector<Light>& lights, const LightShapes& shapes, LightSelection selection) {
    selection_ = selection;
    slot_.clear();
    distant_.clear();
    tree_ = LightTree{};
    p_distant_ = 0.0f;
    std::vector<double> w;
    if (selection == LightSelection::Power) {
        for (const Light& l : lights) w.push_back(l.power());
        dist_ = Distribution1D(w);
        return;
    }
    std::vector<LightBounds> bounds(lights.size());
    slot_.assign(lights.size(), -1);
    double p_bounded = 0.0, p_far = 0.0;
    for (size_t i = 0; i < lights.size(); ++i) {
        auto b = light_bounds(lights[i], shapes);
        const double pw = lights[i].power();
        if (b) {
            bounds[i] = *b;
            if (std::isfinite(pw)) p_bounded += pw;
        } else {
            bounds[i].phi = 0.0f;
            slot_[i] = static_cast<int32_t>(distant_.size());
            distant_.push_back(static_cast<uint32_t>(i));
            w.push_back(pw);
            if (std::isfinite(pw)) p_far += pw;
        }
    }
    tree_.build(bounds);
    // Distant lights get their share of the power, kept within [0.1, 0.9] when both kinds are
    // present: the tree's local choice cannot see how much of the sky a point sees.
    if (!(p_far > 0.0)) {
        distant_.clear();
        w.clear();
        p_distant_ = 0.0f;
    } else if (tree_.empty()) {
        p_distant_ = 1.0f;
    } else {
        p_distant_ = static_cast<float>(std::clamp(p_far / (p_far + p_bounded), 0.1, 0.9));
    }
    dist_ = Distribution1D(w);
    // empty() must mean "no light at all": keep dist_ non-empty when only the tree has lights.
    if (dist_.empty() && !tree_.empty()) dist_ = Distribution1D(std::vector<double>{1.0});
}

std::optional<LightChoice> LightSampler::sample(float u, const Vec3& p) const {
    if (selection_ == LightSelection::Power) {
        if (dist_.empty()) return std::nullopt;
        size_t i = dist_.sample(u);
        float pmf = dist_.pmf(i);
        if (!(pmf > 0.0f)) return std::nullopt;
        return LightChoice{static_cast<uint32_t>(i), pmf};
    }
    if (u < p_distant_) {
        const float ur = std::fmin(u / p_distant_, 0x1.fffffep-1f);
        const size_t k = dist_.sample(ur);
        const float pmf = p_distant_ * dist_.pmf(k);
        if (k >= distant_.size() || !(pmf > 0.0f)) return std::nullopt;
        return LightChoice{distant_[k], pmf};
    }
    const float ur = std::fmin((u - p_distant_) / (1.0f - p_distant_), 0x1.fffffep-1f);
    auto c = tree_.sample(ur, p);
    if (c) c->pmf *= 1.0f - p_distant_;
    return c;
}

float LightSampler::distant_pmf(size_t light) const {
    if (selection_ == LightSelection::Power) return dist_.pmf(light);
    if (light >= slot_.size() || slot_[light] < 0) return 0.0f;
    return p_distant_ * dist_.pmf(size_t(slot_[light]));
}

float LightSampler::pmf(size_t light, const Vec3& p) const {
    if (selection_ == LightSelection::Power) return dist_.pmf(light);
    if (light >= slot_.size()) return 0.0f;
    if (slot_[light] >= 0) return distant_pmf(light);
    return (1.0f - p_distant_) * tree_.pmf(static_cast<uint32_t>(light), p);
}

Vec3 emission_toward(const Vec3& le, bool two_sided, bool cosine, const Vec3& ng, const Vec3& w) {
    float c = glm::dot(ng, w) / std::max(glm::length(w), 1e-30f);
    // One-sided: a cosine within its rounding error of 0 (a computed unit normal against a
    // direction) has no reliable sign, and would let the back of the emitter shine.
    if (!two_sided && c <= kCosineRoundoff) return Vec3(0.0f);
    return cosine ? le * std::fabs(c) : le;
}

Vec3 light_emitted(const Light& light, const Vec3& ng, const Vec3& w) {
    return emission_toward(light.emission, light.two_sided, light.cosine, ng, w);
}

namespace {

// A textured sphere light's radiance at object-space point p_obj on its unit sphere.
Vec3 sphere_radiance(const RenderScene& scene, const Light& light, const Vec3d& p_obj) {
    const Vec2 uv = sphere_uv(p_obj);
    const Vec2 at[2] = {uv, uv};
    return scene.textured_light_radiance(light, at);
}

// True if `ref` lies in front of the light point's tangent plane by more than the rounding error
// of the two points. A one-sided emitter lights nothing coplanar with it (the other triangle of
// its own face, say); the cosine's sign there is rounding noise and would let a one-sided light
// shine from its back.
bool robustly_in_front(const SurfacePoint& light, const SurfacePoint& ref) {
    const Vec3 an = glm::abs(light.ng);
    const float side = glm::dot(light.ng, ref.p - light.p);
    const float err = glm::dot(an, ref.error + light.error) +
                      gamma_bound(4) * glm::dot(an, glm::abs(ref.p) + glm::abs(light.p));
    return side > err;
}

// Solid-angle pdf of a uniformly chosen point on a surface of `area` seen from `ref`.
float area_to_solid_angle(float pdf_area, const Vec3& ref, const Vec3& p, const Vec3& ng) {
    Vec3 d = p - ref;
    float dist2 = glm::dot(d, d);
    float cos_l = std::fabs(glm::dot(ng, d)) / std::sqrt(dist2);
    if (!(cos_l > 0.0f) || !(dist2 > 0.0f)) return 0.0f;
    return pdf_area * dist2 / cos_l;
}

// Cone sampling applies to round spheres seen from outside.
bool use_cone(const SphereShape& s, const Vec3& ref) {
    if (!s.is_round) return false;
    double d2 = glm::dot(Vec3d(ref) - s.center, Vec3d(ref) - s.center);
    return d2 > s.radius * s.radius * (1.0 + 1e-4);
}

float ellipsoid_area_pdf(const SphereShape& s, const Vec3d& p_object) {
    double jac = s.area_jacobian_det * glm::length(s.normal_matrix * p_object);
    return static_cast<float>(1.0 / (4.0 * M_PI * jac));
}

// The non-area lights; the returned pdf excludes the selection pmf.
std::optional<LightSample> sample_distant_or_punctual(const RenderScene& scene, const Light& light,
                                                      const Vec3& ref, Vec2 u) {
    const SceneLighting& lt = scene.lighting();
    LightSample s;
    s.point.error = Vec3(0.0f);
    s.point.planar_prim = kNoPrim;
    if (light.kind == LightKind::Punctual) {
        auto ps = sample_punctual(lt.punctual[light.index], ref, lt.far_distance(ref));
        if (!ps) return std::nullopt;
        s.wi = ps->wi;
        s.le = ps->li;
        s.pdf = 1.0f;
        s.delta = true;
        s.point.p = ps->p;
        return s;
    }
    if (light.kind == LightKind::Sun) {
        DistantSample ds = lt.sun->sample(u);
        s.wi = ds.wi;
        s.le = ds.le;
        s.pdf = ds.pdf;
        s.delta = ds.delta;
    } else {
        auto es = lt.env->sample(u);
        if (!es) return std::nullopt;
        s.wi = es->wi;
        s.le = es->le;
        s.pdf = es->pdf;
    }
    if (!(s.pdf > 0.0f) || !std::isfinite(s.pdf)) return std::nullopt;
    s.point.p = ref + s.wi * lt.far_distance(ref);
    s.point.ng = -s.wi;
    return s;
}

}  // namespace

std::optional<LightSample> sample_light(const RenderScene& scene, const SurfacePoint& ref,
                                        float u_choose, Vec2 u) {
    const LightSampler& ls = scene.light_sampler();
    if (ls.empty()) return std::nullopt;
    auto choice = ls.sample(u_choose, ref.p);
    if (!choice) return std::nullopt;
    const float pmf = choice->pmf;
    const Light& light = scene.lights()[choice->light];
    if (!light.is_area()) {
        auto s = sample_distant_or_punctual(scene, light, ref.p, u);
        if (s) s->pdf *= pmf;
        return s;
    }
    LightSample s;
    float pdf = 0.0f;
    Vec3 emitted = light.emission;  // textured lights: at the sampled point
    if (light.kind == LightKind::Triangle) {
        const TriangleVerts& t = scene.emitter_triangle(light.index);
        Vec2 b = sample_uniform_triangle(u);
        TriangleHit h{0.0f, b.x, b.y, 1.0f - b.x - b.y};
        s.point = triangle_point(h, t.p0, t.p1, t.p2);
        s.point.planar_prim = light.prim;
        if (light.textured) {
            const auto& uv = scene.emitter_uvs(light);
            const Vec2 at[2] = {h.b0 * uv[0] + h.b1 * uv[1] + h.b2 * uv[2], h.b0 * uv[3] + h.b1 * uv[4] + h.b2 * uv[5]};
            emitted = scene.textured_light_radiance(light, at);
        }
        pdf = area_to_solid_angle(static_cast<float>(1.0 / light.area), ref.p, s.point.p, s.point.ng);
    } else {
        const SphereShape& sph = scene.sphere(light.index);
        if (use_cone(sph, ref.p)) {
            // Uniform over the cone of directions that the sphere subtends (pbrt-v4).
            Vec3d pc = sph.center;
            Vec3d pr(ref.p);
            double dc = glm::length(pr - pc);
            double sin_max = sph.radius / dc, sin2_max = sin_max * sin_max;
            double cos_max = std::sqrt(std::fmax(0.0, 1.0 - sin2_max));
            double one_minus_cos_max = 1.0 - cos_max;
            double cos_t = (cos_max - 1.0) * double(u.x) + 1.0;
            double sin2_t = 1.0 - cos_t * cos_t;
            if (sin2_max < 0.00068523) {  // small angles: Taylor expansion keeps precision
                sin2_t = sin2_max * double(u.x);
                cos_t = std::sqrt(1.0 - sin2_t);
                one_minus_cos_max = sin2_max / 2.0;
            }
            double cos_a = sin2_t / sin_max + cos_t * std::sqrt(std::fmax(0.0, 1.0 - sin2_t / sin2_max));
            double sin_a = std::sqrt(std::fmax(0.0, 1.0 - cos_a * cos_a));
            double phi = 2.0 * M_PI * double(u.y);
            Vec3 wz = Vec3(glm::normalize(pc - pr));
            Frame f = Frame::from_z(wz);
            Vec3 w_local(static_cast<float>(sin_a * std::cos(phi)), static_cast<float>(sin_a * std::sin(phi)),
                         static_cast<float>(cos_a));
            Vec3d n_world = Vec3d(-f.from_local(w_local));  // outward normal at the point
            Vec3d p_obj = glm::normalize(transform_vector(sph.object_from_world, n_world * sph.radius));
            s.point = sphere_point(sph, p_obj);
            if (light.textured) emitted = sphere_radiance(scene, light, p_obj);
            pdf = static_cast<float>(1.0 / (2.0 * M_PI * one_minus_cos_max));
        } else {
            Vec3 d = sample_uniform_sphere(u);
            Vec3d p_obj = glm::normalize(Vec3d(d));
            s.point = sphere_point(sph, p_obj);
            if (light.textured) emitted = sphere_radiance(scene, light, p_obj);
            pdf = area_to_solid_angle(ellipsoid_area_pdf(sph, p_obj), ref.p, s.point.p, s.point.ng);
        }
    }
    Vec3 d = s.point.p - ref.p;
    float len = glm::length(d);
    if (!(pdf > 0.0f) || !std::isfinite(pdf) || !(len > 0.0f)) return std::nullopt;
    if (!light.two_sided && !robustly_in_front(s.point, ref)) return std::nullopt;
    s.wi = d / len;
    s.le = emission_toward(emitted, light.two_sided, light.cosine, s.point.ng, -s.wi);
    s.pdf = pdf * pmf;
    return s;
}

float light_pdf(const RenderScene& scene, uint32_t li, const Vec3& ref_p, const Vec3& p_light,
                const Vec3& ng_light) {
    const Light& light = scene.lights()[li];
    if (!light.is_area()) return 0.0f;  // not hit by rays: see infinite_light_pdf
    float pmf = scene.light_sampler().pmf(li, ref_p);
    if (!(pmf > 0.0f)) return 0.0f;
    if (light.kind == LightKind::Triangle)
        return pmf * area_to_solid_angle(static_cast<float>(1.0 / light.area), ref_p, p_light, ng_light);
    const SphereShape& sph = scene.sphere(light.index);
    if (use_cone(sph, ref_p)) {
        double dc = glm::length(Vec3d(ref_p) - sph.center);
        double sin2_max = (sph.radius / dc) * (sph.radius / dc);
        double cos_max = std::sqrt(std::fmax(0.0, 1.0 - sin2_max));
        double one_minus = sin2_max < 0.00068523 ? sin2_max / 2.0 : 1.0 - cos_max;
        return pmf * static_cast<float>(1.0 / (2.0 * M_PI * one_minus));
    }
    Vec3d p_obj = glm::normalize(transform_point(sph.object_from_world, Vec3d(p_light)));
    return pmf * area_to_solid_angle(ellipsoid_area_pdf(sph, p_obj), ref_p, p_light, ng_light);
}

}  // namespace ptcr

namespace ptcr {

float infinite_light_pdf(const RenderScene& scene, const Vec3& w) {
    const SceneLighting& lt = scene.lighting();
    const LightSampler& ls = scene.light_sampler();
    float pdf = 0.0f;
    if (lt.env_light >= 0) pdf += ls.distant_pmf(size_t(lt.env_light)) * lt.env->pdf(w);
    if (lt.sun_light >= 0 && !lt.sun->delta()) pdf += ls.distant_pmf(size_t(lt.sun_light)) * lt.sun->pdf(w);
    return pdf;
}

Vec3 escaped_radiance(const RenderScene& scene, const Vec3& d, float bsdf_pdf, bool mis,
                      LightStrategy strategy) {
    const SceneLighting& lt = scene.lighting();
    Vec3 L = lt.background;
    if (!lt.env && !lt.sun) return L;
    const float len = glm::length(d);
    if (!(len > 0.0f)) return L;
    const Vec3 w = d / len;
    const LightSampler& ls = scene.light_sampler();
    if (lt.env) {
        float pdf = 0.0f;
        Vec3 le = lt.env->eval_pdf(w, &pdf);
        if (mis && lt.env_light >= 0 && le != Vec3(0.0f))
            le *= bsdf_hit_weight(strategy, bsdf_pdf, ls.distant_pmf(size_t(lt.env_light)) * pdf);
        L += le;
    }
    if (lt.sun && !lt.sun->delta()) {
        Vec3 le = lt.sun->eval(w);
        if (mis && lt.sun_light >= 0 && le != Vec3(0.0f))
            le *= bsdf_hit_weight(strategy, bsdf_pdf, ls.distant_pmf(size_t(lt.sun_light)) * lt.sun->pdf(w));
        L += le;
    }
    return L;
}

}  // namespace ptcr
