// The end-of-render report: one line for people, the same facts as JSON for tools.
#pragma once
#include <string>

#include "accel/accel.h"
#include "render/renderer.h"

namespace rt {

struct RunFacts {
    std::string scene;
    std::string integrator;
    RenderStats render;
    AccelStats accel;
    size_t triangles = 0, spheres = 0, lights = 0, degenerateSkipped = 0;
    std::string simd;
    std::string threadBackend;
    uint64_t seed = 0;
};

std::string summaryLine(const RunFacts& f);
std::string summaryJson(const RunFacts& f);

}  // namespace rt
