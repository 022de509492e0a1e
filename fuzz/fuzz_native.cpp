// libFuzzer target: ptcr::load_native_scene on a temp ".json" file, then RenderScene::bake.
#include "engine/loaders/native_scene.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ptcr::fuzz::write_input(data, size, ".json");
    ptcr::fuzz::bake_result(ptcr::load_native_scene(path));
    return 0;
}
