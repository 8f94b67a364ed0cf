// What every method sees of the scene (intersect, occluded, BSDF, light sample),
// and the interface every method implements: radiance along one camera ray.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "core/sampler.h"
#include "light/light_set.h"
#include "scene/scene.h"

namespace rt {

struct SceneView {
    const Scene& scene;
    const Accel& accel;
    const LightSet& lights;
};

// Counters one worker keeps for the summary; summed after the render (integers, so
// the totals do not depend on the thread count).
struct PathCounters {
    uint64_t rays = 0;         // closest-hit and shadow rays traced
    uint64_t lengthCapped = 0; // paths stopped by the safety cap on length
};

enum class MisHeuristic { Balance, Power };

struct IntegratorSettings {
    int maxDepth = 0;  // path segments from the camera, 0 = no limit (roulette ends paths)
    MisHeuristic mis = MisHeuristic::Balance;
};

class Integrator {
public:
    virtual ~Integrator() = default;
    // Radiance arriving at the camera along ray (unit direction). sampler is this
    // sample's own stream.
    virtual Spectrum Li(const Ray& ray, Sampler& sampler, PathCounters& counters) const = 0;
};

struct IntegratorInfo {
    const char* name;
    const char* description;
};
const std::vector<IntegratorInfo>& integrators();

// nullptr when name is not a known method.
std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const SceneView& view,
                                           const IntegratorSettings& settings);

}  // namespace rt
