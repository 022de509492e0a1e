#include "engine/background.h"

#include "engine/image.h"

namespace ptcr {

bool set_background_map(SceneDesc& s, const std::string& path, Diagnostics& diag, const FileLoc& loc) {
    BackgroundDesc& bg = s.background;
    bg.path = path;
    ImageLoadResult r = load_image_file(path);
    if (!r.image) {
        bg.kind = BackgroundDesc::Kind::Constant;
        bg.image = -1;
        bg.color = bg.color * bg.intensity;
        diag.warning(loc, "environment map '" + path + "': " + r.error +
                              "; using a constant background of the tint x intensity");
        return false;
    }
    r.image->name = path;
    bg.kind = BackgroundDesc::Kind::Map;
    bg.image = s.add_image(std::move(*r.image));
    return true;
}

}  // namespace ptcr
