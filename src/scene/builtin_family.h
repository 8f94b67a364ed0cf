// Internal to the built-in scenes: what each family file (builtin_<family>.cpp) gives the
// registry in builtin.cpp, and the mesh helpers the families share.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "scene/builtin.h"
#include "scene/scene.h"

namespace rt::builtin {

// A family lists its scenes and builds one of them into a fresh Scene; make returns
// false for a name the family does not own.
struct Family {
    const std::vector<BuiltinSceneInfo>& (*scenes)();
    bool (*make)(const std::string& name, Scene& scene);
};

extern const Family kCornellFamily;       // builtin_cornell.cpp
extern const Family kSmallCornellFamily;  // builtin_small_cornell.cpp
extern const Family kManyLightsFamily;    // builtin_many_lights.cpp

// Appends the points to scene.positions; returns the index of the first.
inline uint32_t addPoints(Scene& scene, const Vec3* points, size_t count) {
    const auto first = static_cast<uint32_t>(scene.positions.size());
    scene.positions.insert(scene.positions.end(), points, points + count);
    return first;
}

// Triangle of position indices; its front (normal) is normalize(cross(b - a, c - a)).
inline void addTriangle(Scene& scene, uint32_t a, uint32_t b, uint32_t c, uint32_t material) {
    Triangle tri;
    tri.v = {a, b, c};
    tri.material = material;
    scene.addTriangle(tri);  // built-in data is never degenerate; the tests check degenerateSkipped
}

// Planar quad with corners in order around its edge, as (v0, v1, v2) and (v0, v2, v3):
// both halves keep the quad's winding.
inline void addQuad(Scene& scene, const std::array<Vec3, 4>& corners, uint32_t material) {
    const uint32_t v = addPoints(scene, corners.data(), corners.size());
    addTriangle(scene, v, v + 1, v + 2, material);
    addTriangle(scene, v, v + 2, v + 3, material);
}

}  // namespace rt::builtin
