// libFuzzer target: ptcr::load_gltf, then RenderScene::bake. The first input byte picks the
// container (even: ".gltf" JSON, odd: ".glb" binary); the remaining bytes are the file.
#include "engine/loaders/gltf_loader.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const char* ext = (data[0] & 1) ? ".glb" : ".gltf";
    const std::string path = ptcr::fuzz::write_input(data + 1, size - 1, ext);
    ptcr::fuzz::bake_result(ptcr::load_gltf(path));
    return 0;
}
