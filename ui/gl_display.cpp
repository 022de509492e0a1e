#include "ui/gl_display.h"

#include <epoxy/gl.h>

#include <string>

#include "ui/shaders.h"

namespace ptcr::ui {

namespace {

GLuint compile(GLenum kind, const char* src, const char* name, std::string* error) {
    GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        if (error) *error = std::string(name) + ": " + log;
        glDeleteShader(s);
        return 0;
    }
    return s;
}

// Links the full-screen vertex shader with fragment shader `fs` (named `fs_name` in errors).
GLuint link_program(const char* fs, const char* fs_name, std::string* error) {
    GLuint vs = compile(GL_VERTEX_SHADER, shaders::k_display_vert, "display.vert", error);
    if (!vs) return 0;
    GLuint f = compile(GL_FRAGMENT_SHADER, fs, fs_name, error);
    if (!f) {
        glDeleteShader(vs);
        return 0;
    }
    GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, f);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetProgramInfoLog(program, sizeof log, nullptr, log);
        if (error) *error = std::string(fs_name) + " link: " + log;
        glDeleteProgram(program);
        return 0;
    }
    return program;
}

void texture_params(GLint filter) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

}  // namespace

int tonemap_shader_code(ToneMap t) {
    switch (t) {
        case ToneMap::None: return 0;
        case ToneMap::Reinhard: return 1;
        case ToneMap::AcesFitted: return 2;
        case ToneMap::PbrNeutral: return 3;
        case ToneMap::Agx: return 4;
    }
    return 0;
}

GlDisplay::~GlDisplay() {
    if (mask_) glDeleteTextures(1, &mask_);
    if (outline_program_) glDeleteProgram(outline_program_);
    if (mapped_) glDeleteTextures(1, &mapped_);
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (texture_) glDeleteTextures(1, &texture_);
    if (vao_) glDeleteVertexArrays(1, &vao_);
    if (program_) glDeleteProgram(program_);
}

Failure GlDisplay::init() {
    std::string error;
    program_ = link_program(shaders::k_display_frag, "display.frag", &error);
    if (!program_) return error;
    outline_program_ = link_program(shaders::k_outline_frag, "outline.frag", &error);
    if (!outline_program_) return error;
    loc_film_ = glGetUniformLocation(program_, "u_film");
    loc_exposure_ = glGetUniformLocation(program_, "u_exposure");
    loc_tonemap_ = glGetUniformLocation(program_, "u_tonemap");
    loc_dither_ = glGetUniformLocation(program_, "u_dither");
    loc_size_ = glGetUniformLocation(program_, "u_film_size");
    loc_mask_ = glGetUniformLocation(outline_program_, "u_mask");
    loc_color_ = glGetUniformLocation(outline_program_, "u_color");
    glGenVertexArrays(1, &vao_);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    texture_params(GL_NEAREST);
    glGenTextures(1, &mask_);
    glBindTexture(GL_TEXTURE_2D, mask_);
    texture_params(GL_LINEAR);
    return std::nullopt;
}

void GlDisplay::upload_mask(int width, int height, const uint8_t* mask) {
    if (width <= 0 || height <= 0 || !mask) {
        mask_w_ = mask_h_ = 0;
        return;
    }
    glBindTexture(GL_TEXTURE_2D, mask_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (width != mask_w_ || height != mask_h_) {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, width, height, 0, GL_RED, GL_UNSIGNED_BYTE, mask);
        mask_w_ = width;
        mask_h_ = height;
    } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RED, GL_UNSIGNED_BYTE, mask);
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

void GlDisplay::draw_outline(int x, int y, int w, int h, int mx0, int my0, int mx1, int my1,
                             const float rgba[4]) const {
    if (mask_w_ <= 0 || w <= 0 || h <= 0 || mx0 >= mx1 || my0 >= my1) return;
    // The rectangle in framebuffer pixels (GL rows run bottom-up), one pixel of margin.
    const double sx = double(w) / mask_w_, sy = double(h) / mask_h_;
    const int x0 = x + static_cast<int>(mx0 * sx) - 1, x1 = x + static_cast<int>(mx1 * sx + 0.999) + 1;
    const int y1 = y + h - static_cast<int>(my0 * sy) + 1, y0 = y + h - static_cast<int>(my1 * sy + 0.999) - 1;
    glViewport(x, y, w, h);
    glEnable(GL_SCISSOR_TEST);
    glScissor(x0, y0, x1 - x0, y1 - y0);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(outline_program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, mask_);
    glUniform1i(loc_mask_, 0);
    glUniform4f(loc_color_, rgba[0], rgba[1], rgba[2], rgba[3]);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
}

void GlDisplay::upload(const FilmSnapshot& film) {
    if (film.width <= 0 || film.height <= 0 || film.rgb.size() < 3u * film.width * film.height) return;
    upload(film.width, film.height, film.rgb.data());
}

void GlDisplay::upload(int width, int height, const float* rgb) {
    mapped_valid_ = false;
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    if (width != tex_w_ || height != tex_h_) {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, width, height, 0, GL_RGB, GL_FLOAT, rgb);
        tex_w_ = width;
        tex_h_ = height;
    } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGB, GL_FLOAT, rgb);
    }
}

void GlDisplay::draw(int x, int y, int w, int h, const DisplaySettings& display) {
    if (!has_image() || w <= 0 || h <= 0) return;
    GLint target_fbo = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target_fbo);
    const bool same = mapped_settings_.exposure_ev == display.exposure_ev &&
                      mapped_settings_.tonemap == display.tonemap && mapped_settings_.dither == display.dither;
    if (!mapped_valid_ || !same || mapped_w_ != tex_w_ || mapped_h_ != tex_h_) {
        if (!fbo_) {
            glGenFramebuffers(1, &fbo_);
            glGenTextures(1, &mapped_);
        }
        if (mapped_w_ != tex_w_ || mapped_h_ != tex_h_) {
            glBindTexture(GL_TEXTURE_2D, mapped_);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, tex_w_, tex_h_, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
            glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
            glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, mapped_, 0);
            mapped_w_ = tex_w_;
            mapped_h_ = tex_h_;
        }
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        draw_direct(0, 0, tex_w_, tex_h_, display);
        mapped_valid_ = true;
        mapped_settings_ = display;
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(target_fbo));
    // A preview smaller than the window is scaled up smoothly; a full-size image is copied.
    const bool scaled = tex_w_ != w || tex_h_ != h;
    glBlitFramebuffer(0, 0, tex_w_, tex_h_, x, y, x + w, y + h, GL_COLOR_BUFFER_BIT, scaled ? GL_LINEAR : GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target_fbo));
}

void GlDisplay::draw_direct(int x, int y, int w, int h, const DisplaySettings& display) const {
    if (!has_image() || w <= 0 || h <= 0) return;
    glViewport(x, y, w, h);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glUniform1i(loc_film_, 0);
    glUniform1f(loc_exposure_, display.exposure_ev);
    glUniform1i(loc_tonemap_, tonemap_shader_code(display.tonemap));
    glUniform1i(loc_dither_, display.dither ? 1 : 0);
    glUniform2f(loc_size_, static_cast<float>(tex_w_), static_cast<float>(tex_h_));
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glUseProgram(0);
}

}  // namespace ptcr::ui
