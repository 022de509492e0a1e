#pragma once
// The selection outline's mask: for every pixel of a (usually half-resolution) view, whether the
// first surface a camera ray hits belongs to the selected object. Traced from the baked scene on
// a low-priority thread of its own (one ray per pixel), so the UI thread never waits for it; the
// display shader edge-detects the mask into a silhouette outline (shaders/outline.frag).
// GL-free: it lives in ptcr_view_core and is unit tested without a display.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/scene_desc.h"
#include "renderer/scene/render_scene.h"

namespace ptcr::ui {

/// One computed mask: `pixels` (width x height, top row first) are 255 where the selected
/// object is the first hit, else 0; `outline` is 255 on the pixels just outside it (see
/// outline_of_mask), what the display draws.
struct SelectionMaskImage {
    int width = 0, height = 0;
    std::vector<uint8_t> pixels;
    std::vector<uint8_t> outline;
    int object = -1;       ///< the object it shows
    CameraDesc camera;     ///< the view it was traced for
    const RenderScene* scene = nullptr;  ///< identity of the baked scene (not owned; compare only)
    /// Bounding rectangle of the covered pixels [x0, x1) x [y0, y1); empty (x0 >= x1) when the
    /// object is nowhere visible.
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    uint64_t serial = 0;   ///< bumped for every published mask
    double trace_ms = 0.0; ///< how long the worker took (tracing and edge detection)
    std::chrono::steady_clock::time_point requested;  ///< when its view was asked for
    bool empty() const { return x0 >= x1 || y0 >= y1; }
};

/// Traces the mask synchronously (the worker's job; tests call it directly). The lens is
/// closed (a pinhole at its centre) like picking. `cancelled`, polled once per row, aborts the
/// trace and returns false.
bool trace_selection_mask(const RenderScene& scene, const CameraDesc& camera, int width, int height, int object,
                          SelectionMaskImage& out, const std::function<bool()>& cancelled = {});

/// The outline of a mask, around the silhouette (the object itself stays uncovered): 255 on the
/// pixels outside the mask with a mask pixel among their 8 neighbours, 110 on the next ring
/// out (a soft edge), else 0. Edge detection here, once per mask, keeps the display pass one
/// texture fetch per pixel.
std::vector<uint8_t> outline_of_mask(const std::vector<uint8_t>& mask, int width, int height);

class SelectionMask {
public:
    /// `nice` > 0 lowers the worker thread's priority (Linux nice), below the renderer's.
    explicit SelectionMask(int nice = 0);
    ~SelectionMask();
    SelectionMask(const SelectionMask&) = delete;
    SelectionMask& operator=(const SelectionMask&) = delete;

    /// Asks for the mask of `object` (-1: none) in `scene` seen by `camera` at width x height.
    /// Cheap when nothing changed. Another object or scene cancels the running trace; a camera
    /// move or a new size does not (while orbiting, a trace slower than a frame would never
    /// finish): the newest view is traced next.
    void request(std::shared_ptr<const RenderScene> scene, const CameraDesc& camera, int width, int height,
                 int object);
    /// The newest finished mask (nullptr before the first, or after a request with object -1).
    std::shared_ptr<const SelectionMaskImage> result() const;
    /// True while the latest request has not been traced yet.
    bool busy() const;

private:
    struct Request {
        std::shared_ptr<const RenderScene> scene;
        CameraDesc camera;
        int width = 0, height = 0, object = -1;
        uint64_t serial = 0;
        std::chrono::steady_clock::time_point time;
    };
    void worker_loop();

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    Request request_;
    uint64_t done_serial_ = 0;  ///< request serial of the last finished (or dropped) trace
    std::shared_ptr<const SelectionMaskImage> result_;
    uint64_t published_ = 0;
    bool quit_ = false;
    int nice_ = 0;
    std::thread thread_;
};

}  // namespace ptcr::ui
