// tinygltf as every file here includes it: the macros change its classes' members, so all
// must see the same ones. It parses JSON, buffers and GLB containers only; images are
// decoded by our texture reader (scene/texture_file.h), so its stb copies stay out.
#pragma once
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include "platform/third_party.h"
RT_THIRD_PARTY_BEGIN
#include <tiny_gltf.h>
RT_THIRD_PARTY_END
