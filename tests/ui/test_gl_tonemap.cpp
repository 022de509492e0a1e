// The display shader against the CPU display transform (renderer/image/tonemap.cpp + to_srgb8): a
// ramp of HDR colours is drawn offscreen through shaders/display.frag and read back; every
// operator, with and without dither, must give the PNG writer's bytes within one level.
// Needs a display: ctest runs it under xvfb-run (and skips it when xvfb-run is missing).
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "renderer/image/image_io.h"
#include "ui/gl_display.h"

using namespace ptcr;

int main() {
    if (!glfwInit()) {
        std::fprintf(stderr, "SKIP: no display for GLFW\n");
        return 77;
    }
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow* win = glfwCreateWindow(64, 64, "ptcr gl test", nullptr, nullptr);
    if (!win) {
        std::fprintf(stderr, "SKIP: no OpenGL 3.3 core context\n");
        return 77;
    }
    glfwMakeContextCurrent(win);
    int failures = 0;
    {
        ui::GlDisplay display;
        if (Failure f = display.init()) {
            std::fprintf(stderr, "FAIL: shader: %s\n", f->c_str());
            return 1;
        }
        // The ramp: x spans 2^-14 .. 2^8 in radiance, rows vary the hue (grey, saturated
        // primaries, mixed colours, and out-of-range values: negative, NaN, infinity).
        const int W = 512, H = 8;
        Image img = Image::rgb(W, H, std::vector<float>(3u * W * H));
        const float hues[H][3] = {{1, 1, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0.5f, 0.1f}, {0.2f, 0.6f, 1}, {0.9f, 0.9f, 0.3f}, {1, 1, 1}};
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                float v = std::exp2(-14.0f + 22.0f * static_cast<float>(x) / (W - 1));
                for (int c = 0; c < 3; ++c) img.f32[3 * (y * W + x) + c] = v * hues[y][c];
                if (y == H - 1 && x % 7 == 0) img.f32[3 * (y * W + x)] = (x % 3 == 0) ? -1.0f : (x % 3 == 1) ? NAN : INFINITY;
            }
        display.upload(W, H, img.f32.data());

        GLuint fbo = 0, tex = 0;
        glGenFramebuffers(1, &fbo);
        glGenTextures(1, &tex);
        glBindTexture(GL_TEXTURE_2D, tex);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, W, H, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            std::fprintf(stderr, "FAIL: framebuffer incomplete\n");
            return 1;
        }
        for (ToneMap op : {ToneMap::None, ToneMap::Reinhard, ToneMap::AcesFitted, ToneMap::PbrNeutral, ToneMap::Agx}) {
            for (float ev : {0.0f, -2.5f, 3.0f}) {
                for (bool dither : {false, true}) {
                    DisplaySettings ds;
                    ds.exposure_ev = ev;
                    ds.tonemap = op;
                    ds.dither = dither;
                    display.draw(0, 0, W, H, ds);  // through the cached 8-bit image and the blit
                    std::vector<unsigned char> gpu(4u * W * H);
                    glPixelStorei(GL_PACK_ALIGNMENT, 1);
                    glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, gpu.data());
                    std::vector<unsigned char> cpu = to_srgb8(img, ds);
                    int worst = 0, wx = 0, wy = 0, wc = 0;
                    for (int y = 0; y < H; ++y)
                        for (int x = 0; x < W; ++x)
                            for (int c = 0; c < 3; ++c) {
                                // GL rows are bottom-up; image rows top-down.
                                int g = gpu[4u * ((H - 1 - y) * W + x) + c];
                                int k = cpu[3u * (y * W + x) + c];
                                if (std::abs(g - k) > worst) {
                                    worst = std::abs(g - k);
                                    wx = x;
                                    wy = y;
                                    wc = c;
                                }
                            }
                    const bool ok = worst <= 1;
                    std::printf("%s %-9s ev %+.1f dither %d: max difference %d levels%s\n", ok ? "ok  " : "FAIL",
                                tonemap_name(op), double(ev), dither ? 1 : 0, worst,
                                ok ? "" : (" at x " + std::to_string(wx) + " y " + std::to_string(wy) + " channel " + std::to_string(wc)).c_str());
                    if (!ok) ++failures;
                }
            }
        }
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteFramebuffers(1, &fbo);
        glDeleteTextures(1, &tex);
    }
    glfwDestroyWindow(win);
    glfwTerminate();
    return failures == 0 ? 0 : 1;
}
