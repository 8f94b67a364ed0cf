#include "image_encode.h"

#include <doctest/doctest.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include "platform/third_party.h"
RT_THIRD_PARTY_BEGIN
#include <stb/stb_image_write.h>
RT_THIRD_PARTY_END

namespace rt::test {

namespace {

void appendBytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

}  // namespace

std::string encode(const std::string& ext, int w, int h, int channels, const std::vector<unsigned char>& bytes) {
    std::string out;
    if (ext == "png") stbi_write_png_to_func(appendBytes, &out, w, h, channels, bytes.data(), w * channels);
    if (ext == "bmp") stbi_write_bmp_to_func(appendBytes, &out, w, h, channels, bytes.data());
    if (ext == "tga") stbi_write_tga_to_func(appendBytes, &out, w, h, channels, bytes.data());
    if (ext == "jpg") stbi_write_jpg_to_func(appendBytes, &out, w, h, channels, bytes.data(), 100);
    REQUIRE(!out.empty());
    return out;
}

std::string encodeHdr(int w, int h, int channels, const std::vector<float>& texels) {
    std::string out;
    stbi_write_hdr_to_func(appendBytes, &out, w, h, channels, texels.data());
    REQUIRE(!out.empty());
    return out;
}

}  // namespace rt::test
