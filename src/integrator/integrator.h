// What every method sees of the scene (intersect, occluded, BSDF, light sample),
// and the interface every method implements: radiance along one camera ray.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "core/fingerprint.h"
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
    // When set (render --bounces K), every contribution of the current sample is
    // also added to bounceRadiance[min(bounces, bounceSlots - 1)], so the slots sum
    // to the sample's radiance. Only the path tracers fill it.
    Spectrum* bounceRadiance = nullptr;
    int bounceSlots = 0;
};

enum class MisHeuristic { Balance, Power };

// Russian roulette's survival probability q at a vertex (lecture sec. 5):
//   Reflectance - q = rho, the surface's reflectance (the lecture's method);
//   Throughput  - q = max channel of the path throughput so far, capped at 1;
//   Sampled     - for BSDFs whose reflectance is unknown: sample wi first, then
//                 q = min(1, fr cos / p), which equals the first for ideal sampling.
enum class RouletteMode { Reflectance, Throughput, Sampled };

// Radiosity: the linear system's solver, and how its form factors are computed.
enum class RadiositySolver { Jacobi, GaussSeidel, Shooting };
enum class FormFactorMethod { MonteCarlo, Hemicube };

struct IntegratorSettings {
    int maxDepth = 0;  // path segments from the camera, 0 = no limit (roulette ends paths)
    // Segments before roulette may end a path. 3 (roulette from the third hit on, as
    // pbrt-v4 starts it) reached a given error soonest (bench/README.md, "Defaults");
    // 0 is the lecture's roulette from the first hit.
    int minDepth = 3;
    MisHeuristic mis = MisHeuristic::Balance;
    RouletteMode roulette = RouletteMode::Reflectance;
    bool shadows = false;  // local: shadow rays to its point lights (render --shadows)
    int lightSamples = 1;  // distributed: light samples per hit, >= 1 (render --light-samples)
    // radiosity, radiosity-stochastic (see integrator/radiosity.h)
    float patchSize = 0.0f;  // longest patch edge in scene units; 0 = 1/16 of the bounding-box diagonal
    RadiositySolver solver = RadiositySolver::GaussSeidel;
    FormFactorMethod formFactors = FormFactorMethod::MonteCarlo;
    int formFactorRays = 256;  // per patch (hemicube: about this many pixels; stochastic: in the first sweep)
    bool interpolate = false;  // display vertex radiosity interpolated over each patch, not its constant
    // pt-mis, pt-nee, pt-bsdf: run the generic kernel, not the one specialised to the
    // scene (render --kernel generic). The image is the same; not in the fingerprint.
    bool forceGeneric = false;
};

// A camera ray's closest hit, traced ahead by the caller (the renderer traces the
// camera rays of a pixel block as one packet, and counts them).
struct TracedHit {
    bool found = false;  // false: the ray leaves the scene
    Hit hit;
    // The caller estimates the emission this camera ray sees (where it hits, or where it
    // leaves the scene) by other rays (render/edge_samples.h): the path leaves it out.
    bool emissionElsewhere = false;
};

class Integrator {
public:
    virtual ~Integrator() = default;
    // Radiance arriving at the camera along ray (unit direction). sampler is this
    // sample's own stream.
    virtual Spectrum Li(const Ray& ray, Sampler& sampler, PathCounters& counters) const = 0;
    // The kernel that runs (integrator/kernel.h's kernelName); empty for methods that
    // have one kernel only.
    virtual std::string kernel() const { return {}; }
    // Li(ray) when ray's closest hit is already known: `first`, what
    // accel.intersect(ray) returns. Must equal Li(ray, ...) bit for bit. The default
    // traces ray again; methods that start from `first` say so in usesTracedHits().
    virtual Spectrum LiTraced(const Ray& ray, const TracedHit& first, Sampler& sampler, PathCounters& counters) const {
        (void)first;
        return Li(ray, sampler, counters);
    }
    // Whether LiTraced starts from `first`: only then does the renderer trace camera
    // rays ahead in packets.
    virtual bool usesTracedHits() const { return false; }
    // Whether LiTraced honours TracedHit::emissionElsewhere (whether or not the renderer
    // traces camera rays ahead): only then may it take edge samples.
    virtual bool takesEdgeSamples() const { return false; }
};

// A method that traces a path from the camera ray and can start from its traced
// hit: Li and LiTraced are both trace(), with the hit or without.
class CameraPathIntegrator : public Integrator {
public:
    Spectrum Li(const Ray& ray, Sampler& sampler, PathCounters& counters) const final {
        return trace(ray, nullptr, sampler, counters);
    }
    Spectrum LiTraced(const Ray& ray, const TracedHit& first, Sampler& sampler, PathCounters& counters) const final {
        return trace(ray, &first, sampler, counters);
    }
    bool usesTracedHits() const override { return true; }
    bool takesEdgeSamples() const final { return true; }

protected:
    // The path from cameraRay; its first hit is `first` when given (see segmentHit).
    virtual Spectrum trace(const Ray& cameraRay, const TracedHit* first, Sampler& sampler,
                           PathCounters& counters) const = 0;
};

// The closest hit of a path's segment `segments` (1: the camera ray): `first` for the
// camera ray when given, else traced (and counted).
inline bool segmentHit(const Accel& accel, const Ray& ray, int segments, const TracedHit* first, Hit& hit,
                       PathCounters& counters) {
    if (segments == 1 && first != nullptr) {
        if (first->found) hit = first->hit;
        return first->found;
    }
    ++counters.rays;
    return accel.intersect(ray, hit);
}

// Whether the emission found at the end of a path's segment `segments` counts: always,
// but for the camera ray's when `first` says the caller estimates it (TracedHit).
inline bool countsEmission(int segments, const TracedHit* first) {
    return segments > 1 || first == nullptr || !first->emissionElsewhere;
}

// Every setting above but forceGeneric enters the fingerprint of checkpoints and shard films.
void addToFingerprint(Fingerprint& fp, const IntegratorSettings& settings);

struct IntegratorInfo {
    const char* name;
    const char* description;
    bool splitsBounces = false;  // fills PathCounters::bounceRadiance (render --bounces)
    bool samplesLights = true;   // aims rays at lights; else light counts only when hit (render --explain)
};

// The IntegratorInfo of a method, or nullptr when name is not a known method.
const IntegratorInfo* findIntegrator(const std::string& name);
const std::vector<IntegratorInfo>& integrators();

// nullptr when name is not a known method.
std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const SceneView& view,
                                           const IntegratorSettings& settings);

}  // namespace rt
