#include "scene/mesh_file.h"

#include "scene/gltf_loader.h"

namespace rt {

void loadMeshFile(const std::string& path, Scene& scene, std::vector<std::string>& warnings,
                  const ObjOptions& options) {
    if (isGltfPath(path)) loadGltf(path, scene, warnings, options);
    else loadObj(path, scene, warnings, options);
}

}  // namespace rt
