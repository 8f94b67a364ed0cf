// A synthetic mesh for ray benchmarks that must run anywhere (no mesh file needed).
#pragma once
#include <cstdint>

#include "scene/scene.h"

namespace rt::perf {

// `count` small grey triangles (edges about 0.02) scattered uniformly in the unit cube
// from a fixed seed: the same scene on every machine. No camera; frameCamera() it.
Scene triangleSoup(int count, uint64_t seed);

}  // namespace rt::perf
