// The binary BVH (AccelLayout::binary): bvh_build.h's tree traversed as it is, one
// box at a time. The reference the wide layouts are measured against.
#pragma once
#include <memory>

#include "accel/accel.h"

namespace rt {

std::unique_ptr<Accel> buildBinaryBvh(const Scene& scene);

}  // namespace rt
