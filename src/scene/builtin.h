// Scenes built into the program, chosen by name on the command line.
#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rt {

struct BuiltinSceneInfo {
    const char* name;
    const char* description;
};

// Every built-in scene, the default (`cornell`) first; for `render --list-scenes`.
const std::vector<BuiltinSceneInfo>& builtinScenes();

// Replaces out with the named scene, complete with camera (cameraSet = true).
// Returns false, leaving out untouched, if no built-in scene has that name.
bool makeBuiltinScene(const std::string& name, Scene& out);

}  // namespace rt
