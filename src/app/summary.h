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
    std::string sampler;  // samplerName() of the render's sampler
};

std::string summaryLine(const RunFacts& f);
// s as a JSON string literal: quoted, with quotes, backslashes and control characters escaped.
std::string jsonString(const std::string& s);
std::string summaryJson(const RunFacts& f);

}  // namespace rt
