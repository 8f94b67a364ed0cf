// Radiosity (classic and stochastic): the mesh's patch lookup, form factors against
// analytic values and reciprocity, the furnace box, agreement of the solvers, and
// convergence toward pt-mis as the patches shrink.
#include <doctest/doctest.h>

#include <cmath>

#include "integrator/radiosity.h"
#include "integrator/radiosity_solve.h"
#include "render_harness.h"
#include "scene/builtin.h"
#include "scene/input_error.h"

namespace rt {
namespace {

// A scene with its BVH and lights, for calling the radiosity stages directly.
struct World {
    Scene scene;
    std::unique_ptr<Accel> accel;
    std::unique_ptr<LightSet> lights;
    explicit World(Scene s)
        : scene(std::move(s)), accel(buildAccel(scene)), lights(std::make_unique<LightSet>(scene)) {}
    SceneView view() const { return {scene, *accel, *lights}; }
};

// Quad p0 p1 p2 p3 (counter-clockwise seen from its front).
void addQuad(Scene& s, const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, uint32_t material) {
    const uint32_t base = uint32_t(s.positions.size());
    for (const Vec3& p : {p0, p1, p2, p3}) s.positions.push_back(p);
    s.addTriangle({{base, base + 1, base + 2}, material});
    s.addTriangle({{base, base + 2, base + 3}, material});
}

uint32_t diffuse(Scene& s, float rho, float Le = 0.0f) {
    Material m;
    m.name = "diffuse";
    m.kd = Spectrum(rho);
    m.ke = Spectrum(Le);
    return s.addMaterial(m);
}

// The closed cube [-1,1]^3 seen from inside: every face diffuse with albedo rho, emitting Le
// from its inner side; the camera at the centre.
Scene furnaceCube(float rho, float Le) {
    Scene s;
    s.name = "furnace-cube";
    const uint32_t m = diffuse(s, rho, Le);
    auto c = [](int i) { return Vec3(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f); };
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces) addQuad(s, c(f[0]), c(f[1]), c(f[2]), c(f[3]), m);
    s.camera.eye = Vec3(0.0f);
    s.camera.forward = Vec3(0.3f, 0.2f, 1.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = 16;
    s.cameraSet = true;
    return s;
}

IntegratorSettings radiositySettings(float patchSize, int rays = 256) {
    IntegratorSettings s;
    s.patchSize = patchSize;
    s.formFactorRays = rays;
    return s;
}

// Sum over the patches of prims [first, first + count) of A_i F_ij for j on prims [other, other + n).
double surfaceExchange(const RadiosityMesh& mesh, const FormFactors& F, uint32_t first, uint32_t count,
                       uint32_t other, uint32_t n) {
    double sum = 0.0;
    for (uint32_t i = 0; i < mesh.size(); ++i) {
        if (mesh[i].prim < first || mesh[i].prim >= first + count) continue;
        for (size_t e = F.rowStart[i]; e < F.rowStart[i + 1]; ++e) {
            const uint32_t prim = mesh[F.column[e]].prim;
            if (prim >= other && prim < other + n) sum += double(mesh[i].area) * F.value[e];
        }
    }
    return sum;
}

// Between directly opposed parallel a x b rectangles at distance c (Siegel & Howell's catalogue).
double parallelRectangles(double a, double b, double c) {
    const double X = a / c, Y = b / c, x1 = std::sqrt(1 + X * X), y1 = std::sqrt(1 + Y * Y);
    return 2.0 / (kPi * X * Y) *
           (0.5 * std::log((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y)) + X * y1 * std::atan(X / y1) +
            Y * x1 * std::atan(Y / x1) - X * std::atan(X) - Y * std::atan(Y));
}

// From a w x l rectangle to an h x l one standing perpendicular on their common edge of length l
// (Siegel & Howell's catalogue).
double perpendicularRectangles(double w, double h, double l) {
    const double W = w / l, H = h / l, D2 = W * W + H * H;
    const double a = W * std::atan(1 / W) + H * std::atan(1 / H) - std::sqrt(D2) * std::atan(1 / std::sqrt(D2));
    const double lnArgument = (1 + W * W) * (1 + H * H) / (1 + D2) *
                              std::pow(W * W * (1 + D2) / ((1 + W * W) * D2), W * W) *
                              std::pow(H * H * (1 + D2) / ((1 + H * H) * D2), H * H);
    return (a + 0.25 * std::log(lnArgument)) / (kPi * W);
}

TEST_CASE("radiosity test formulas: the catalogue's worked values") {
    CHECK(parallelRectangles(1.0, 1.5, 0.5) == doctest::Approx(0.4756).epsilon(1e-4));
    CHECK(perpendicularRectangles(1.0, 1.0, 1.0) == doctest::Approx(0.2000).epsilon(1e-3));
    // Reciprocity of the closed forms themselves: 1 x 1 floor and 2 x 1 wall.
    CHECK(perpendicularRectangles(1.0, 2.0, 1.0) == doctest::Approx(2.0 * perpendicularRectangles(2.0, 1.0, 1.0)));
}

// Unit square at z = 0 facing up (prims 0, 1) and one at z = d facing down (prims 2, 3).
Scene opposedSquares(float d) {
    Scene s;
    const uint32_t m = diffuse(s, 0.5f);
    addQuad(s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), m);
    addQuad(s, Vec3(0, 0, d), Vec3(0, 1, d), Vec3(1, 1, d), Vec3(1, 0, d), m);
    return s;
}

TEST_CASE("radiosity mesh: every patch centre maps back to its patch; areas add up") {
    Scene s = opposedSquares(1.0f);
    s.spheres.push_back({Vec3(3.0f, 0.5f, 0.5f), 0.7f, 0});
    const World w(std::move(s));
    const RadiosityMesh mesh(w.scene, 0.15f, kMaxRadiosityPatches);
    double squareArea = 0.0, sphereArea = 0.0;
    int mismatches = 0;
    for (uint32_t i = 0; i < mesh.size(); ++i) {
        (mesh[i].prim < 4 ? squareArea : sphereArea) += mesh[i].area;
        const PatchSample c = mesh.centrePoint(i);
        Ray ray;
        ray.org = c.p + 0.01f * c.n;
        ray.dir = -c.n;
        Hit hit;
        REQUIRE(w.accel->intersect(ray, hit));
        const PatchPoint pp = mesh.locate(surfaceAt(w.scene, ray, hit), hit);
        if (pp.patch != i) ++mismatches;
        float sum = 0.0f;
        for (float wgt : pp.weight) sum += wgt;
        CHECK(sum == doctest::Approx(1.0f).epsilon(1e-5));
    }
    CHECK(mismatches == 0);
    CHECK(squareArea == doctest::Approx(2.0).epsilon(1e-5));
    CHECK(sphereArea == doctest::Approx(4.0 * kPi * 0.49).epsilon(1e-5));
    // Nodal averages of a constant are that constant at every corner.
    const std::vector<Spectrum> corners = mesh.cornerAverages(std::vector<Spectrum>(mesh.size(), Spectrum(2.0f)));
    int wrongCorners = 0;
    for (uint32_t i = 0; i < mesh.size(); ++i)
        for (int k = 0; k < (mesh[i].prim < 4 ? 3 : 4); ++k) wrongCorners += corners[4 * i + k].x != 2.0f;
    CHECK(wrongCorners == 0);
}

TEST_CASE("radiosity: bad settings, too many patches and too many form factors are refused") {
    const Scene s = opposedSquares(1.0f);
    CHECK_THROWS_AS(RadiosityMesh(s, 1e-4f, 1000), InputError);
    const World w(furnaceCube(0.5f, 1.0f));
    IntegratorSettings settings = radiositySettings(-1.0f);
    CHECK_THROWS_AS(makeIntegrator("radiosity", w.view(), settings), InputError);
    settings = radiositySettings(0.5f, 0);
    CHECK_THROWS_AS(makeIntegrator("radiosity-stochastic", w.view(), settings), InputError);
    // 60k patches with up to a million rays each: tens of GiB of form factors.
    settings = radiositySettings(0.04f, kMaxRaysPerPatch);
    CHECK_THROWS_WITH_AS(makeIntegrator("radiosity", w.view(), settings),
                         doctest::Contains("of form factors, more than the limit"), InputError);
}

TEST_CASE("radiosity form factors: opposed unit squares match the analytic value") {
    for (float d : {0.5f, 1.0f, 2.0f}) {
        const World w(opposedSquares(d));
        const RadiosityMesh mesh(w.scene, 10.0f, kMaxRadiosityPatches);  // one patch per triangle
        REQUIRE(mesh.size() == 4);
        uint64_t rays = 0;
        const FormFactors F = computeFormFactors(w.view(), mesh, FormFactorMethod::MonteCarlo, 16384, rays);
        const double exact = parallelRectangles(1, 1, d);
        const double up = surfaceExchange(mesh, F, 0, 2, 2, 2), down = surfaceExchange(mesh, F, 2, 2, 0, 2);
        // Unit area on each side: A F is F. Binomial standard error of 2 x 16384 rays (a bound:
        // stratification only lowers it).
        const double sigma = std::sqrt(exact * (1 - exact) / (2 * 16384.0));
        INFO("d = " << d << ": F = " << up << " (down " << down << "), exact " << exact << ", sigma " << sigma);
        CHECK(std::fabs(up - exact) < 4 * sigma);
        CHECK(std::fabs(down - exact) < 4 * sigma);
        CHECK(std::fabs(up - down) < 4 * std::sqrt(2.0) * sigma);
    }
}

TEST_CASE("radiosity form factors: reciprocity A_i F_ij = A_j F_ji; perpendicular rectangles") {
    // A unit square floor and a 1 x 2 wall standing on its edge x = 1, cut into patches of
    // different sizes: per patch pair the two sides agree within their noise.
    Scene s;
    const uint32_t m = diffuse(s, 0.5f);
    addQuad(s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), m);
    addQuad(s, Vec3(1, 0, 0), Vec3(1, 0, 2), Vec3(1, 1, 2), Vec3(1, 1, 0), m);  // faces -x
    const World w(std::move(s));
    const RadiosityMesh mesh(w.scene, 0.8f, kMaxRadiosityPatches);
    const int n = 4096;
    uint64_t rays = 0;
    const FormFactors F = computeFormFactors(w.view(), mesh, FormFactorMethod::MonteCarlo, n, rays);
    int pairs = 0, outliers = 0;
    double worst = 0.0;
    for (uint32_t i = 0; i < mesh.size(); ++i)
        for (uint32_t j = i + 1; j < mesh.size(); ++j) {
            const double fij = F.get(i, j), fji = F.get(j, i);
            if (fij == 0.0 && fji == 0.0) continue;
            const double ai = mesh[i].area, aj = mesh[j].area;
            const double sigma = std::sqrt(ai * ai * fij * (1 - fij) / n + aj * aj * fji * (1 - fji) / n);
            const double z = std::fabs(ai * fij - aj * fji) / sigma;
            worst = std::max(worst, z);
            ++pairs;
            if (z > 3.0) ++outliers;
        }
    INFO(pairs << " pairs, " << outliers << " beyond 3 sigma, worst " << worst << " sigma");
    CHECK(pairs > 20);
    CHECK(outliers <= pairs / 50 + 1);
    CHECK(worst < 5.0);
    // Surface totals A F: both ways equal to the closed form (floor area 1, wall area 2).
    const double exact = perpendicularRectangles(1.0, 2.0, 1.0);
    const double floorToWall = surfaceExchange(mesh, F, 0, 2, 2, 2), wallToFloor = surfaceExchange(mesh, F, 2, 2, 0, 2);
    INFO("A F floor -> wall " << floorToWall << ", wall -> floor " << wallToFloor << ", exact " << exact);
    CHECK(floorToWall == doctest::Approx(exact).epsilon(0.01));
    CHECK(wallToFloor == doctest::Approx(exact).epsilon(0.01));
}

TEST_CASE("radiosity form factors: the hemicube converges to the analytic value as patches shrink") {
    const World w(opposedSquares(1.0f));
    const double exact = parallelRectangles(1, 1, 1);
    double previous = 1.0;
    for (float size : {2.0f, 0.5f, 0.2f}) {
        const RadiosityMesh mesh(w.scene, size, kMaxRadiosityPatches);
        uint64_t rays = 0;
        const FormFactors F = computeFormFactors(w.view(), mesh, FormFactorMethod::Hemicube, 1000, rays);
        const double error = std::fabs(surfaceExchange(mesh, F, 0, 2, 2, 2) - exact) / exact;
        MESSAGE("hemicube, patch size " << size << " (" << mesh.size() << " patches): relative error of F " << error);
        CHECK(error < previous);
        previous = error;
    }
    CHECK(previous < 0.005);
}

TEST_CASE("radiosity furnace: closed-box rows sum to one, and B / pi = Le / (1 - rho)") {
    const float rho = 0.8f, Le = 0.5f;
    const World w(furnaceCube(rho, Le));
    const RadiosityMesh mesh(w.scene, 0.6f, kMaxRadiosityPatches);
    // First bounce: rho pi Le everywhere, up to the noise of its estimate.
    uint64_t rays = 0;
    const std::vector<Spectrum> D = directRadiosity(w.view(), mesh, 64, rays);
    double mean = 0.0, squares = 0.0;
    for (const Spectrum& d : D) {
        mean += d.y / (rho * kPi * Le) / mesh.size();
        squares += sqr(d.y / (rho * kPi * Le) - 1.0f) / mesh.size();
    }
    MESSAGE("furnace: first bounce / (rho pi Le) = " << mean << " on average, relative RMS error per patch "
                                                     << std::sqrt(squares) << " (64 samples)");
    CHECK(mean == doctest::Approx(1.0).epsilon(0.003));
    CHECK(std::sqrt(squares) < 0.03);
    // Given the exact first bounce, every solver on either kind of form factors gives the exact answer.
    const std::vector<Spectrum> exactD(mesh.size(), Spectrum(rho * kPi * Le));
    for (FormFactorMethod method : {FormFactorMethod::MonteCarlo, FormFactorMethod::Hemicube}) {
        const FormFactors F = computeFormFactors(w.view(), mesh, method, 64, rays);
        double worstRow = 0.0;
        for (size_t i = 0; i < mesh.size(); ++i) worstRow = std::max(worstRow, std::fabs(F.rowSum(i) - 1.0));
        CHECK(worstRow < 1e-5);
        for (RadiositySolver solver :
             {RadiositySolver::Jacobi, RadiositySolver::GaussSeidel, RadiositySolver::Shooting}) {
            const SolveResult r = solveRadiosity(F, mesh, exactD, solver, 1e-7, 10000);
            CHECK(r.converged);
            double worst = 0.0;
            for (size_t i = 0; i < mesh.size(); ++i)
                worst = std::max(worst, std::fabs((mesh[i].emitted.y + r.B[i].y) * kInvPi / (Le / (1 - rho)) - 1.0));
            INFO("solver " << int(solver) << ", " << r.iterations << " iterations");
            CHECK(worst < 1e-5);
        }
    }
    // Through the camera, for both methods and both displays: the first bounce's noise only.
    for (const char* method : {"radiosity", "radiosity-stochastic"})
        for (bool interpolate : {false, true}) {
            test::RenderJob job;
            job.integrator = method;
            job.integratorSettings = radiositySettings(0.6f, 64);
            job.integratorSettings.interpolate = interpolate;
            job.spp = 1;
            const test::Rendered r = test::renderScene(w.scene, job);
            const test::MeanEstimate e = test::imageMean(r.film, 1);
            INFO(method << (interpolate ? " interpolated" : "") << ": mean " << e.mean << " +- " << e.standardError);
            CHECK(e.mean == doctest::Approx(Le / (1 - rho)).epsilon(0.01));
        }
}

TEST_CASE("radiosity stochastic: in the furnace every shot ray lands, so the power balance is exact") {
    const float rho = 0.8f, Le = 0.5f;
    const World w(furnaceCube(rho, Le));
    const std::unique_ptr<Integrator> integrator =
        makeIntegrator("radiosity-stochastic", w.view(), radiositySettings(0.6f, 256));
    const RadiosityIntegrator* r = asRadiosity(*integrator);
    REQUIRE(r != nullptr);
    const RadiosityMesh& mesh = r->mesh();
    uint64_t rays = 0;
    const std::vector<Spectrum> D = directRadiosity(w.view(), mesh, 256, rays);  // the one it shot
    const double exact = kPi * Le / (1 - rho);
    double shot = 0.0, reflected = 0.0, squaredError = 0.0;
    for (size_t i = 0; i < mesh.size(); ++i) {
        shot += patchPower(mesh[i], DVec3(D[i]));
        reflected += patchPower(mesh[i], DVec3(r->radiosity()[i] - mesh[i].emitted));
        squaredError += sqr(float(r->radiosity()[i].y / exact - 1.0));
    }
    const double rms = std::sqrt(squaredError / mesh.size());
    MESSAGE("stochastic furnace: " << r->stats().iterations << " sweeps, relative RMS error per patch " << rms);
    // Reflected power = D / (1 - rho), up to the unshot power left (1e-4 of it).
    CHECK(reflected == doctest::Approx(shot / (1 - rho)).epsilon(2e-4));
    CHECK(rms < 0.05);
}

Scene smallCornell(int size) {
    Scene s;
    REQUIRE(makeBuiltinScene("cornell-area-diffuse", s));
    s.camera.width = s.camera.height = size;
    return s;
}

// Power-weighted relative L1 distance of two solutions.
double relativeDifference(const RadiosityMesh& mesh, const std::vector<Spectrum>& a, const std::vector<Spectrum>& b) {
    double diff = 0.0, sum = 0.0;
    for (size_t i = 0; i < mesh.size(); ++i) {
        diff += patchPower(mesh[i], glm::abs(DVec3(a[i]) - DVec3(b[i])));
        sum += patchPower(mesh[i], DVec3(a[i]));
    }
    return diff / sum;
}

TEST_CASE("radiosity solvers: Jacobi, Gauss-Seidel and shooting reach the same solution") {
    const World w(smallCornell(8));
    const RadiosityMesh mesh(w.scene, 0.3f, kMaxRadiosityPatches);
    uint64_t rays = 0;
    const std::vector<Spectrum> E = directRadiosity(w.view(), mesh, 64, rays);
    const FormFactors F = computeFormFactors(w.view(), mesh, FormFactorMethod::MonteCarlo, 64, rays);
    std::vector<SolveResult> results;
    for (RadiositySolver solver : {RadiositySolver::Jacobi, RadiositySolver::GaussSeidel, RadiositySolver::Shooting}) {
        results.push_back(solveRadiosity(F, mesh, E, solver, 1e-6, 10000));
        CHECK(results.back().converged);
        CHECK(results.back().residual < 1e-5);
    }
    MESSAGE(mesh.size() << " patches; iterations: jacobi " << results[0].iterations << " sweeps, gauss-seidel "
                        << results[1].iterations << " sweeps, shooting " << results[2].iterations
                        << " shots; residuals " << results[0].residual << ", " << results[1].residual << ", "
                        << results[2].residual);
    // Residual 1e-6 of the power put in; the error is at most that over (1 - rho) per bounce.
    CHECK(relativeDifference(mesh, results[0].B, results[1].B) < 2e-5);
    CHECK(relativeDifference(mesh, results[0].B, results[2].B) < 2e-5);
    // The stochastic method solves the same meshed system with implicit form factors.
    const std::unique_ptr<Integrator> stochastic =
        makeIntegrator("radiosity-stochastic", w.view(), radiositySettings(0.3f, 256));
    std::vector<Spectrum> gathered(mesh.size());
    for (size_t i = 0; i < mesh.size(); ++i) gathered[i] = mesh[i].emitted + results[0].B[i];
    const double d = relativeDifference(mesh, gathered, asRadiosity(*stochastic)->radiosity());
    MESSAGE("stochastic vs gathering on the same mesh: relative L1 difference " << d);
    CHECK(d < 0.05);
}

TEST_CASE("radiosity: the same solution for any thread count") {
    const World w(smallCornell(8));
    for (const char* method : {"radiosity", "radiosity-stochastic"}) {
        std::vector<std::vector<Spectrum>> solutions;
        for (int threads : {1, 2}) {
            platform::setThreadCount(threads);
            const std::unique_ptr<Integrator> integrator =
                makeIntegrator(method, w.view(), radiositySettings(0.5f, 64));
            solutions.push_back(asRadiosity(*integrator)->radiosity());
        }
        CHECK(solutions[0] == solutions[1]);
    }
}

// Root-mean-square over pixels and channels of the difference, relative to the reference's mean.
double relativeRmse(const std::vector<float>& rgb, const std::vector<float>& reference) {
    double sum = 0.0, mean = 0.0;
    for (size_t i = 0; i < rgb.size(); ++i) {
        sum += sqr(rgb[i] - reference[i]);
        mean += reference[i];
    }
    return std::sqrt(sum / rgb.size()) / (mean / rgb.size());
}

std::vector<float> renderImage(const World& w, const Integrator& integrator, int spp) {
    platform::setThreadCount(2);
    RenderSettings settings;
    settings.spp = spp;
    settings.seed = 1;  // the same pixel positions for every method: edges antialias alike
    Film film(w.scene.camera.width, w.scene.camera.height);
    render(w.view(), integrator, settings, film, nullptr);
    return film.resolve();
}

TEST_CASE("radiosity converges toward pt-mis on cornell-area-diffuse as the patches shrink") {
    const World w(smallCornell(32));
    const int spp = 256;
    const std::vector<float> reference = renderImage(w, *makeIntegrator("pt-mis", w.view(), {}), spp);
    std::vector<double> errors;
    for (int divisions : {2, 4, 8, 16}) {
        const float diagonal = 4.4337f;  // of the box
        const std::unique_ptr<Integrator> radiosity =
            makeIntegrator("radiosity", w.view(), radiositySettings(diagonal / divisions, 256));
        const RadiosityStats& st = *radiosityStats(*radiosity);
        errors.push_back(relativeRmse(renderImage(w, *radiosity, spp), reference));
        MESSAGE("patch size diagonal/" << divisions << ": " << st.patches << " patches, relative RMSE against pt-mis "
                                       << errors.back() << " (first bounce " << st.directSeconds
                                       << " s, form factors " << st.formFactorSeconds << " s, solve " << st.solveSeconds
                                       << " s)");
    }
    for (size_t k = 1; k < errors.size(); ++k) CHECK(errors[k] < errors[k - 1]);
}

}  // namespace
}  // namespace rt
