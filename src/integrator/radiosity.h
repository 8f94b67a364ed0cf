// Radiosity as an honest baseline (lecture sec. 3): diffuse interreflection on a
// meshed scene, each patch of constant radiosity B, displayed through the camera as
// radiance B / pi. What it leaves out: every directional effect (glossy, mirror and
// glass are treated as their diffuse part), variation of light within a patch (so the
// result depends on the meshing), and back sides (patches are one-sided).
//   radiosity             - form factors by ray casting or hemicube, then a linear solver
//   radiosity-stochastic  - no form factors: stochastic Jacobi shooting of power by rays
// Both mesh and solve in the constructor (makeIntegrator); the solve is deterministic
// and independent of the thread count. Point, directional and background light enter
// as first-bounce radiosity of the patches they light.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "integrator/integrator.h"
#include "integrator/radiosity_mesh.h"

namespace rt {

// Limits checked before anything large is allocated (InputError above them).
constexpr size_t kMaxRadiosityPatches = size_t(1) << 20;
constexpr int kMaxRaysPerPatch = 1 << 20;  // formFactorRays
constexpr double kMaxFormFactorBytes = 2.0 * (1ull << 30);

// What the constructor did, for the command line's summary.
struct RadiosityStats {
    std::string method;       // "radiosity" or "radiosity-stochastic"
    std::string formFactors;  // "montecarlo", "hemicube", or "none" (stochastic)
    std::string solver;       // "jacobi", "gauss-seidel", "shooting", or "stochastic-jacobi"
    size_t patches = 0;
    float patchSize = 0.0f;
    int samplesPerPatch = 0;       // rays (or hemicube pixels) per form-factor row; stochastic: first sweep
    size_t formFactorEntries = 0;  // non-zero form factors stored
    size_t formFactorBytes = 0;
    uint64_t rays = 0;             // rays cast before rendering
    double meshSeconds = 0.0;
    double directSeconds = 0.0;      // the first bounce D from every light (both methods)
    double formFactorSeconds = 0.0;  // classic only
    double solveSeconds = 0.0;       // the linear solver, or the stochastic sweeps
    int iterations = 0;     // sweeps (jacobi, gauss-seidel, stochastic) or shots (shooting)
    double residual = 0.0;  // classic: relative residual of the system; stochastic: unshot power left / power in
    bool converged = false; // residual reached the tolerance within the iteration limit
    std::vector<std::string> warnings;  // approximations made, one line each
};

// One line for people: patches, times, iterations, residual.
std::string radiositySummary(const RadiosityStats& stats);

// What both methods share: the mesh, and the display of a solution through the camera.
class RadiosityIntegrator : public Integrator {
public:
    // The patch hit by the ray shows its reflected radiance (B - Be) / pi, constant or
    // interpolated between nodal averages (settings.interpolate), plus the surface's
    // exact emission Le (two-sided emitters included).
    Spectrum Li(const Ray& ray, Sampler& sampler, PathCounters& counters) const override;

    const RadiosityStats& stats() const { return stats_; }
    const RadiosityMesh& mesh() const { return mesh_; }
    const std::vector<Spectrum>& radiosity() const { return B_; }  // B per patch

protected:
    // Meshes the scene (settings.patchSize, or 1/16 of the bounding-box diagonal).
    // Throws InputError for a negative patch size or formFactorRays outside 1..kMaxRaysPerPatch.
    RadiosityIntegrator(const SceneView& view, const IntegratorSettings& settings, const char* method);
    // Keeps the solution, given as reflected radiosity R = B - Be per patch, for display.
    void setReflected(std::vector<Spectrum> R);

    const SceneView view_;
    const IntegratorSettings settings_;
    const int raysPerPatch_;  // settings.formFactorRays, checked
    RadiosityStats stats_;
    const RadiosityMesh mesh_;

private:
    std::vector<Spectrum> B_;
    std::vector<Spectrum> reflected_;  // R = B - Be per patch
    std::vector<Spectrum> corners_;    // nodal averages of reflected_, 4 per patch (interpolate)
};

// nullptr unless integrator is one of the two radiosity methods.
const RadiosityIntegrator* asRadiosity(const Integrator& integrator);
const RadiosityStats* radiosityStats(const Integrator& integrator);

// Both throw InputError when the mesh or its form factors exceed the limits above.
std::unique_ptr<Integrator> makeRadiosityIntegrator(const SceneView& view, const IntegratorSettings& settings);
std::unique_ptr<Integrator> makeStochasticRadiosityIntegrator(const SceneView& view,
                                                              const IntegratorSettings& settings);

}  // namespace rt
