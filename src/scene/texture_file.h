// Reading a texture image: PNG, JPEG, TGA and BMP through stb_image (8 bits a channel),
// HDR and PFM through scene/hdr_image.h (linear floats). 8-bit colour is sRGB, decoded
// to linear here; alpha, data and normal-map channels are value / 255. The texels come
// out row 0 the top of the image, as the file shows it.
#pragma once
#include <string>

#include "scene/texture.h"

namespace rt {

// Throws InputError "PATH: problem" for a file that cannot be read, is of no supported
// format, is truncated, too large (scene/hdr_image.h's limits) or holds non-finite or
// negative values.
Texture loadTexture(const std::string& path, TextureUse use);

// The same for an 8-bit image (PNG, JPEG, TGA, BMP) already in memory, such as one a glTF
// file embeds; name stands for the path in the texture and in errors.
Texture decodeTexture(const std::string& name, const std::string& bytes, TextureUse use);

}  // namespace rt
