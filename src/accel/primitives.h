// The scene's primitives as the accelerators see them: the ones with a surface, each
// as the builder's ref (accel/prim_ref.h) with its box, centroid and scene id.
#pragma once
#include <cstdint>
#include <vector>

#include "accel/aabb.h"
#include "accel/prim_ref.h"
#include "scene/scene.h"

namespace rt {

// Ids are scene primitive ids (accel.h: triangles, then spheres), rising; so a tree's
// primOrder names scene primitives. Zero-area triangles and spheres of radius <= 0
// are left out: a zero-area triangle (Scene::addTriangle rejects them, a hand-filled
// Scene may not) could still be hit through rounding in the shear, with no normal to
// shade with.
std::vector<PrimRef> collectPrimitives(const Scene& scene);

// The box collectPrimitives gives scene primitive `id`: a triangle's corners', a
// sphere's rounded outward. The collapse to wide nodes asks again rather than keep
// a box per primitive alive through the build.
Aabb primitiveBounds(const Scene& scene, uint32_t id);

}  // namespace rt
