// Classic radiosity on a RadiosityMesh (Goral et al. 1984; Cohen & Wallace 1993):
//   B_i = Be_i + rho_i * sum_j F_ij B_j,
//   F_ij = 1/A_i int_Ai int_Aj cos_i cos_j / (pi r^2) V dA_j dA_i,
// solved for the reflected part R = B - Be, which satisfies the same system with the
// first bounce as its source:  R_i = D_i + rho_i * sum_j F_ij R_j,  D_i = rho_i * sum_j F_ij Be_j
// plus what the patch reflects of point, directional and background light. D is
// estimated by next-event estimation at points on the patch (light sampling combined
// by MIS with cosine-distributed rays), not through F: a small light gets few of F's
// rays (Wallace et al. 1989 sample the source for the same reason).
// Form factors by Monte Carlo ray casting or by a ray-cast hemicube, then Jacobi,
// Gauss-Seidel or Southwell shooting. Deterministic: the random numbers of patch i
// come from (seed, i).
#pragma once
#include <cstdint>
#include <vector>

#include "integrator/integrator.h"
#include "integrator/radiosity_mesh.h"

namespace rt {

// The fixed seed of every radiosity random number (images do not depend on --seed).
constexpr uint64_t kRadiositySeed = 0x7261646f73697479ull;

constexpr uint32_t kRayEscaped = 0xffffffffu;   // left the scene
constexpr uint32_t kRayAbsorbed = 0xfffffffeu;  // hit a back side

// Power of radiosity b leaving patch p, averaged over the colour channels.
inline double patchPower(const Patch& p, const DVec3& b) { return double(p.area) * (b.x + b.y + b.z) / 3.0; }

// The patch whose front the ray from ps along dirWorld hits first, or one of the two
// codes above.
uint32_t tracePatchRay(const SceneView& view, const RadiosityMesh& mesh, const PatchSample& ps, const Vec3& dirWorld);

// A uniform point on patch from and a cosine-distributed direction from it: the
// Monte Carlo estimator of a form-factor row (hit j with probability F_from,j).
uint32_t shootPatchRay(const SceneView& view, const RadiosityMesh& mesh, uint32_t from, Vec2 uPoint, Vec2 uDir);

// D_i, the first-bounce radiosity: rho_i times the irradiance from every light of the
// scene (emitters, point, directional, background) averaged over the patch, from
// samplesPerPatch stratified points, each with one light sample and one cosine ray
// (balance heuristic). rays counts the rays cast.
std::vector<Spectrum> directRadiosity(const SceneView& view, const RadiosityMesh& mesh, int samplesPerPatch,
                                      uint64_t& rays);

// Sparse rows (CSR). Rows of patches that reflect nothing stay empty: nothing gathers
// through them, and every solver below needs only the rows of reflecting patches.
struct FormFactors {
    std::vector<size_t> rowStart;  // size() + 1 entries
    std::vector<uint32_t> column;
    std::vector<float> value;

    size_t size() const { return rowStart.empty() ? 0 : rowStart.size() - 1; }
    size_t entries() const { return column.size(); }
    size_t bytes() const { return rowStart.size() * sizeof(size_t) + entries() * (sizeof(uint32_t) + sizeof(float)); }
    double rowSum(size_t i) const;
    double get(size_t i, uint32_t j) const;  // 0 when not stored
};

// Rays (Monte Carlo, rounded up to a square for stratification) or hemicube pixels
// that each row is estimated with.
int formFactorSamples(FormFactorMethod method, int raysPerPatch);
// Upper bound on the memory computeFormFactors (and shooting's transposed copy) takes.
double formFactorBytesBound(const RadiosityMesh& mesh, FormFactorMethod method, int raysPerPatch, bool transposed);

// Monte Carlo: stratified points on patch i and stratified cosine-distributed directions;
// F_ij = (rays hitting j) / N (ray-cast form factors). Hemicube (Cohen & Greenberg
// 1985): from the patch centre, one ray through each pixel centre of a hemicube of
// resolution r (3 r^2 pixels), each pixel weighted by its delta form factor; the
// z-buffer of the original finds the same nearest patch per pixel centre.
FormFactors computeFormFactors(const SceneView& view, const RadiosityMesh& mesh, FormFactorMethod method,
                               int raysPerPatch, uint64_t& rays);

struct SolveResult {
    std::vector<Spectrum> B;
    int iterations = 0;   // sweeps (Jacobi, Gauss-Seidel) or shots (shooting)
    double residual = 0.0;
    bool converged = false;
};

// The solvers take the system in its generic form B = E + rho F B (the integrators pass
// E = D and get R back).
// Relative residual: sum_i A_i avg|E_i + rho_i sum_j F_ij B_j - B_i| / sum_i A_i avg(E_i),
// the unbalanced power as a fraction of the power put in.
double relativeResidual(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E,
                        const std::vector<Spectrum>& B);

// Jacobi (gathering): B <- E + rho F B, all rows from the previous sweep; stops when the
// residual is below tolerance. Gauss-Seidel: rows updated in place, stops when a sweep
// changes B by less than tolerance (same norm). Shooting (progressive refinement, Cohen
// et al. 1988) as Southwell iteration: the patch with the most unshot power shoots it
// through column j of F (the stored transpose, so it solves exactly the same system as
// the gatherers) until the unshot power is below tolerance; at most maxSweeps times the
// patch count in shots. The residual returned is relativeResidual for all three. They
// run on the calling thread: a sweep costs a small fraction of the form factors.
SolveResult solveRadiosity(const FormFactors& F, const RadiosityMesh& mesh, const std::vector<Spectrum>& E,
                           RadiositySolver solver, double tolerance, int maxSweeps);

}  // namespace rt
