// The light tree (light/light_tree.h): its selection probabilities, its picks against
// them, and next-event estimation with it against exact sums and the power selection.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.h"
#include "image_ztest.h"
#include "light/light_set.h"
#include "light/light_tree.h"
#include "render_harness.h"
#include "scene/surface.h"

namespace rt {
namespace {

Vec3 randomIn(Rng& rng, const Vec3& lo, const Vec3& hi) {
    return lo + Vec3(rng.next1D(), rng.next1D(), rng.next1D()) * (hi - lo);
}

Vec3 randomDirection(Rng& rng) {
    const float z = 1.0f - 2.0f * rng.next1D(), phi = 2.0f * kPi * rng.next1D();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// n small emitting triangles scattered in [-5, 5]^3 with random orientations and
// powers, some two-sided, and two point lights.
Scene scatteredLights(int n, uint64_t seed) {
    Scene s;
    Rng rng(seed, 0, 0);
    for (int k = 0; k < 4; ++k) {
        Material m;
        m.ke = Spectrum(0.5f + 3.0f * float(k), 1.0f + float(k), 2.0f);
        m.twoSidedEmission = k == 3;
        s.addMaterial(m);
    }
    for (int i = 0; i < n; ++i) {
        const Vec3 c = randomIn(rng, Vec3(-5.0f), Vec3(5.0f));
        const float size = 0.05f + 0.3f * rng.next1D();
        const Vec3 p[3] = {c + size * randomDirection(rng), c + size * randomDirection(rng), c + size * randomDirection(rng)};
        const auto v = uint32_t(s.positions.size());
        s.positions.insert(s.positions.end(), p, p + 3);
        Triangle t{{v, v + 1, v + 2}};
        t.material = uint32_t(i % 4);
        s.addTriangle(t);
    }
    s.pointLights.push_back({Vec3(1.0f, 2.0f, 3.0f), Spectrum(2.0f)});
    s.pointLights.push_back({Vec3(-4.0f, 0.0f, 1.0f), Spectrum(0.5f)});
    return s;
}

// The tree's input, as LightSet builds it, for the triangles of scatteredLights.
std::vector<LightBounds> boundsOf(const Scene& s) {
    std::vector<LightBounds> out;
    for (const Triangle& t : s.triangles) {
        const Vec3 &a = s.positions[t.v[0]], &b = s.positions[t.v[1]], &c = s.positions[t.v[2]];
        LightBounds lb;
        lb.lo = glm::min(a, glm::min(b, c));
        lb.hi = glm::max(a, glm::max(b, c));
        lb.power = float(areaLightPower(s.materials[t.material], primitiveArea(s, uint32_t(out.size()))));
        lb.cone = LightCone::around(glm::normalize(glm::cross(b - a, c - a)), 0.0f);
        lb.twoSided = s.materials[t.material].twoSidedEmission;
        out.push_back(lb);
    }
    return out;
}

TEST_CASE("light tree: the selection probabilities of all lights from a point sum to 1") {
    const Scene s = scatteredLights(500, 3);
    const LightSet lights(s, LightSelection::Tree);
    REQUIRE(lights.selection() == LightSelection::Tree);
    REQUIRE(lights.size() == 502);
    const LightTree tree(boundsOf(s));
    Rng rng(5, 0, 0);
    for (int k = 0; k < 50; ++k) {
        const Vec3 p = randomIn(rng, Vec3(-6.0f), Vec3(6.0f));
        double sumTriangles = 0.0, sumTree = 0.0;
        for (uint32_t prim = 0; prim < s.triangles.size(); ++prim) {
            sumTriangles += lights.selectionProbability(prim, p);
            sumTree += tree.pmf(p, prim);
        }
        CAPTURE(p.x);
        CHECK(sumTree == doctest::Approx(1.0).epsilon(1e-5));
        // The light set's tree also holds the two point lights: less than 1 over the triangles.
        CHECK(sumTriangles <= 1.0 + 1e-5);
        CHECK(sumTriangles > 0.5);
    }
    // The many-lights hall: every emitting triangle a light, probabilities over them sum to 1.
    Scene hall;
    REQUIRE(makeBuiltinScene("many-lights", hall));
    const LightSet hallLights(hall);
    REQUIRE(hallLights.selection() == LightSelection::Tree);
    for (const Vec3& p : {Vec3(2.0f, 0.01f, 1.0f), Vec3(0.01f, 1.5f, 6.0f), Vec3(2.0f, 2.98f, 11.9f), Vec3(2.0f, 0.6f, 10.0f)}) {
        double sum = 0.0;
        for (uint32_t prim = 0; prim < hall.triangles.size(); ++prim)
            if (hall.materials[hall.triangles[prim].material].emits()) sum += hallLights.selectionProbability(prim, p);
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-5));
    }
}

TEST_CASE("light tree: a pick's probability is pmf() of the picked light, bit for bit") {
    const Scene s = scatteredLights(300, 11);
    const LightTree tree(boundsOf(s));
    const LightSet lights(s, LightSelection::Tree);
    Rng rng(13, 0, 0);
    int picked = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 p = randomIn(rng, Vec3(-6.0f), Vec3(6.0f));
        uint32_t light;
        float pmf;
        if (!tree.sample(p, rng.next1D(), light, pmf)) continue;
        ++picked;
        REQUIRE(light < s.triangles.size());
        CHECK(pmf == tree.pmf(p, light));
        CHECK(pmf > 0.0f);
    }
    CHECK(picked > 19000);
    // The light set's densities: a sample's pdf is pdfArea at the sampled point.
    int checked = 0;
    for (int k = 0; k < 5000; ++k) {
        const Vec3 p = randomIn(rng, Vec3(-6.0f), Vec3(6.0f));
        LightSample ls;
        if (!lights.sample(p, rng.next1D(), Vec2(rng.next1D(), rng.next1D()), ls) || ls.delta) continue;
        // Which triangle: the one whose plane holds the target (nearly) and contains it.
        for (uint32_t prim = 0; prim < s.triangles.size(); ++prim) {
            const Triangle& t = s.triangles[prim];
            const Vec3 &a = s.positions[t.v[0]], &b = s.positions[t.v[1]], &c = s.positions[t.v[2]];
            const Vec3 n = glm::normalize(glm::cross(b - a, c - a));
            if (std::fabs(glm::dot(ls.target - a, n)) > 1e-3f) continue;
            const Vec3 q = ls.target - glm::dot(ls.target - a, n) * n;
            const float e0 = glm::dot(glm::cross(b - a, q - a), n), e1 = glm::dot(glm::cross(c - b, q - b), n),
                        e2 = glm::dot(glm::cross(a - c, q - c), n);
            if (!(e0 >= 0 && e1 >= 0 && e2 >= 0)) continue;
            CHECK(lights.pdfArea(prim, p, q, n) == doctest::Approx(ls.pdf).epsilon(2e-3));
            ++checked;
            break;
        }
    }
    CHECK(checked > 2000);
}

// Chi-square of n picks from p against tree.pmf over its `lights` lights.
void checkPicks(const LightTree& tree, size_t lights, const Vec3& p, Rng& rng) {
    const int n = 400000;
    std::vector<double> expected(lights);
    for (uint32_t i = 0; i < expected.size(); ++i) expected[i] = double(n) * tree.pmf(p, i);
    std::vector<int> counts(expected.size(), 0);
    int failed = 0;
    for (int k = 0; k < n; ++k) {
        uint32_t light;
        float pmf;
        if (tree.sample(p, rng.next1D(), light, pmf)) {
            ++counts[light];
            CHECK(pmf == tree.pmf(p, light));
        } else {
            ++failed;
        }
    }
    CHECK(failed == 0);
    // Bins of expected count >= 20; the rest pooled into one.
    double chi2 = 0.0, pooledE = 0.0, pooledO = 0.0;
    int bins = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
        if (expected[i] == 0.0) {
            CHECK(counts[i] == 0);  // a light the tree never picks from p
            continue;
        }
        if (expected[i] < 20.0) {
            pooledE += expected[i];
            pooledO += counts[i];
            continue;
        }
        chi2 += (counts[i] - expected[i]) * (counts[i] - expected[i]) / expected[i];
        ++bins;
    }
    if (pooledE > 0.0) {
        chi2 += (pooledO - pooledE) * (pooledO - pooledE) / pooledE;
        ++bins;
    }
    const double dof = bins - 1;
    // Wilson-Hilferty: the chi-square quantile 1 - 1e-4 is about dof (1 - 2/(9 dof) + 3.72 sqrt(2/(9 dof)))^3.
    const double limit = dof * std::pow(1.0 - 2.0 / (9.0 * dof) + 3.72 * std::sqrt(2.0 / (9.0 * dof)), 3.0);
    INFO("chi2 " << chi2 << " over " << dof << " degrees of freedom, limit " << limit);
    CHECK(bins > 20);
    CHECK(chi2 < limit);
}

TEST_CASE("light tree: picks follow the probabilities (chi-square)") {
    const Scene s = scatteredLights(60, 17);
    const LightTree tree(boundsOf(s));
    Rng rng(19, 0, 0);
    for (const Vec3& p : {Vec3(0.0f), Vec3(4.0f, -4.0f, 2.0f), Vec3(-7.0f, 1.0f, 0.5f)}) checkPicks(tree, s.triangles.size(), p, rng);
    // A flat panel of 8 x 8 squares of varied power, facing -z: the tree's leaves are
    // clusters chosen among by power (a cluster radius of 2 holds a quarter of the panel).
    std::vector<LightBounds> panel;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int half = 0; half < 2; ++half) {
                LightBounds b;
                b.lo = Vec3(0.5f * i, 0.5f * j, 1.0f);
                b.hi = b.lo + Vec3(0.5f, 0.5f, 0.0f);
                b.cone = LightCone::around(Vec3(0, 0, -1), 0.0f);
                b.area = 0.125f;
                b.power = 1.0f + float((i * 8 + j + half) % 5);
                panel.push_back(b);
            }
    const LightTree clustered(panel, 2.0f);
    CHECK(clustered.nodeCount() < panel.size());
    for (const Vec3& p : {Vec3(2.0f, 2.0f, 0.0f), Vec3(0.1f, 0.2f, 0.9f), Vec3(-3.0f, 1.0f, -2.0f)}) {
        double sum = 0.0;
        for (uint32_t i = 0; i < panel.size(); ++i) sum += clustered.pmf(p, i);
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-5));
        checkPicks(clustered, panel.size(), p, rng);
    }
}

// Irradiance at p (normal n) from a triangle of radiance Le facing p, entirely above p's
// horizon: Lambert's formula, (Le / 2) sum over edges of the angle times n . the edge's unit normal.
double triangleIrradiance(const DVec3& p, const DVec3& n, const DVec3 v[3], double Le) {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
        const DVec3 a = glm::normalize(v[i] - p), b = glm::normalize(v[(i + 1) % 3] - p);
        const DVec3 c = glm::cross(a, b);
        sum += std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) * glm::dot(n, c / glm::length(c));
    }
    return 0.5 * Le * std::fabs(sum);
}

struct Estimate {
    double mean, se;
};

// Irradiance at x (normal n) by 400000 light samples, without occlusion.
Estimate irradiance(const LightSet& lights, const Vec3& x, const Vec3& n, Rng& rng) {
    const int samples = 400000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < samples; ++i) {
        LightSample ls;
        double e = 0.0;
        if (lights.sample(x, rng.next1D(), Vec2(rng.next1D(), rng.next1D()), ls))
            e = double(average(ls.emitted)) * std::max(0.0f, glm::dot(ls.wi, n)) / ls.pdf;
        sum += e;
        sum2 += e * e;
    }
    const double mean = sum / samples;
    return {mean, std::sqrt(std::max(0.0, sum2 / samples - mean * mean) / samples)};
}

TEST_CASE("light tree: direct light from many emitters equals the exact sum over the lights") {
    // 800 small triangles above the plane z = 0, half facing down toward it and half away;
    // the irradiance at points of the plane, estimated by light sampling (no occlusion:
    // the scene has no other geometry), against Lambert's formula summed over the lights.
    Scene s;
    Material m;
    m.ke = Spectrum(1.0f);
    s.addMaterial(m);
    Rng rng(23, 0, 0);
    for (int i = 0; i < 800; ++i) {
        const Vec3 c = randomIn(rng, Vec3(-8.0f, -8.0f, 0.5f), Vec3(8.0f, 8.0f, 3.0f));
        const float size = 0.1f + 0.2f * rng.next1D();
        Vec3 p[3] = {c + size * Vec3(1, 0, 0.1f * rng.next1D()), c + size * Vec3(-0.5f, 0.87f, 0.1f * rng.next1D()),
                     c + size * Vec3(-0.5f, -0.87f, 0)};
        if (i % 2) std::swap(p[1], p[2]);  // faces up, away from the plane
        const auto v = uint32_t(s.positions.size());
        s.positions.insert(s.positions.end(), p, p + 3);
        s.addTriangle(Triangle{{v, v + 2, v + 1}});
    }
    const LightSet tree(s, LightSelection::Tree), power(s, LightSelection::Power);
    const DVec3 n(0, 0, 1);
    for (const Vec3& x : {Vec3(0.0f), Vec3(6.0f, -3.0f, 0.0f), Vec3(-7.5f, 7.5f, 0.0f)}) {
        double exact = 0.0;
        for (const Triangle& t : s.triangles) {
            const DVec3 v[3] = {DVec3(s.positions[t.v[0]]), DVec3(s.positions[t.v[1]]), DVec3(s.positions[t.v[2]])};
            if (glm::dot(glm::cross(v[1] - v[0], v[2] - v[0]), v[0] - DVec3(x)) < 0.0)  // front toward x
                exact += triangleIrradiance(DVec3(x), n, v, 1.0);
        }
        double se[2];
        int k = 0;
        for (const LightSet* lights : {&tree, &power}) {
            const Estimate e = irradiance(*lights, x, Vec3(n), rng);
            se[k] = e.se;
            INFO(lightSelectionName(lights->selection()) << ": " << e.mean << " +- " << e.se << " vs " << exact);
            CHECK(std::fabs(e.mean - exact) < 4.5 * e.se + 1e-6 * exact);
            ++k;
        }
        // Distance and orientation: the tree's estimate is the less noisy one.
        CHECK(se[0] < 0.7 * se[1]);
    }
}

TEST_CASE("light tree: with lights at infinity beside it, the same irradiance as by power") {
    // 200 scattered triangles and two point lights in the tree; a directional light and a
    // background outside it. No occlusion (no other geometry): the irradiance at a point
    // from every light, estimated with either selection, agrees.
    Scene s = scatteredLights(200, 29);
    s.directionalLights.push_back({glm::normalize(Vec3(0.3f, -1.0f, 0.2f)), Spectrum(0.7f)});
    s.background = Spectrum(0.05f);
    const LightSet tree(s, LightSelection::Tree), power(s, LightSelection::Power);
    REQUIRE(tree.selection() == LightSelection::Tree);
    CHECK(tree.pdfBackground(Vec3(0, 1, 0)) == doctest::Approx(power.pdfBackground(Vec3(0, 1, 0))).epsilon(1e-4));
    Rng rng(31, 0, 0);
    const Vec3 n(0, 1, 0);
    for (const Vec3& x : {Vec3(0.0f, -6.0f, 0.0f), Vec3(1.0f, 0.5f, -2.0f)}) {
        const Estimate a = irradiance(tree, x, n, rng), b = irradiance(power, x, n, rng);
        INFO("tree " << a.mean << " +- " << a.se << ", power " << b.mean << " +- " << b.se);
        CHECK(std::fabs(a.mean - b.mean) < 4.5 * std::sqrt(a.se * a.se + b.se * b.se));
    }
}

// 16 batches of `scene` with the tree against 16 of `reference` by power, pixel by pixel.
void checkTreeAgainstPower(const Scene& scene, const Scene& reference, const std::string& what) {
    test::RenderJob job;
    job.spp = 16;
    job.lightSelection = LightSelection::Tree;
    const test::MeanImage byTree = test::meanOfBatches(test::renderBatches(scene, job, 16));
    job.lightSelection = LightSelection::Power;
    job.seed = 1000;
    const test::MeanImage byPower = test::meanOfBatches(test::renderBatches(reference, job, 16));
    test::checkImagesAgree(byTree, byPower, what);
}

TEST_CASE("light tree: renders of many lights converge to those of the power selection (per pixel)") {
    // The hall with the tree against the same by power; the tessellated Cornell box with the
    // tree against the plain one (two triangles, by power).
    const Scene hall = test::builtinScene("many-lights", 24);
    checkTreeAgainstPower(hall, hall, "many-lights: tree vs power");
    checkTreeAgainstPower(test::builtinScene("cornell-tessellated", 24), test::builtinScene("cornell", 24),
                          "cornell-tessellated (tree) vs cornell (power)");
}

}  // namespace
}  // namespace rt
