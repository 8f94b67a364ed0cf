// libFuzzer target: a texture image through the loader MTL maps use (stb_image for PNG,
// JPEG, TGA and BMP; scene/hdr_image.h for HDR and PFM, picked by the input's first bytes
// as the extension picks them), then the mip pyramid and a lookup. InputError is
// expected; anything else is a finding.
#include <cstdint>
#include <string_view>

#include "scene/input_error.h"
#include "scene/texture_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view head(reinterpret_cast<const char*>(data), size < 2 ? size : 2);
    const char* name = head == "#?" ? "image.hdr" : (head == "PF" || head == "Pf") ? "image.pfm" : "image.png";
    const std::string path = rt::fuzz::writeInput(data, size, {name});
    try {
        const rt::Texture t = rt::loadTexture(path, size % 2 ? rt::TextureUse::Colour : rt::TextureUse::Alpha);
        t.lookup(rt::Vec2(0.3f, -2.7f), 0.01f, false);
    } catch (const rt::InputError&) {
    }
    return 0;
}
