// libFuzzer target: a glTF scene through the loader the command line uses (tinygltf, then
// our checks of accessors, nodes, materials and images). An input starting "glTF" is a
// .glb; otherwise the JSON of a .gltf, with scene.bin as the part after a "#8<" line
// (fuzz_input.h). InputError is expected; anything else is a finding.
#include <cstdint>
#include <cstring>

#include "scene/input_error.h"
#include "scene/load.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = binary ? rt::fuzz::writeInput(data, size, {"scene.glb"})
                                    : rt::fuzz::writeInput(data, size, {"scene.gltf", "scene.bin"});
    std::vector<std::string> warnings;
    try {
        rt::loadScene(path, warnings);
    } catch (const rt::InputError&) {
    }
    return 0;
}
