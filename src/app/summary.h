// The end-of-render report: one line for people, the same facts as JSON for tools.
#pragma once
#include <string>

#include <vector>

#include "accel/accel.h"
#include "app/film_plan.h"
#include "render/renderer.h"
#include "scene/features.h"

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
    int edgeSamples = 1;  // RenderSettings::edgeSamples
    uint64_t filmChecksum = 0;  // perf::filmChecksum of the image (render --bench reports the same)
    FilmPlan filmPlan;          // whole or streamed, and why
    Features features;
    std::string kernel;             // Integrator::kernel(); empty for methods with one kernel
    std::vector<Omission> omitted;  // what the scene's storage and the kernel leave out
    SceneBytes sceneBytes;
    size_t lightTableBytes = 0, filmBytes = 0, peakResidentBytes = 0;
    // Wall seconds of the start-up, phase by phase: reading the scene (parse, checks,
    // textures), the BVH, the light set; total: from the command line to the first pass.
    struct Startup {
        double load = 0.0, accel = 0.0, lights = 0.0, total = 0.0;
    } startup;
};

// render --explain: the scene's features, what is left out and why, and the kernel.
std::string explainText(const Features& features, const std::string& integrator, const std::string& kernel,
                        const std::vector<Omission>& omitted);

std::string summaryLine(const RunFacts& f);
// "N spp", and what the pixels of a pass cut short hold: "1 spp (3 in part of the image: stopped early)".
std::string sppText(const RenderStats& r);
// s as a JSON string literal: quoted, with quotes, backslashes and control characters escaped.
std::string jsonString(const std::string& s);
std::string summaryJson(const RunFacts& f);

}  // namespace rt
