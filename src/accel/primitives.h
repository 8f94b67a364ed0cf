// The scene's primitives as the accelerators see them: the ones with a surface,
// each with its box and centroid for the builder (bvh_build.h) and its scene id.
#pragma once
#include <cstdint>
#include <vector>

#include "accel/aabb.h"
#include "scene/scene.h"

namespace rt {

struct AccelPrimitives {
    std::vector<uint32_t> ids;  // scene primitive id (accel.h: triangles, then spheres)
    std::vector<Aabb> bounds;
    std::vector<Vec3> centroids;

    size_t size() const { return ids.size(); }
};

// Zero-area triangles and spheres of radius <= 0 are left out: a zero-area triangle
// (Scene::addTriangle rejects them, a hand-filled Scene may not) could still be hit
// through rounding in the shear, with no normal to shade with. Sphere boxes are
// rounded outward.
AccelPrimitives collectPrimitives(const Scene& scene);

}  // namespace rt
