// Reading glTF 2.0 accessors (spec section 3.6) into plain arrays, every one checked
// first: its component type and type against the attribute's, its buffer view and
// buffer in range, byteStride, count, and the values finite (indices: in range).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace tinygltf {
class Model;
}

namespace rt {

// Each throws InputError "what: accessors[i]: problem" (what names the user, e.g.
// "meshes[0].primitives[1].POSITION"); sparse accessors and ones without a buffer view
// are refused.
// VEC3 of FLOAT (POSITION, NORMAL).
std::vector<Vec3> readVec3Accessor(const tinygltf::Model& model, int accessor, const std::string& what);
// VEC2 of FLOAT, or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT (TEXCOORD_0).
std::vector<Vec2> readUvAccessor(const tinygltf::Model& model, int accessor, const std::string& what);
// SCALAR of UNSIGNED_BYTE / SHORT / INT, each below vertexCount.
std::vector<uint32_t> readIndexAccessor(const tinygltf::Model& model, int accessor, const std::string& what,
                                        size_t vertexCount);

}  // namespace rt
