// libFuzzer target: ptcr::load_scn on a temp ".scn" file, then RenderScene::bake.
#include "engine/loaders/scn_loader.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = ptcr::fuzz::write_input(data, size, ".scn");
    ptcr::fuzz::bake_result(ptcr::load_scn(path));
    return 0;
}
