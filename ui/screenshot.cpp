#include "ui/screenshot.h"

#include <epoxy/gl.h>
#include <stb_image_write.h>

#include <cstring>
#include <ctime>
#include <filesystem>
#include <vector>

namespace ptcr::ui {

Failure save_framebuffer_png(const std::string& path, int width, int height) {
    if (width <= 0 || height <= 0) return "empty framebuffer";
    std::vector<unsigned char> pixels(static_cast<size_t>(width) * height * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    // GL rows go bottom to top; PNG rows top to bottom.
    const size_t row = static_cast<size_t>(width) * 3;
    std::vector<unsigned char> tmp(row);
    for (int y = 0; y < height / 2; ++y) {
        unsigned char* a = pixels.data() + static_cast<size_t>(y) * row;
        unsigned char* b = pixels.data() + static_cast<size_t>(height - 1 - y) * row;
        std::memcpy(tmp.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, tmp.data(), row);
    }
    if (!stbi_write_png(path.c_str(), width, height, 3, pixels.data(), static_cast<int>(row)))
        return "cannot write " + path;
    return std::nullopt;
}

std::string screenshot_basename(uint64_t spp) {
    std::time_t now = std::time(nullptr);
    std::tm tm{};
    localtime_r(&now, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "ptcr-%Y%m%d-%H%M%S", &tm);
    return std::string(buf) + "-" + std::to_string(spp) + "spp";
}

Failure save_render(const FilmSnapshot& film, const DisplaySettings& display,
                                       const std::string& dir, std::string* written) {
    if (film.width <= 0) return "nothing rendered yet";
    Image img = Image::rgb(film.width, film.height, film.rgb);
    const std::string base = (std::filesystem::path(dir.empty() ? "." : dir) / screenshot_basename(film.min_spp)).string();
    if (auto e = write_image(base + ".png", img, display)) return base + ".png: " + *e;
    if (auto e = write_image(base + ".exr", img, display)) return base + ".exr: " + *e;
    if (written) *written = base + ".png, " + base + ".exr";
    return std::nullopt;
}

}  // namespace ptcr::ui
