#include "renderer/lights/environment.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {
float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float clean(float v) { return (v > 0.0f && std::isfinite(v)) ? std::fmin(v, 1e30f) : 0.0f; }
}  // namespace

EnvironmentMap::EnvironmentMap(std::vector<Vec3> texels, int width, int height, Vec3 scale,
                               float rotation_deg)
    : width_(width), height_(height), texels_(std::move(texels)), scale_(scale) {
    const double r = glm::radians(double(rotation_deg));
    cos_r_ = static_cast<float>(std::cos(r));
    sin_r_ = static_cast<float>(std::sin(r));
    for (Vec3& t : texels_) t = Vec3(clean(t.x), clean(t.y), clean(t.z));
    for (int c = 0; c < 3; ++c) scale_[c] = clean(scale_[c]);
    if (width_ <= 0 || height_ <= 0 || texels_.size() != size_t(width_) * size_t(height_)) {
        width_ = height_ = 0;
        texels_.clear();
        return;
    }
    // Sampling weights: the exact integral of the bilinear interpolant's luminance over each
    // texel's cell (taps 1/8, 3/4, 1/8 per axis; u wraps, v clamps), times sin(theta) at the
    // cell centre. Every cell where the interpolant is non-zero gets a non-zero weight.
    const auto W = size_t(width_), H = size_t(height_);
    std::vector<float> lum(W * H), row_f(W * H), f(W * H);
    for (size_t i = 0; i < W * H; ++i) lum[i] = luminance(texels_[i] * scale_);
    for (size_t y = 0; y < H; ++y)
        for (size_t x = 0; x < W; ++x) {
            size_t xl = (x + W - 1) % W, xr = (x + 1) % W;
            row_f[y * W + x] = 0.125f * lum[y * W + xl] + 0.75f * lum[y * W + x] + 0.125f * lum[y * W + xr];
        }
    Vec3 sum(0.0f);
    double lsum = 0.0;
    for (size_t y = 0; y < H; ++y) {
        size_t yu = y > 0 ? y - 1 : 0, yd = std::min(y + 1, H - 1);
        const double sin_t = std::sin(M_PI * (double(y) + 0.5) / double(H));
        for (size_t x = 0; x < W; ++x) {
            float v = 0.125f * row_f[yu * W + x] + 0.75f * row_f[y * W + x] + 0.125f * row_f[yd * W + x];
            f[y * W + x] = static_cast<float>(double(v) * sin_t);
            lsum += double(f[y * W + x]);
            sum += texels_[y * W + x] * static_cast<float>(sin_t);
        }
    }
    // Integral over the sphere: sum f * (2 pi^2 / (W H)) (dw = 2 pi^2 sin(theta) du dv).
    const double cell = 2.0 * M_PI * M_PI / double(W * H);
    lum_integral_ = lsum * cell;
    mean_ = sum * scale_ * static_cast<float>(cell / (4.0 * M_PI));
    dist_ = Distribution2D(f, width_, height_);
}

std::optional<EnvironmentMap> EnvironmentMap::from_image(const Image& img, Vec3 scale, float rotation_deg) {
    const size_t n = size_t(std::max(0, img.width)) * size_t(std::max(0, img.height));
    const auto ch = size_t(std::max(0, img.channels));
    if (n == 0 || ch == 0) return std::nullopt;
    const bool fl = img.is_float();
    if ((fl ? img.f32.size() : img.u8.size()) < n * ch) return std::nullopt;
    std::vector<Vec3> t(n);
    for (size_t i = 0; i < n; ++i) {
        Vec3 c;
        for (int k = 0; k < 3; ++k) {
            size_t s = i * ch + std::min(size_t(k), ch > 2 ? size_t(2) : size_t(0));
            c[k] = fl ? img.f32[s] : srgb_to_linear(float(img.u8[s]) / 255.0f);
        }
        t[i] = c;
    }
    return EnvironmentMap(std::move(t), img.width, img.height, scale, rotation_deg);
}

EnvironmentMap EnvironmentMap::from_function(int width, int height, Vec3 scale, float rotation_deg,
                                             const std::function<Vec3(const Vec3&)>& radiance) {
    std::vector<Vec3> t(size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            t[size_t(y) * size_t(width) + size_t(x)] =
                radiance(uv_to_dir({(float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height)}));
    return EnvironmentMap(std::move(t), width, height, scale, rotation_deg);
}

Vec2 EnvironmentMap::dir_to_uv(const Vec3& d) {
    float u = 0.5f + std::atan2(d.z, d.x) * (0.5f * kInvPi);
    float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) * kInvPi;
    if (!(u >= 0.0f)) u = 0.0f;  // NaN directions land somewhere harmless
    return {std::min(u, 0x1.fffffep-1f), std::clamp(v, 0.0f, 0x1.fffffep-1f)};
}

Vec3 EnvironmentMap::uv_to_dir(Vec2 uv) {
    const float theta = uv.y * kPi, phi = (uv.x - 0.5f) * 2.0f * kPi;
    const float st = std::sin(theta);
    return {st * std::cos(phi), std::cos(theta), st * std::sin(phi)};
}

// World = R_y(rotation) * table frame.
Vec3 EnvironmentMap::to_local(const Vec3& w) const {
    return {cos_r_ * w.x - sin_r_ * w.z, w.y, sin_r_ * w.x + cos_r_ * w.z};
}
Vec3 EnvironmentMap::to_world(const Vec3& d) const {
    return {cos_r_ * d.x + sin_r_ * d.z, d.y, -sin_r_ * d.x + cos_r_ * d.z};
}

Vec3 EnvironmentMap::lookup(Vec2 uv) const {
    if (texels_.empty()) return Vec3(0.0f);
    // Texel centres at (i + 0.5) / size; u wraps, v clamps.
    float fx = uv.x * float(width_) - 0.5f, fy = uv.y * float(height_) - 0.5f;
    float x0f = std::floor(fx), y0f = std::floor(fy);
    float tx = fx - x0f, ty = fy - y0f;
    int x0 = static_cast<int>(x0f), y0 = static_cast<int>(y0f);
    auto wrap = [&](int x) { return ((x % width_) + width_) % width_; };
    auto clampy = [&](int y) { return std::clamp(y, 0, height_ - 1); };
    auto at = [&](int x, int y) { return texels_[size_t(clampy(y)) * size_t(width_) + size_t(wrap(x))]; };
    return (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x0 + 1, y0)) +
           ty * ((1 - tx) * at(x0, y0 + 1) + tx * at(x0 + 1, y0 + 1));
}

Vec3 EnvironmentMap::eval(const Vec3& w) const {
    float len = glm::length(w);
    if (!(len > 0.0f) || !std::isfinite(len)) return Vec3(0.0f);
    return lookup(dir_to_uv(to_local(w / len))) * scale_;
}

std::optional<EnvironmentSample> EnvironmentMap::sample(Vec2 u) const {
    if (dist_.empty()) return std::nullopt;
    float map_pdf = 0.0f;
    Vec2 uv = dist_.sample(u, &map_pdf);
    const float theta = uv.y * kPi;
    const float st = std::sin(theta);
    if (!(map_pdf > 0.0f) || !(st > 0.0f)) return std::nullopt;
    EnvironmentSample s;
    s.wi = glm::normalize(to_world(uv_to_dir(uv)));
    s.pdf = map_pdf / (2.0f * kPi * kPi * st);
    s.le = lookup(uv) * scale_;
    if (!std::isfinite(s.pdf)) return std::nullopt;
    return s;
}

float EnvironmentMap::pdf(const Vec3& w) const {
    if (dist_.empty()) return 0.0f;
    Vec3 d = to_local(w);
    float st = std::sqrt(std::fmax(0.0f, d.x * d.x + d.z * d.z));
    if (!(st > 0.0f)) return 0.0f;
    return dist_.pdf(dir_to_uv(d)) / (2.0f * kPi * kPi * st);
}

}  // namespace ptcr

namespace ptcr {

Vec3 EnvironmentMap::eval_pdf(const Vec3& w, float* pdf) const {
    const Vec3 d = to_local(w);
    const Vec2 uv = dir_to_uv(d);
    const float st = std::sqrt(std::fmax(0.0f, d.x * d.x + d.z * d.z));
    *pdf = (dist_.empty() || !(st > 0.0f)) ? 0.0f : dist_.pdf(uv) / (2.0f * kPi * kPi * st);
    return lookup(uv) * scale_;
}

}  // namespace ptcr
