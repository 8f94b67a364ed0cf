// libFuzzer target: an OBJ mesh with the material library it may name (mesh.mtl; see
// fuzz_input.h), through the loader the command line uses (pre-scan, tinyobjloader,
// MTL checks, ear clipping, framing). InputError is expected; anything else is a finding.
#include <cstdint>

#include "scene/input_error.h"
#include "scene/load.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = rt::fuzz::writeInput(data, size, {"mesh.obj", "mesh.mtl"});
    std::vector<std::string> warnings;
    try {
        rt::loadScene(path, warnings);
    } catch (const rt::InputError&) {
    }
    return 0;
}
