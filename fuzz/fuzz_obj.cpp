// libFuzzer target: ptcr::load_obj on a temp ".obj" file, then RenderScene::bake.
#include "engine/loaders/obj_loader.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ptcr::fuzz::write_input(data, size, ".obj");
    ptcr::fuzz::bake_result(ptcr::load_obj(path));
    return 0;
}
