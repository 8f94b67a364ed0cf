// Stochastic radiosity without form factors: incremental stochastic Jacobi iteration
// (Neumann et al. 1994; Bekaert, "Hierarchical and stochastic algorithms for radiosity",
// 1999). Each sweep shoots the unshot power of every patch at once with rays:
// a ray leaves patch j with probability proportional to j's unshot power (systematic
// sampling over all patches), from a uniform point in a cosine-distributed direction,
// so it reaches patch i with probability F_ji; it carries an equal share of the power,
// and i keeps rho_i of it as new unshot radiosity. Rays carry the same power in every
// sweep (their number follows the unshot power), so the later sweeps are cheap.
// The estimate is unbiased given the previous sweep; its noise is the method's error
// besides the meshing.
#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "integrator/radiosity.h"
#include "integrator/radiosity_solve.h"
#include "platform/threads.h"
#include "platform/timer.h"

namespace rt {

namespace {

constexpr double kTolerance = 1e-4;  // unshot power left, relative to the power put in
constexpr int kMaxSweeps = 10000;
// Rays of a sweep are cut into this many fixed chunks, summed in order: the result does
// not depend on the thread count.
constexpr int kChunks = 32;
// Random numbers of ray k of a sweep (k = ~0: the sweep's systematic-sampling offset).
Rng sweepRng(int sweep, uint64_t k) { return Rng(kRadiositySeed + 1, uint64_t(sweep), k); }

class StochasticRadiosity final : public RadiosityIntegrator {
public:
    StochasticRadiosity(const SceneView& view, const IntegratorSettings& settings)
        : RadiosityIntegrator(view, settings, "radiosity-stochastic") {
        stats_.formFactors = "none";
        stats_.solver = "stochastic-jacobi";
        stats_.samplesPerPatch = raysPerPatch_;

        platform::Timer timer;
        const std::vector<Spectrum> D = directRadiosity(view, mesh_, raysPerPatch_, stats_.rays);
        stats_.directSeconds = timer.seconds();
        timer.reset();
        setReflected(shoot(D, double(raysPerPatch_) * double(mesh_.size())));
        stats_.solveSeconds = timer.seconds();
    }

private:
    // The reflected radiosity R = D + rho F R, shooting D first.
    std::vector<Spectrum> shoot(const std::vector<Spectrum>& D, double firstSweepRays) {
        const size_t n = mesh_.size();
        std::vector<DVec3> R(D.begin(), D.end()), unshot(D.begin(), D.end());
        std::vector<double> cdf(n + 1, 0.0);
        std::vector<std::vector<Spectrum>> received(kChunks, std::vector<Spectrum>(n));
        double powerIn = 0.0;
        for (size_t i = 0; i < n; ++i) powerIn += patchPower(mesh_[i], unshot[i]);
        const double raysPerPower = powerIn > 0.0 ? firstSweepRays / powerIn : 0.0;

        for (stats_.iterations = 0; stats_.iterations < kMaxSweeps; ++stats_.iterations) {
            for (size_t i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + patchPower(mesh_[i], unshot[i]);
            const double unshotPower = cdf[n];
            stats_.residual = powerIn > 0.0 ? unshotPower / powerIn : 0.0;
            stats_.converged = stats_.residual <= kTolerance;
            const double wanted = std::ceil(unshotPower * raysPerPower);
            if (stats_.converged || !(wanted >= 1.0)) break;
            const uint64_t rays = static_cast<uint64_t>(wanted);
            const double offset = sweepRng(stats_.iterations, ~uint64_t(0)).next1D();

            platform::parallelFor(kChunks, [&](int chunk, int) {
                std::vector<Spectrum>& mine = received[chunk];
                std::fill(mine.begin(), mine.end(), Spectrum(0.0f));
                const uint64_t begin = rays * chunk / kChunks, end = rays * (chunk + 1) / kChunks;
                for (uint64_t k = begin; k < end; ++k) {
                    // Systematic sampling: the k-th of rays equally spaced points over the cdf.
                    const double x = (double(k) + offset) / double(rays) * unshotPower;
                    const size_t j = std::min<size_t>(n - 1, size_t(std::upper_bound(cdf.begin() + 1, cdf.end(), x) -
                                                                    (cdf.begin() + 1)));
                    Rng rng = sweepRng(stats_.iterations, k);
                    const Vec2 uPoint(rng.next1D(), rng.next1D());
                    const Vec2 uDir(rng.next1D(), rng.next1D());
                    const uint32_t i = shootPatchRay(view_, mesh_, uint32_t(j), uPoint, uDir);
                    if (i >= kRayAbsorbed || isBlack(mesh_[i].rho)) continue;
                    // Power of this ray: j's unshot colour scaled to an equal share of the total.
                    const DVec3 carried = unshot[j] * (3.0 / (unshot[j].x + unshot[j].y + unshot[j].z)) *
                                          (unshotPower / double(rays));
                    mine[i] += mesh_[i].rho * Spectrum(carried / double(mesh_[i].area));
                }
            });
            stats_.rays += rays;

            for (size_t i = 0; i < n; ++i) {
                DVec3 sum(0.0);
                for (const std::vector<Spectrum>& chunk : received) sum += DVec3(chunk[i]);
                unshot[i] = sum;
                R[i] += sum;
            }
        }
        return std::vector<Spectrum>(R.begin(), R.end());
    }
};

}  // namespace

std::unique_ptr<Integrator> makeStochasticRadiosityIntegrator(const SceneView& view,
                                                              const IntegratorSettings& settings) {
    return std::make_unique<StochasticRadiosity>(view, settings);
}

}  // namespace rt
