#include "integrator/radiosity_solve.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/frame.h"
#include "core/rng.h"
#include "core/spawn.h"
#include "core/warp.h"
#include "integrator/direct_light.h"
#include "integrator/mis.h"
#include "platform/threads.h"

namespace rt {

namespace {

constexpr size_t kRowsPerTask = 64;

// Random-number streams of one patch.
enum Stream : uint64_t { FormFactorStream, DirectStream };

// Jittered coordinate of stratum index in [0, m), kept below 1.
float stratum(uint32_t index, uint32_t m, float jitter) {
    return std::fmin((float(index) + jitter) / float(m), 0x1.fffffep-1f);
}

// m x m strata for the points on a patch and as many for the directions from them,
// paired by a random permutation, each sample jittered within its strata.
class PatchStrata {
public:
    PatchStrata(Rng& rng, uint32_t m) : m_(m), pointStratum_(m * m) {
        std::iota(pointStratum_.begin(), pointStratum_.end(), 0u);
        for (uint32_t k = m * m - 1; k > 0; --k) std::swap(pointStratum_[k], pointStratum_[rng.nextU32() % (k + 1)]);
    }
    void at(uint32_t k, Rng& rng, Vec2& uPoint, Vec2& uDir) const {
        uDir = Vec2(stratum(k % m_, m_, rng.next1D()), stratum(k / m_, m_, rng.next1D()));
        const uint32_t s = pointStratum_[k];
        uPoint = Vec2(stratum(s % m_, m_, rng.next1D()), stratum(s / m_, m_, rng.next1D()));
    }

private:
    uint32_t m_;
    std::vector<uint32_t> pointStratum_;
};

// Strata per axis for about n samples (n rounded up to a square).
uint32_t strataPerAxis(int n) { return uint32_t(std::ceil(std::sqrt(double(std::max(1, n))) - 1e-9)); }

double totalPower(const RadiosityMesh& mesh, const std::vector<Spectrum>& b) {
    double sum = 0.0;
    for (size_t i = 0; i < mesh.size(); ++i) sum += patchPower(mesh[i], DVec3(b[i]));
    return sum;
}

template <typename Vec>
DVec3 gather(const FormFactors& F, size_t i, const std::vector<Vec>& B) {
    DVec3 sum(0.0);
    for (size_t e = F.rowStart[i]; e < F.rowStart[i + 1]; ++e) sum += double(F.value[e]) * DVec3(B[F.column[e]]);
    return sum;
}

// Runs body(i) for every patch on the platform's workers, in blocks of rows.
template <typename Body>
void forEachPatch(size_t count, const Body& body) {
    const int tasks = static_cast<int>((count + kRowsPerTask - 1) / kRowsPerTask);
    platform::parallelFor(tasks, [&](int task, int) {
        const size_t end = std::min(count, (size_t(task) + 1) * kRowsPerTask);
        for (size_t i = size_t(task) * kRowsPerTask; i < end; ++i) body(i);
    });
}

using Row = std::vector<std::pair<uint32_t, float>>;

// Sums the weights of equal patch ids (stable order, so the sums are deterministic).
Row collapse(std::vector<std::pair<uint32_t, double>> hits) {
    std::stable_sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Row row;
    for (size_t a = 0, b; a < hits.size(); a = b) {
        double sum = 0.0;
        for (b = a; b < hits.size() && hits[b].first == hits[a].first; ++b) sum += hits[b].second;
        row.push_back({hits[a].first, float(sum)});
    }
    return row;
}

Row monteCarloRow(const SceneView& view, const RadiosityMesh& mesh, uint32_t i, uint32_t m) {
    Rng rng(kRadiositySeed, i, FormFactorStream);
    const PatchStrata strata(rng, m);
    std::vector<std::pair<uint32_t, double>> hits;
    for (uint32_t k = 0; k < m * m; ++k) {
        Vec2 uPoint, uDir;
        strata.at(k, rng, uPoint, uDir);
        const uint32_t j = shootPatchRay(view, mesh, i, uPoint, uDir);
        if (j < kRayAbsorbed) hits.push_back({j, 1.0 / (m * m)});
    }
    return collapse(std::move(hits));
}

// Pixel directions of a hemicube of resolution r around +z and their delta form
// factors (Cohen & Greenberg 1985): dA / (pi (x^2 + y^2 + 1)^2) on the top face,
// z dA / (pi (y^2 + z^2 + 1)^2) on a side; normalised to sum to one (which also
// drops the common 1/pi).
struct HemicubePixel {
    Vec3 dirLocal;
    double weight;
};

std::vector<HemicubePixel> hemicube(uint32_t r) {
    std::vector<HemicubePixel> pixels;
    const double d = 2.0 / r, dA = d * d;
    auto at = [&](uint32_t a) { return -1.0 + (a + 0.5) * d; };
    for (uint32_t a = 0; a < r; ++a)
        for (uint32_t b = 0; b < r; ++b) {
            const double x = at(a), y = at(b);
            const double q = x * x + y * y + 1.0;
            pixels.push_back({glm::normalize(Vec3(float(x), float(y), 1.0f)), dA / (q * q)});
        }
    for (int side = 0; side < 4; ++side)
        for (uint32_t a = 0; a < r; ++a)
            for (uint32_t b = r / 2; b < r; ++b) {
                const double u = at(a), z = at(b);  // z in (0, 1): the upper half of the side
                const Vec3 onSide = side < 2 ? Vec3(side == 0 ? 1.0f : -1.0f, float(u), float(z))
                                             : Vec3(float(u), side == 2 ? 1.0f : -1.0f, float(z));
                const double q = u * u + z * z + 1.0;
                pixels.push_back({glm::normalize(onSide), z * dA / (q * q)});
            }
    double total = 0.0;
    for (const HemicubePixel& p : pixels) total += p.weight;
    for (HemicubePixel& p : pixels) p.weight /= total;
    return pixels;
}

Row hemicubeRow(const SceneView& view, const RadiosityMesh& mesh, uint32_t i, const std::vector<HemicubePixel>& cube) {
    const PatchSample eye = mesh.centrePoint(i);
    // Turned by a random angle about the normal, so that the pixel grids of neighbouring
    // patches do not alias alike (the hemicube's aliasing, Cohen & Wallace 1993).
    Frame frame(eye.n);
    const float angle = 2.0f * kPi * Rng(kRadiositySeed, i, FormFactorStream).next1D();
    const Vec3 s = std::cos(angle) * frame.s + std::sin(angle) * frame.t;
    frame.t = glm::cross(frame.n, s);
    frame.s = s;
    std::vector<std::pair<uint32_t, double>> hits;
    for (const HemicubePixel& px : cube) {
        const uint32_t j = tracePatchRay(view, mesh, eye, frame.toWorld(px.dirLocal));
        if (j < kRayAbsorbed) hits.push_back({j, px.weight});
    }
    return collapse(std::move(hits));
}

uint32_t hemicubeResolution(int raysPerPatch) {
    // 3 r^2 pixels, r even so that the sides split at z = 0.
    const int half = std::max(1, int(std::lround(std::sqrt(std::max(1, raysPerPatch) / 3.0) / 2.0)));
    return uint32_t(2 * half);
}

// Next-event estimation at sp for a Lambertian receiver: E = Le cos / pdf, times the
// balance-heuristic weight against the cosine ray (whose density is cos / pi).
Spectrum lightSampleIrradiance(const SceneView& view, const LightSet& lights, const SurfacePoint& sp, float uSelect,
                               Vec2 u, PathCounters& counters) {
    LightSample ls;
    if (!lights.sample(sp.p, uSelect, u, ls)) return Spectrum(0.0f);
    const float cosTheta = glm::dot(sp.ng, ls.wi);
    if (!(cosTheta > 0.0f) || isBlack(ls.emitted) || !unoccluded(view, sp, ls, counters)) return Spectrum(0.0f);
    const float w = ls.delta ? 1.0f : misWeight(MisHeuristic::Balance, ls.pdf, cosineHemispherePdfW(cosTheta));
    return ls.emitted * (cosTheta * w / ls.pdf);
}

// The cosine-distributed ray's share: E = pi Le (cos / pdf = pi), weighted against light
// sampling of what it hits (an emitter, or the background when it escapes).
Spectrum cosineRayIrradiance(const SceneView& view, const LightSet& lights, const SurfacePoint& sp, Vec2 u,
                             PathCounters& counters) {
    const Vec3 local = sampleCosineHemisphere(u);
    Ray ray;
    ray.dir = Frame(sp.ng).toWorld(local);
    ray.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, ray.dir);
    const float pdfCosine = cosineHemispherePdfW(local.z);
    Hit hit;
    ++counters.rays;
    if (!view.accel.intersect(ray, hit)) {
        const Spectrum Lb = view.scene.escapedRadiance(ray.dir);
        return isBlack(Lb) ? Lb : kPi * Lb * misWeight(MisHeuristic::Balance, pdfCosine, lights.pdfBackground(ray.dir));
    }
    const SurfacePoint light = surfaceAt(view.scene, ray, hit);
    const Material& m = view.scene.materials[light.material];
    if (!m.emits()) return Spectrum(0.0f);
    const Spectrum Le = emittedRadiance(m, light.ng, -ray.dir);
    if (isBlack(Le)) return Le;
    return kPi * Le * misWeight(MisHeuristic::Balance, pdfCosine, lights.pdfArea(light.prim, sp.p, light.p, light.ng));
}

}  // namespace

uint32_t tracePatchRay(const SceneView& view, const RadiosityMesh& mesh, const PatchSample& ps, const Vec3& dirWorld) {
    Ray ray;
    ray.org = offsetRayOrigin(ps.p, ps.pError, ps.n, dirWorld);
    ray.dir = dirWorld;
    Hit hit;
    if (!view.accel.intersect(ray, hit)) return kRayEscaped;
    const SurfacePoint sp = surfaceAt(view.scene, ray, hit);
    if (glm::dot(ray.dir, sp.ng) >= 0.0f) return kRayAbsorbed;
    return mesh.locate(sp, hit).patch;
}

uint32_t shootPatchRay(const SceneView& view, const RadiosityMesh& mesh, uint32_t from, Vec2 uPoint, Vec2 uDir) {
    const PatchSample ps = mesh.sample(from, uPoint);
    return tracePatchRay(view, mesh, ps, Frame(ps.n).toWorld(sampleCosineHemisphere(uDir)));
}

std::vector<Spectrum> directRadiosity(const SceneView& view, const RadiosityMesh& mesh, int samplesPerPatch,
                                      uint64_t& rays) {
    // Lights chosen by power whatever the command line asked of the path tracers, points on
    // triangle lights by area: this estimate is MIS with a stratified cosine ray, and in the
    // furnace cube (radiosity_test) light points by solid angle (--triangle-lights adaptive)
    // raised the relative RMS error per patch from 0.0293 to 0.0312 at 64 samples.
    const LightSet lights(view.scene, LightSelection::Power, TriangleSampling::Area);
    std::vector<Spectrum> D(mesh.size(), Spectrum(0.0f));
    if (lights.empty()) return D;
    const uint32_t m = strataPerAxis(samplesPerPatch);
    std::atomic<uint64_t> cast{0};
    forEachPatch(mesh.size(), [&](size_t i) {
        if (isBlack(mesh[i].rho)) return;
        Rng rng(kRadiositySeed, i, DirectStream);
        const PatchStrata strata(rng, m);
        PathCounters counters;
        DVec3 E(0.0);
        for (uint32_t k = 0; k < m * m; ++k) {
            Vec2 uPoint, uDir;
            strata.at(k, rng, uPoint, uDir);
            const PatchSample ps = mesh.sample(uint32_t(i), uPoint);
            SurfacePoint sp;
            sp.p = ps.p;
            sp.pError = ps.pError;
            sp.ng = sp.ns = ps.n;
            sp.material = mesh[i].material;
            sp.prim = mesh[i].prim;
            const float uSelect = rng.next1D();
            const Vec2 uLight(rng.next1D(), rng.next1D());
            E += DVec3(lightSampleIrradiance(view, lights, sp, uSelect, uLight, counters) +
                       cosineRayIrradiance(view, lights, sp, uDir, counters));
        }
        D[i] = mesh[i].rho * Spectrum(E / double(m * m));
        cast += counters.rays;
    });
    rays += cast;
    return D;
}

double FormFactors::rowSum(size_t i) const {
    double sum = 0.0;
    for (size_t e = rowStart[i]; e < rowStart[i + 1]; ++e) sum += value[e];
    return sum;
}

double FormFactors::get(size_t i, uint32_t j) const {
    const auto begin = column.begin() + rowStart[i], end = column.begin() + rowStart[i + 1];
    const auto it = std::lower_bound(begin, end, j);
    return it != end && *it == j ? value[it - column.begin()] : 0.0;
}

int formFactorSamples(FormFactorMethod method, int raysPerPatch) {
    if (method == FormFactorMethod::Hemicube) {
        const int r = int(hemicubeResolution(raysPerPatch));
        return 3 * r * r;
    }
    const int m = int(strataPerAxis(raysPerPatch));
    return m * m;
}

double formFactorBytesBound(const RadiosityMesh& mesh, FormFactorMethod method, int raysPerPatch, bool transposed) {
    size_t reflecting = 0;
    for (size_t i = 0; i < mesh.size(); ++i) reflecting += isBlack(mesh[i].rho) ? 0 : 1;
    const double perRow = std::min(double(mesh.size()), double(formFactorSamples(method, raysPerPatch)));
    const double entries = double(reflecting) * perRow;
    const double bytes = entries * (sizeof(uint32_t) + sizeof(float)) + double(mesh.size() + 1) * sizeof(size_t);
    return transposed ? 2.0 * bytes : bytes;
}

FormFactors computeFormFactors(const SceneView& view, const RadiosityMesh& mesh, FormFactorMethod method,
                               int raysPerPatch, uint64_t& rays) {
    const uint32_t r = hemicubeResolution(raysPerPatch);
    const std::vector<HemicubePixel> cube =
        method == FormFactorMethod::Hemicube ? hemicube(r) : std::vector<HemicubePixel>();
    const uint32_t m = strataPerAxis(raysPerPatch);
    std::vector<Row> rows(mesh.size());
    std::atomic<uint64_t> cast{0};
    forEachPatch(mesh.size(), [&](size_t i) {
        if (isBlack(mesh[i].rho)) return;
        const uint32_t patch = uint32_t(i);
        rows[i] = method == FormFactorMethod::Hemicube ? hemicubeRow(view, mesh, patch, cube)
                                                       : monteCarloRow(view, mesh, patch, m);
        cast += uint64_t(formFactorSamples(method, raysPerPatch));
    });
    rays += cast;

    FormFactors F;
    F.rowStart.assign(mesh.size() + 1, 0);
    for (size_t i = 0; i < rows.size(); ++i) F.rowStart[i + 1] = F.rowStart[i] + rows[i].size();
    F.column.reserve(F.rowStart.back());
    F.value.reserve(F.rowStart.back());
    for (Row& row : rows) {
        for (const auto& [j, f] : row) {
            F.column.push_back(j);
            F.value.push_back(f);
        }
        Row().swap(row);
    }
    return F;
}

double relativeResidual(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E,
                        const std::vector<Spectrum>& B) {
    const double in = totalPower(mesh, E);
    if (in <= 0.0) return 0.0;
    double sum = 0.0;
    for (size_t i = 0; i < mesh.size(); ++i)
        sum += patchPower(mesh[i], glm::abs(DVec3(E[i]) + DVec3(mesh[i].rho) * gather(F, i, B) - DVec3(B[i])));
    return sum / in;
}

namespace {

struct Iterate {
    std::vector<DVec3> B;
    int iterations = 0;
    bool converged = false;
};

Iterate jacobi(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E, double stop,
               int maxSweeps) {
    Iterate it;
    it.B.assign(E.begin(), E.end());
    std::vector<DVec3> next(E.size());
    while (!it.converged && it.iterations < maxSweeps) {
        double change = 0.0;  // the residual of the previous iterate
        for (size_t i = 0; i < mesh.size(); ++i) {
            next[i] = DVec3(E[i]) + DVec3(mesh[i].rho) * gather(F, i, it.B);
            change += patchPower(mesh[i], glm::abs(next[i] - it.B[i]));
        }
        it.B.swap(next);
        ++it.iterations;
        it.converged = change <= stop;
    }
    return it;
}

Iterate gaussSeidel(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E, double stop,
                    int maxSweeps) {
    Iterate it;
    it.B.assign(E.begin(), E.end());
    while (!it.converged && it.iterations < maxSweeps) {
        double change = 0.0;
        for (size_t i = 0; i < mesh.size(); ++i) {
            const DVec3 b = DVec3(E[i]) + DVec3(mesh[i].rho) * gather(F, i, it.B);
            change += patchPower(mesh[i], glm::abs(b - it.B[i]));
            it.B[i] = b;
        }
        ++it.iterations;
        it.converged = change <= stop;
    }
    return it;
}

// Max-tournament over the patches' unshot power: the root is the next shooter.
class ShooterQueue {
public:
    explicit ShooterQueue(const std::vector<double>& key) : key_(key) {
        while (leaves_ < key.size()) leaves_ *= 2;
        node_.assign(2 * leaves_, kNone);
        for (size_t i = 0; i < key.size(); ++i) node_[leaves_ + i] = uint32_t(i);
        for (size_t n = leaves_ - 1; n > 0; --n) node_[n] = better(node_[2 * n], node_[2 * n + 1]);
    }
    uint32_t top() const { return node_[1]; }
    void update(uint32_t i) {
        for (size_t n = (leaves_ + i) / 2; n > 0; n /= 2) node_[n] = better(node_[2 * n], node_[2 * n + 1]);
    }

private:
    static constexpr uint32_t kNone = 0xffffffffu;
    uint32_t better(uint32_t a, uint32_t b) const {
        if (a == kNone) return b;
        if (b == kNone) return a;
        return key_[b] > key_[a] ? b : a;
    }
    const std::vector<double>& key_;
    size_t leaves_ = 1;
    std::vector<uint32_t> node_;
};

Iterate shooting(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E, double stop,
                 int maxSweeps) {
    const size_t n = mesh.size();
    // Column j of F: the patches that gather from j, with F_ij.
    std::vector<size_t> colStart(n + 1, 0);
    for (uint32_t j : F.column) ++colStart[j + 1];
    std::partial_sum(colStart.begin(), colStart.end(), colStart.begin());
    std::vector<uint32_t> rowOf(F.entries());
    std::vector<float> valueOf(F.entries());
    std::vector<size_t> fill(colStart.begin(), colStart.end() - 1);
    for (uint32_t i = 0; i < n; ++i)
        for (size_t e = F.rowStart[i]; e < F.rowStart[i + 1]; ++e) {
            const size_t at = fill[F.column[e]]++;
            rowOf[at] = i;
            valueOf[at] = F.value[e];
        }

    Iterate it;
    it.B.assign(E.begin(), E.end());
    std::vector<DVec3> unshot(E.begin(), E.end());
    std::vector<double> key(n);
    for (size_t i = 0; i < n; ++i) key[i] = patchPower(mesh[i], unshot[i]);
    ShooterQueue queue(key);
    double unshotPower = std::accumulate(key.begin(), key.end(), 0.0);
    const long long maxShots = (long long)maxSweeps * (long long)std::max<size_t>(n, 1);
    long long shots = 0;
    for (;;) {
        it.converged = unshotPower <= stop;
        if (it.converged || shots >= maxShots) break;
        const uint32_t j = queue.top();
        const DVec3 dB = unshot[j];
        unshot[j] = DVec3(0.0);
        key[j] = 0.0;
        queue.update(j);
        unshotPower -= patchPower(mesh[j], dB);
        for (size_t e = colStart[j]; e < colStart[j + 1]; ++e) {
            const uint32_t i = rowOf[e];
            const DVec3 d = DVec3(mesh[i].rho) * double(valueOf[e]) * dB;
            it.B[i] += d;
            unshot[i] += d;
            key[i] = patchPower(mesh[i], unshot[i]);
            queue.update(i);
            unshotPower += patchPower(mesh[i], d);
        }
        // Re-sum now and then so that rounding in the running total cannot stall the stop test.
        if (++shots % (long long)std::max<size_t>(n, 1) == 0)
            unshotPower = std::accumulate(key.begin(), key.end(), 0.0);
    }
    it.iterations = int(std::min<long long>(shots, std::numeric_limits<int>::max()));
    return it;
}

}  // namespace

SolveResult solveRadiosity(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E,
                           RadiositySolver solver, double tolerance, int maxSweeps) {
    const double stop = tolerance * totalPower(mesh, E);
    Iterate it;
    switch (solver) {
    case RadiositySolver::Jacobi: it = jacobi(F, mesh, E, stop, maxSweeps); break;
    case RadiositySolver::GaussSeidel: it = gaussSeidel(F, mesh, E, stop, maxSweeps); break;
    case RadiositySolver::Shooting: it = shooting(F, mesh, E, stop, maxSweeps); break;
    }
    SolveResult result;
    result.B.assign(it.B.begin(), it.B.end());
    result.iterations = it.iterations;
    result.converged = it.converged;
    result.residual = relativeResidual(F, mesh, E, result.B);
    return result;
}

}  // namespace rt
