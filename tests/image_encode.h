// 8-bit images encoded in memory by stb_image_write, for tests that write texture files.
#pragma once
#include <doctest/doctest.h>

#include <string>
#include <vector>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include "platform/third_party.h"
RT_THIRD_PARTY_BEGIN
#include <stb/stb_image_write.h>
RT_THIRD_PARTY_END

namespace rt::test {

inline void appendBytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

// An 8-bit image of `channels` bytes per texel, row 0 the top, in the format of `ext`.
inline std::string encode(const std::string& ext, int w, int h, int channels, const std::vector<unsigned char>& bytes) {
    std::string out;
    if (ext == "png") stbi_write_png_to_func(appendBytes, &out, w, h, channels, bytes.data(), w * channels);
    if (ext == "bmp") stbi_write_bmp_to_func(appendBytes, &out, w, h, channels, bytes.data());
    if (ext == "tga") stbi_write_tga_to_func(appendBytes, &out, w, h, channels, bytes.data());
    if (ext == "jpg") stbi_write_jpg_to_func(appendBytes, &out, w, h, channels, bytes.data(), 100);
    REQUIRE(!out.empty());
    return out;
}

}  // namespace rt::test
