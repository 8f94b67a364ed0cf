// glTF 2.0 scenes (.gltf with its buffers and images, or a binary .glb), read by tinygltf,
// appended to a Scene: the triangles of the default scene's node hierarchy with their
// materials (scene/gltf_material.h), and its first perspective camera.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "scene/obj_loader.h"
#include "scene/scene.h"

namespace rt {

// Whether path names a glTF file (.gltf or .glb, any case).
bool isGltfPath(const std::string& path);

// Appends the default scene (or scene 0) of path to scene: primitives of mode TRIANGLES
// (others are skipped with a warning), indexed or not, with POSITION, NORMAL (kept as
// shading normals) and TEXCOORD_0 (read where the material has a map), placed by their
// nodes' matrix or TRS transforms and then options.transform (normals by the inverse
// transpose; a mirroring transform has its winding flipped back, so front faces stay
// front). options.material replaces the file's materials (which are then not read).
// KHR_lights_punctual lights become point lights (spot lights too, with a warning) and
// directional lights, of color x intensity.
// Returns the camera of the first node with a perspective camera, in depth-first node
// order: eye at the node's origin, looking down its -z with its +y up, yfov as
// vfovDegrees and aspectRatio as width / height (height kept); znear and zfar ignored.
// Throws InputError "PATH: element: problem" for unreadable, truncated or malformed
// files (tinygltf's first error line), missing buffers, bad accessors, indices or
// transforms, a node hierarchy that is not a forest, extensions it requires that are
// not supported, and files without triangles. Warnings: everything read partly or
// ignored (spot cones, light ranges, orthographic cameras, skins, morph targets and
// animations among them).
std::optional<Camera> loadGltf(const std::string& path, Scene& scene, std::vector<std::string>& warnings,
                               const ObjOptions& options = {});

}  // namespace rt
