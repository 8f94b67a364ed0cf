// The mesh file of a .scene `mesh` or `instance` line, read by its extension.
#pragma once
#include <string>
#include <vector>

#include "scene/obj_loader.h"

namespace rt {

// A .gltf or .glb file through scene/gltf_loader.h (its camera is not used: the scene
// file's is), anything else as OBJ (scene/obj_loader.h).
void loadMeshFile(const std::string& path, Scene& scene, std::vector<std::string>& warnings,
                  const ObjOptions& options = {});

}  // namespace rt
