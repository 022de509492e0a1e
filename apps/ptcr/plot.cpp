#include "plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "renderer/image/image_io.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace ptcr::cli {

namespace {
struct Canvas {
    int w, h;
    std::vector<float> rgb;
    Canvas(int width, int height) : w(width), h(height), rgb(size_t(width) * size_t(height) * 3, 1.0f) {}
    void set(int x, int y, Vec3 c) {
        if (x < 0 || y < 0 || x >= w || y >= h) return;
        size_t i = 3 * (size_t(y) * w + x);
        rgb[i] = c.x, rgb[i + 1] = c.y, rgb[i + 2] = c.z;
    }
    void rect(int x0, int y0, int x1, int y1, Vec3 c) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) set(x, y, c);
    }
    void line(double x0, double y0, double x1, double y1, Vec3 c, int thick = 1) {
        int n = int(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))) + 1;
        for (int i = 0; i <= n; ++i) {
            double t = double(i) / n;
            int x = int(std::lround(x0 + (x1 - x0) * t)), y = int(std::lround(y0 + (y1 - y0) * t));
            rect(x - thick / 2, y - thick / 2, x - thick / 2 + thick, y - thick / 2 + thick, c);
        }
    }
    // stb_easy_font quads, scaled by `scale`.
    void text(int x, int y, const std::string& s, Vec3 c, int scale = 1) {
        static char buf[64000];
        std::string copy = s;
        int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buf, sizeof(buf));
        for (int q = 0; q < quads; ++q) {
            const float* v = reinterpret_cast<const float*>(buf + q * 64);
            float xa = v[0], ya = v[1], xb = v[8], yb = v[9];  // vertices 0 and 2 (16 bytes each)
            rect(x + int(xa * scale), y + int(ya * scale), x + int(xb * scale), y + int(yb * scale), c);
        }
    }
    static int text_width(const std::string& s) {
        std::string copy = s;
        return stb_easy_font_width(copy.data());
    }
};

const Vec3 kColors[] = {{0.85f, 0.1f, 0.1f}, {0.1f, 0.35f, 0.85f}, {0.1f, 0.6f, 0.15f},
                        {0.75f, 0.45f, 0.0f}, {0.55f, 0.15f, 0.7f}, {0.0f, 0.6f, 0.65f},
                        {0.4f, 0.4f, 0.4f}, {0.9f, 0.3f, 0.6f}, {0.45f, 0.3f, 0.1f}, {0.0f, 0.0f, 0.0f}};

std::string decade_label(int e) {
    char b[32];
    if (e >= -2 && e <= 3) std::snprintf(b, sizeof b, "%g", std::pow(10.0, e));
    else std::snprintf(b, sizeof b, "1e%d", e);
    return b;
}
}  // namespace

Failure write_loglog_plot(const PlotSpec& spec, const std::string& png_path) {
    Canvas cv(spec.width, spec.height);
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto& s : spec.series)
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
            if (s.x[i] > 0 && s.y[i] > 0 && std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
                xmin = std::min(xmin, std::log10(s.x[i])), xmax = std::max(xmax, std::log10(s.x[i]));
                ymin = std::min(ymin, std::log10(s.y[i])), ymax = std::max(ymax, std::log10(s.y[i]));
            }
    if (xmin > xmax) xmin = -1, xmax = 1, ymin = -1, ymax = 1;
    xmin = std::floor(xmin), xmax = std::max(xmin + 1, std::ceil(xmax));
    ymin = std::floor(ymin), ymax = std::max(ymin + 1, std::ceil(ymax));
    const int L = 70, R = 190, T = 50, B = 50;  // margins; the legend sits on the right
    const int pw = spec.width - L - R, ph = spec.height - T - B;
    auto px = [&](double lx) { return L + (lx - xmin) / (xmax - xmin) * pw; };
    auto py = [&](double ly) { return T + (ymax - ly) / (ymax - ymin) * ph; };
    const Vec3 grid(0.85f), axis(0.0f);
    for (int e = int(xmin); e <= int(xmax); ++e) {
        cv.line(px(e), T, px(e), T + ph, grid);
        std::string l = decade_label(e);
        cv.text(int(px(e)) - Canvas::text_width(l), T + ph + 8, l, axis, 2);
    }
    for (int e = int(ymin); e <= int(ymax); ++e) {
        cv.line(L, py(e), L + pw, py(e), grid);
        std::string l = decade_label(e);
        cv.text(L - 8 - 2 * Canvas::text_width(l), int(py(e)) - 6, l, axis, 2);
    }
    cv.line(L, T, L, T + ph, axis);
    cv.line(L, T + ph, L + pw, T + ph, axis);
    cv.text(L, 6, spec.title, axis, 2);
    cv.text(L + pw / 2 - Canvas::text_width(spec.x_label), spec.height - 22, spec.x_label, axis, 2);
    cv.text(6, T - 22, spec.y_label, axis, 2);
    for (size_t si = 0; si < spec.series.size(); ++si) {
        const auto& s = spec.series[si];
        const Vec3 c = kColors[si % (sizeof kColors / sizeof kColors[0])];
        bool have_prev = false;
        double ox = 0, oy = 0;
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!(s.x[i] > 0 && s.y[i] > 0 && std::isfinite(s.x[i]) && std::isfinite(s.y[i]))) continue;
            double x = px(std::log10(s.x[i])), y = py(std::log10(s.y[i]));
            if (have_prev) cv.line(ox, oy, x, y, c, 2);
            cv.rect(int(x) - 3, int(y) - 3, int(x) + 4, int(y) + 4, c);
            ox = x, oy = y, have_prev = true;
        }
        const int ly = T + 10 + int(si) * 22;
        cv.rect(L + pw + 14, ly, L + pw + 30, ly + 12, c);
        cv.text(L + pw + 36, ly - 1, s.name, axis, 2);
    }
    Image img = Image::rgb(spec.width, spec.height, std::move(cv.rgb));
    DisplaySettings d;
    d.tonemap = ToneMap::None;
    d.dither = false;
    return write_image(png_path, img, d);
}

}  // namespace ptcr::cli
