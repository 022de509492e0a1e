#include "ui/selection_mask.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include "renderer/integrator/camera.h"
#include "ui/thread_priority.h"

namespace ptcr::ui {

namespace {
// Equal for the mask: the lens is closed, so only the pinhole geometry matters.
bool same_view(const CameraDesc& a, const CameraDesc& b) {
    return a.position == b.position && a.target == b.target && a.up == b.up && a.vfov_deg == b.vfov_deg &&
           a.orthographic == b.orthographic && a.ortho_height == b.ortho_height && a.aspect == b.aspect;
}
}  // namespace

bool trace_selection_mask(const RenderScene& scene, const CameraDesc& camera, int width, int height, int object,
                          SelectionMaskImage& out, const std::function<bool()>& cancelled) {
    width = std::max(1, width);
    height = std::max(1, height);
    CameraDesc c = camera;
    c.fstop = 0.0;
    c.aperture_radius = 0.0;
    Camera cam(c, width, height);
    cam.set_render_origin(scene.render_origin());
    out.width = width;
    out.height = height;
    out.object = object;
    out.camera = camera;
    out.scene = &scene;
    out.pixels.assign(static_cast<size_t>(width) * static_cast<size_t>(height), 0);
    int x0 = width, y0 = height, x1 = 0, y1 = 0;
    for (int y = 0; y < height; ++y) {
        if (cancelled && cancelled()) return false;
        uint8_t* row = out.pixels.data() + static_cast<size_t>(y) * static_cast<size_t>(width);
        for (int x = 0; x < width; ++x) {
            Ray r = cam.generate_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f, Vec2(0.5f));
            auto hit = scene.intersect(r);
            if (hit && hit->info.object == object) {
                row[x] = 255;
                x0 = std::min(x0, x);
                x1 = std::max(x1, x + 1);
                y0 = std::min(y0, y);
                y1 = y + 1;
            }
        }
    }
    out.x0 = x0;
    out.y0 = y0;
    out.x1 = x1;
    out.y1 = y1;
    out.outline = outline_of_mask(out.pixels, width, height);
    return true;
}

std::vector<uint8_t> outline_of_mask(const std::vector<uint8_t>& mask, int width, int height) {
    std::vector<uint8_t> out(mask.size(), 0);
    if (width <= 0 || height <= 0 || mask.size() != size_t(width) * size_t(height)) return out;
    auto at = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < width && y < height && mask[size_t(y) * size_t(width) + size_t(x)] != 0;
    };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (at(x, y)) continue;
            // Chebyshev distance to the mask: 1 gives the line, 2 its soft outer edge.
            int d = 3;
            for (int dy = -2; dy <= 2 && d > 1; ++dy)
                for (int dx = -2; dx <= 2 && d > 1; ++dx)
                    if (at(x + dx, y + dy)) d = std::min(d, std::max(std::abs(dx), std::abs(dy)));
            if (d <= 2) out[size_t(y) * size_t(width) + size_t(x)] = d == 1 ? 255 : 110;
        }
    return out;
}

SelectionMask::SelectionMask(int nice) : nice_(nice) {
    thread_ = std::thread([this] { worker_loop(); });
}

SelectionMask::~SelectionMask() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void SelectionMask::request(std::shared_ptr<const RenderScene> scene, const CameraDesc& camera, int width,
                            int height, int object) {
    std::lock_guard<std::mutex> lock(mutex_);
    Request& r = request_;
    if (r.scene == scene && r.width == width && r.height == height && r.object == object && same_view(r.camera, camera))
        return;
    r.scene = std::move(scene);
    r.camera = camera;
    r.width = width;
    r.height = height;
    r.object = object;
    r.time = std::chrono::steady_clock::now();
    ++r.serial;
    if (object < 0 || !r.scene) {
        result_.reset();  // nothing selected: no outline at once
        done_serial_ = r.serial;
    }
    wake_.notify_all();
}

std::shared_ptr<const SelectionMaskImage> SelectionMask::result() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return result_;
}

bool SelectionMask::busy() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return done_serial_ != request_.serial;
}

void SelectionMask::worker_loop() {
    lower_this_thread_priority(nice_);
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return quit_ || done_serial_ != request_.serial; });
        if (quit_) return;
        const Request job = request_;
        lock.unlock();
        auto img = std::make_shared<SelectionMaskImage>();
        bool ok = false;
        if (job.scene && job.object >= 0) {
            // Another object or scene abandons this trace (checked once per row); a new view or
            // size waits for it.
            auto cancelled = [&] {
                std::lock_guard<std::mutex> l(mutex_);
                return quit_ || request_.object != job.object || request_.scene != job.scene;
            };
            const auto t0 = std::chrono::steady_clock::now();
            ok = trace_selection_mask(*job.scene, job.camera, job.width, job.height, job.object, *img, cancelled);
            img->trace_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        }
        lock.lock();
        if (ok) {
            img->requested = job.time;
            if (request_.object == job.object) {  // a view of what is still selected
                img->serial = ++published_;
                result_ = std::move(img);
            }
        }
        if (request_.serial == job.serial) done_serial_ = job.serial;
    }
}

}  // namespace ptcr::ui
