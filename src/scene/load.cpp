#include "scene/load.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/trig.h"
#include "scene/builtin.h"
#include "scene/gltf_loader.h"
#include "scene/input_error.h"
#include "scene/obj_loader.h"
#include "scene/recenter.h"
#include "scene/scene_file.h"

namespace rt {

namespace {

std::string lowerExtension(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

Scene loadScene(const std::string& arg, std::vector<std::string>& warnings) {
    const std::filesystem::path path(arg);
    const std::string ext = lowerExtension(path);
    Scene scene;
    if (ext == ".scene") {
        loadSceneFile(arg, scene, warnings);
        scene.name = path.stem().string();
    } else if (ext == ".obj") {
        loadObj(arg, scene, warnings);
        scene.name = path.stem().string();
    } else if (isGltfPath(arg)) {
        if (const std::optional<Camera> camera = loadGltf(arg, scene, warnings)) {
            scene.camera = *camera;
            scene.cameraSet = true;
        }
        scene.name = path.stem().string();
    } else if (makeBuiltinScene(arg, scene)) {
        scene.name = arg;
    } else if (std::filesystem::is_directory(path)) {
        throw InputError(arg, 0, "is a directory, not a scene file");
    } else if (!ext.empty() || arg.find('/') != std::string::npos) {
        throw InputError(arg, 0, "unsupported scene file type (give a .scene, .obj, .gltf or .glb file, or a built-in scene name)");
    } else {
        throw InputError("unknown scene '" + arg + "' (see --list-scenes)");
    }
    frameCamera(scene);
    return scene;
}

void frameCamera(Scene& scene) {
    if (scene.cameraSet) return;
    Vec3 lo, hi;
    if (!geometryBounds(scene, lo, hi)) return;
    Camera& c = scene.camera;
    const Vec3 centre = 0.5f * (lo + hi);
    const float radius = 0.5f * glm::length(hi - lo);
    const float tanHalfY = tanUpToHalfPi(0.5f * c.vfovDegrees * kPi / 180.0f);
    const float tanHalfX = tanHalfY * float(c.width) / float(c.height);
    // The sphere fits a cone of half-angle a from distance radius / sin(a), and for
    // t = tan a that is radius sqrt(1 + t^2) / t: no libm, the same eye everywhere.
    const float t = minOf(tanHalfX, tanHalfY);
    const float distance = (radius > 0.0f ? radius : 1.0f) * std::sqrt(1.0f + t * t) / t;
    c.eye = centre - Vec3(0.0f, 0.0f, distance);
    c.forward = Vec3(0.0f, 0.0f, 1.0f);
    c.up = Vec3(0.0f, 1.0f, 0.0f);
    c.lensRadius = 0.0f;
    c.focusDistance = distance;
    scene.cameraSet = true;
}

}  // namespace rt
