// tinygltf's implementation, compiled once (scene/tiny_gltf_config.h).
#define TINYGLTF_IMPLEMENTATION
#include "scene/tiny_gltf_config.h"
