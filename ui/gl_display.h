#pragma once
// Shows the float film in the window: uploads it as an RGB32F texture and draws it through the
// display shader (shaders/display.frag: exposure, tone mapping, sRGB, dither). Display settings
// are uniforms only: changing them never touches the render. The selection outline is drawn over
// it from a mask texture (shaders/outline.frag).
#include <cstdint>

#include "engine/diagnostics.h"
#include "renderer/session/film.h"
#include "renderer/image/image_io.h"

namespace ptcr::ui {

class GlDisplay {
public:
    GlDisplay() = default;
    ~GlDisplay();
    GlDisplay(const GlDisplay&) = delete;
    GlDisplay& operator=(const GlDisplay&) = delete;

    /// Compiles the shaders (needs a current GL 3.3 context). Returns false and fills `error`.
    Failure init();
    /// Uploads a film (any size; reallocates the texture when the size changes).
    void upload(const FilmSnapshot& film);
    /// Uploads raw RGB floats (tests).
    void upload(int width, int height, const float* rgb);
    /// Draws the film stretched over the viewport (x, y, w, h in framebuffer pixels) of the
    /// framebuffer bound when called.
    void draw(int x, int y, int w, int h, const DisplaySettings& display);
    /// Runs the display shader over the film into the currently bound framebuffer at (x, y, w, h).
    void draw_direct(int x, int y, int w, int h, const DisplaySettings& display) const;
    /// Uploads the selection outline's coverage (SelectionMaskImage::outline: width x height
    /// bytes, top row first); a null `mask` removes it.
    void upload_mask(int width, int height, const uint8_t* mask);
    bool has_mask() const { return mask_w_ > 0; }
    /// Draws the outline (shaders/outline.frag) stretched over the viewport (x, y, w, h) of the
    /// bound framebuffer, blended, only inside the mask-pixel rectangle [mx0, mx1) x [my0, my1)
    /// (top-down mask coordinates; a scissor keeps the pass cheap on software GL).
    void draw_outline(int x, int y, int w, int h, int mx0, int my0, int mx1, int my1, const float rgba[4]) const;
    bool has_image() const { return tex_w_ > 0; }
    int image_width() const { return tex_w_; }
    int image_height() const { return tex_h_; }

private:
    unsigned program_ = 0, vao_ = 0, texture_ = 0;
    unsigned fbo_ = 0, mapped_ = 0;  ///< the tone-mapped 8-bit image
    int mapped_w_ = 0, mapped_h_ = 0;
    bool mapped_valid_ = false;
    DisplaySettings mapped_settings_;
    int tex_w_ = 0, tex_h_ = 0;
    unsigned outline_program_ = 0, mask_ = 0;
    int mask_w_ = 0, mask_h_ = 0;
    int loc_mask_ = -1, loc_color_ = -1;
    int loc_film_ = -1, loc_exposure_ = -1, loc_tonemap_ = -1, loc_dither_ = -1, loc_size_ = -1;
};

/// The shader's integer code of a tone mapping operator.
int tonemap_shader_code(ToneMap t);

}  // namespace ptcr::ui
