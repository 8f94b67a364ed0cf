// Images written by the tests (stb_image_write, in memory): the texture files they load.
#pragma once
#include <string>
#include <vector>

namespace rt::test {

// An 8-bit image of `channels` bytes per texel, row 0 the top, in the format of `ext`
// (png, bmp, tga or jpg).
std::string encode(const std::string& ext, int w, int h, int channels, const std::vector<unsigned char>& bytes);

// A Radiance HDR image of `channels` floats per texel, row 0 the top.
std::string encodeHdr(int w, int h, int channels, const std::vector<float>& texels);

}  // namespace rt::test
