// The wide BVH (AccelLayout::wideFloat, wideQuantized): the binned-SAH binary tree
// of bvh_build.h collapsed into nodes of kWideWidth children (wide_node.h), traced
// one ray at a time with SIMD box and triangle tests, or in packets.
#pragma once
#include <memory>

#include "accel/accel.h"
#include "accel/wide_build.h"

namespace rt {

enum class WideNodeKind { floatBoxes, quantizedBoxes };

std::unique_ptr<Accel> buildWideBvh(const Scene& scene, WideNodeKind kind, const WideBvhConfig& config = {});

}  // namespace rt
