// The one entry point from a command-line scene argument to a Scene.
#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rt {

// arg ending in ".scene": a scene file (scene_file.h); in ".obj": that mesh alone
// (obj_loader.h); in ".gltf" or ".glb": that glTF scene, with its camera if it has one
// (gltf_loader.h); otherwise a built-in scene's name (builtin.h). Extensions match
// case-insensitively. scene.name is the file's stem or the built-in name. A scene
// without a camera gets one from frameCamera.
// Throws InputError for load errors, "unknown scene 'x' (see --list-scenes)" for an
// unknown name, "FILE: unsupported scene file type ..." for other file names.
Scene loadScene(const std::string& arg, std::vector<std::string>& warnings);

// Unless scene.cameraSet: a pinhole camera looking along +z, up +y, at the centre of
// the bounding box of all triangles and spheres, from the -z side, just far enough
// for the box's bounding sphere to fit the field of view (in the narrower of the two
// image directions). Sets cameraSet. A scene without geometry keeps its camera.
void frameCamera(Scene& scene);

}  // namespace rt
