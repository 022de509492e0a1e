// OBJ import (stub until implemented).
#include "engine/loaders/obj_loader.h"

namespace ptcr {

LoadResult load_obj(const std::string& path) {
    LoadResult r;
    r.diagnostics.error({path, 0}, "OBJ import is not implemented yet");
    return r;
}

}  // namespace ptcr
