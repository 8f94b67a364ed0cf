// libFuzzer target: a .scene file, with the mesh and material library it may name
// (mesh.obj, mesh.mtl; see fuzz_input.h), through the loader the command line uses.
// InputError is the expected answer to bad input; anything else is a finding.
#include <cstdint>

#include "scene/input_error.h"
#include "scene/load.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = rt::fuzz::writeInput(data, size, {"input.scene", "mesh.obj", "mesh.mtl"});
    std::vector<std::string> warnings;
    try {
        rt::loadScene(path, warnings);
    } catch (const rt::InputError&) {
    }
    return 0;
}
