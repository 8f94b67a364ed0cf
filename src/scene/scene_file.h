// The `.scene` text format: one statement per line, for people to type. The grammar
// is documented in scenes/README.md.
#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rt {

// Appends the scene file's materials, geometry (meshes relative to the file's folder)
// and lights to scene; sets camera (and cameraSet) and film size when given.
// Throws InputError "FILE:LINE: problem" on the first bad statement (or the mesh's
// own "MESH:LINE: problem"), "FILE: problem" for unreadable, binary or empty files and
// files without geometry; scene may then hold part of the file. Warnings: degenerate
// triangles and quads, and the mesh loader's.
void loadSceneFile(const std::string& path, Scene& scene, std::vector<std::string>& warnings);

}  // namespace rt
