#pragma once
// The viewer's input state between frames (used by ui/app_input.cpp): what the mouse is
// dragging and the scroll and key presses the window's callbacks queued since the last frame.
#include <vector>

#include "engine/math.h"

namespace ptcr::ui {

/// A mouse drag, from the press to the release of one button.
struct DragState {
    enum class Mode {
        None,     ///< no button held (over the view)
        Pending,  ///< left button held on the background: a click, or an orbit once it moves
        Orbit,
        Pan,
        Move,     ///< the selected object follows the cursor in the view plane
        Look,     ///< fly mode
    };
    Mode mode = Mode::None;
    int button = -1;
    double press_x = 0, press_y = 0, last_x = 0, last_y = 0;  ///< window coordinates
    Mat4d start_transform{1.0};  ///< Move: the object's transform at the press
    Vec3d pivot{0.0};            ///< Move: the picked point on the object
    bool moved_object = false;   ///< Move: the document has an edit of this drag to merge into

    /// Button `b` went down at (x, y): the drag starts in mode `m`.
    void press(int b, double x, double y, Mode m) {
        button = b;
        press_x = last_x = x;
        press_y = last_y = y;
        mode = m;
    }
    void release() {
        mode = Mode::None;
        button = -1;
    }
};

/// Input the GLFW callbacks queued for the next frame.
struct InputQueue {
    struct KeyPress {
        int key, mods;
    };
    double scroll = 0.0;               ///< wheel steps
    std::vector<KeyPress> key_presses;  ///< in order; a tap shorter than a frame still counts
};

}  // namespace ptcr::ui
