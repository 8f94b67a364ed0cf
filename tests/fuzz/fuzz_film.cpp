// libFuzzer target: a film file (checkpoint or shard) as --resume and `render merge`
// read it. InputError is expected; anything else is a finding.
#include <cstdint>

#include "render/film_file.h"
#include "scene/input_error.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = rt::fuzz::writeInput(data, size, {"input.film"});
    rt::FilmInfo info;
    try {
        rt::readFilmFile(path, info);
    } catch (const rt::InputError&) {
    }
    return 0;
}
