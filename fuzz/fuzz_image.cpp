// libFuzzer target: ptcr::load_image_memory (PNG/JPEG/HDR/EXR/... decoding from memory).
#include <cstdint>
#include <string>

#include "engine/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto result = ptcr::load_image_memory(data, size, "fuzz-input");
    (void)result;
    return 0;
}
