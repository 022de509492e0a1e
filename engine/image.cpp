// Image loading (stub until implemented).
#include "engine/image.h"

namespace ptcr {

ImageLoadResult load_image_file(const std::string& path) { return {std::nullopt, path + ": image loading not implemented"}; }
ImageLoadResult load_image_memory(const uint8_t*, size_t, const std::string& name) {
    return {std::nullopt, name + ": image loading not implemented"};
}
Image make_missing_texture_image(const std::string& name) {
    Image img;
    img.name = name;
    img.width = img.height = 8;
    img.channels = 4;
    img.u8.resize(8 * 8 * 4);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            bool m = ((x / 2) + (y / 2)) % 2 == 0;
            uint8_t* p = &img.u8[static_cast<size_t>(4 * (y * 8 + x))];
            p[0] = m ? 255 : 0; p[1] = 0; p[2] = m ? 255 : 0; p[3] = 255;
        }
    return img;
}

}  // namespace ptcr
