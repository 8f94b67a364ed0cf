// The two-level accel of a scene with instances (scene/instance.h): the scene's own
// triangles and spheres in one BVH of the chosen layout, each prototype's triangles in
// one more (built once, however many instances place it), and on top a binary BVH over
// the instances' world boxes. A ray reaching an instance is moved into its object
// space, direction not normalised, so t stays the world ray's parameter; the hit says
// which instance (Hit::instance). Packets go down the top level lane by lane and into
// each instance as one packet, with the same answers as single rays.
#pragma once
#include <memory>

#include "accel/accel.h"

namespace rt {

// scene.instances must not be empty.
std::unique_ptr<Accel> buildInstanceAccel(const Scene& scene, AccelLayout layout);

}  // namespace rt
