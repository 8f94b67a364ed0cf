// The display both radiosity methods share, and classic radiosity: form factors, then
// a linear solver (Goral et al. 1984; Cohen & Wallace 1993).
#include "integrator/radiosity.h"

#include <algorithm>
#include <cstdio>

#include "integrator/radiosity_solve.h"
#include "platform/timer.h"
#include "scene/input_error.h"

namespace rt {

namespace {

constexpr double kTolerance = 1e-6;  // relative residual (power-weighted)
constexpr int kMaxSweeps = 10000;    // shooting: this many times the patch count in shots

float defaultPatchSize(const Scene& scene) {
    Vec3 lo(kInfinity), hi(-kInfinity);
    for (const Triangle& t : scene.triangles)
        for (uint32_t v : t.v) {
            lo = glm::min(lo, scene.positions[v]);
            hi = glm::max(hi, scene.positions[v]);
        }
    for (const Sphere& s : scene.spheres) {
        lo = glm::min(lo, s.center - Vec3(s.radius));
        hi = glm::max(hi, s.center + Vec3(s.radius));
    }
    const float diagonal = scene.primitiveCount() ? glm::length(hi - lo) : 0.0f;
    return diagonal > 0.0f ? diagonal / 16.0f : 1.0f;
}

float patchSizeFor(const Scene& scene, const IntegratorSettings& settings) {
    if (!(settings.patchSize >= 0.0f) || !std::isfinite(settings.patchSize))
        throw InputError("radiosity: the patch size must be positive (or 0 for the default)");
    return settings.patchSize > 0.0f ? settings.patchSize : defaultPatchSize(scene);
}

int checkedRays(int rays) {
    if (rays < 1 || rays > kMaxRaysPerPatch)
        throw InputError("radiosity: form-factor rays must be between 1 and " + std::to_string(kMaxRaysPerPatch));
    return rays;
}

RadiosityMesh timedMesh(const Scene& scene, const IntegratorSettings& settings, double& seconds) {
    const platform::Timer timer;
    RadiosityMesh mesh(scene, patchSizeFor(scene, settings), kMaxRadiosityPatches);
    seconds = timer.seconds();
    return mesh;
}

const char* solverName(RadiositySolver solver) {
    switch (solver) {
    case RadiositySolver::Jacobi: return "jacobi";
    case RadiositySolver::GaussSeidel: return "gauss-seidel";
    case RadiositySolver::Shooting: return "shooting";
    }
    return "";
}

class ClassicRadiosity final : public RadiosityIntegrator {
public:
    ClassicRadiosity(const SceneView& view, const IntegratorSettings& settings)
        : RadiosityIntegrator(view, settings, "radiosity") {
        const double bound = formFactorBytesBound(mesh_, settings.formFactors, raysPerPatch_,
                                                  settings.solver == RadiositySolver::Shooting);
        if (bound > kMaxFormFactorBytes) {
            char mib[64];
            std::snprintf(mib, sizeof mib, "%.0f MiB", bound / (1 << 20));
            throw InputError("radiosity: " + std::to_string(mesh_.size()) + " patches may need up to " + mib +
                             " of form factors, more than the limit of " +
                             std::to_string(long(kMaxFormFactorBytes / (1 << 20))) +
                             " MiB; use a larger patch size or fewer form-factor rays");
        }
        stats_.formFactors = settings.formFactors == FormFactorMethod::Hemicube ? "hemicube" : "montecarlo";
        stats_.solver = solverName(settings.solver);
        stats_.samplesPerPatch = formFactorSamples(settings.formFactors, raysPerPatch_);

        platform::Timer timer;
        const std::vector<Spectrum> D = directRadiosity(view, mesh_, raysPerPatch_, stats_.rays);
        stats_.directSeconds = timer.seconds();
        timer.reset();
        const FormFactors F = computeFormFactors(view, mesh_, settings.formFactors, raysPerPatch_, stats_.rays);
        stats_.formFactorSeconds = timer.seconds();
        stats_.formFactorEntries = F.entries();
        stats_.formFactorBytes = F.bytes();

        timer.reset();
        SolveResult solution = solveRadiosity(F, mesh_, D, settings.solver, kTolerance, kMaxSweeps);
        stats_.solveSeconds = timer.seconds();
        stats_.iterations = solution.iterations;
        stats_.residual = solution.residual;
        stats_.converged = solution.converged;
        setReflected(std::move(solution.B));
    }
};

}  // namespace

RadiosityIntegrator::RadiosityIntegrator(const SceneView& view, const IntegratorSettings& settings, const char* method)
    : view_(view), settings_(settings), raysPerPatch_(checkedRays(settings.formFactorRays)),
      mesh_(timedMesh(view.scene, settings, stats_.meshSeconds)) {
    stats_.method = method;
    stats_.patches = mesh_.size();
    stats_.patchSize = mesh_.patchSize();
    stats_.warnings = mesh_.warnings();
}

void RadiosityIntegrator::setReflected(std::vector<Spectrum> R) {
    reflected_ = std::move(R);
    B_.resize(reflected_.size());
    for (size_t i = 0; i < B_.size(); ++i) B_[i] = mesh_[i].emitted + reflected_[i];
    if (settings_.interpolate) corners_ = mesh_.cornerAverages(reflected_);
}

Spectrum RadiosityIntegrator::Li(const Ray& ray, Sampler&, PathCounters& counters) const {
    const Scene& scene = view_.scene;
    Hit hit;
    ++counters.rays;
    if (!view_.accel.intersect(ray, hit)) return scene.escapedRadiance(ray.dir);
    const SurfacePoint sp = surfaceAt(scene, ray, hit);
    Spectrum L = emittedRadiance(scene.materials[sp.material], sp.ng, -ray.dir);
    if (glm::dot(ray.dir, sp.ng) >= 0.0f) return L;  // back side: reflects nothing
    const PatchPoint pp = mesh_.locate(sp, hit);
    if (!settings_.interpolate) return L + reflected_[pp.patch] * kInvPi;
    Spectrum b(0.0f);
    for (int k = 0; k < 4; ++k) b += pp.weight[k] * corners_[4 * size_t(pp.patch) + k];
    return L + glm::max(b, Spectrum(0.0f)) * kInvPi;
}

const RadiosityIntegrator* asRadiosity(const Integrator& integrator) {
    return dynamic_cast<const RadiosityIntegrator*>(&integrator);
}

const RadiosityStats* radiosityStats(const Integrator& integrator) {
    const RadiosityIntegrator* r = asRadiosity(integrator);
    return r ? &r->stats() : nullptr;
}

std::string radiositySummary(const RadiosityStats& s) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s: %zu patches (size %g), %.2f s meshing, %.2f s first bounce; form factors %s, %d "
                  "samples/patch, %zu entries (%.1f MiB), %.2f s; solver %s, %d %s, residual %.2e%s, %.2f s; %llu rays",
                  s.method.c_str(), s.patches, double(s.patchSize), s.meshSeconds, s.directSeconds,
                  s.formFactors.c_str(),
                  s.samplesPerPatch, s.formFactorEntries, double(s.formFactorBytes) / (1 << 20),
                  s.formFactorSeconds, s.solver.c_str(), s.iterations, s.solver == "shooting" ? "shots" : "sweeps",
                  s.residual, s.converged ? "" : " (not converged)", s.solveSeconds,
                  static_cast<unsigned long long>(s.rays));
    return line;
}

std::unique_ptr<Integrator> makeRadiosityIntegrator(const SceneView& view, const IntegratorSettings& settings) {
    return std::make_unique<ClassicRadiosity>(view, settings);
}

}  // namespace rt
