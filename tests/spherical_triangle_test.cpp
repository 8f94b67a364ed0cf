// Triangle emitters sampled by solid angle (light/spherical_triangle.h, Arvo 1995) through
// LightSet: the directions against the density pdfArea reports (chi-square), that density's
// integral over the sphere, sample/pdfArea agreement, the irradiance from a triangle against
// Lambert's polygon formula, the fallback to area sampling, and no NaN from degenerate
// triangles. Configurations near, far, grazing and of large solid angle.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <iterator>

#include "core/frame.h"
#include "core/rng.h"
#include "light/light_set.h"
#include "light/spherical_triangle.h"
#include "scene/surface.h"
#include "tests/chi_square.h"

namespace rt {
namespace {

constexpr int kSamples = 200000;
constexpr double kAlpha = 0.01;  // chance that a correct sampler fails any chi-square test here

// The emitter of light_test.cpp: (-1,-1,1), (0,1,1), (1,-1,1) at z = 1, facing -z.
const Vec3 kCorners[3] = {Vec3(-1, -1, 1), Vec3(0, 1, 1), Vec3(1, -1, 1)};

Scene oneTriangle(const Vec3& a, const Vec3& b, const Vec3& c, bool twoSided = false) {
    Scene s;
    Material light;
    light.ke = Spectrum(1.0f);
    light.twoSidedEmission = twoSided;
    s.addMaterial(light);
    s.positions = {a, b, c};
    Triangle t{{0, 1, 2}};
    t.material = 0;
    s.triangles.push_back(t);  // not addTriangle: slivers must stay in
    return s;
}

struct Config {
    const char* name;
    Vec3 p;
    bool spherical;  // whether the solid angle lies in the spherically sampled range
};

const Config kConfigs[] = {
    {"near", Vec3(0.2f, 0.1f, 0.6f), true},
    {"far", Vec3(0.0f, 0.0f, -20.0f), true},
    {"grazing", Vec3(0.0f, -3.0f, 0.9f), true},
    {"large solid angle", Vec3(0.0f, -0.3f, 0.97f), true},
    {"very far (area sampling)", Vec3(0.0f, 0.0f, -100.0f), false},
    {"almost on the light (area sampling)", Vec3(0.0f, -0.3f, 0.9995f), false},
};

// Where the ray from p along w meets triangle (a, b, c), in double, and its barycentrics;
// false if it misses by more than `slack` (in barycentric units).
bool hitTriangle(const Vec3& p, const Vec3& w, const Vec3& a, const Vec3& b, const Vec3& c, DVec3& x, DVec3& bary,
                 double slack = 0.0) {
    const DVec3 o(p), d(w), A(a), B(b), C(c);
    const DVec3 e1 = B - A, e2 = C - A, s = glm::cross(d, e2);
    const double det = glm::dot(e1, s);
    if (det == 0.0) return false;
    const DVec3 t0 = o - A;
    const double u = glm::dot(t0, s) / det;
    const DVec3 qv = glm::cross(t0, e1);
    const double v = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
    if (u < -slack || v < -slack || u + v > 1.0 + slack || t <= 0.0) return false;
    x = o + t * d;
    bary = DVec3(1.0 - u - v, u, v);
    return true;
}

// Solid angle in double (Van Oosterom & Strackee 1983), the reference for the float one.
double solidAngleD(const Vec3& p, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    const DVec3 a = DVec3(p0) - DVec3(p), b = DVec3(p1) - DVec3(p), c = DVec3(p2) - DVec3(p);
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::fabs(std::atan2(num, den));
}

// Irradiance at p (normal np) from triangle corners of radiance L, all above p's horizon:
// Lambert's formula E = L/2 sum_i Theta_i (Gamma_i . np), Theta_i the angle between
// corners i and i+1 as seen from p, Gamma_i the unit normal of their great circle.
double lambertIrradiance(const Vec3& p, const Vec3& np, const Vec3 corners[3], double L) {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
        const DVec3 u = glm::normalize(DVec3(corners[i]) - DVec3(p));
        const DVec3 v = glm::normalize(DVec3(corners[(i + 1) % 3]) - DVec3(p));
        const DVec3 g = glm::cross(u, v);
        sum += std::atan2(glm::length(g), glm::dot(u, v)) * glm::dot(glm::normalize(g), DVec3(np));
    }
    return 0.5 * L * std::fabs(sum);
}

Vec2 next2D(Rng& rng) {
    const float x = rng.next1D();
    return Vec2(x, rng.next1D());
}

TEST_CASE("spherical triangle: float solid angle matches double, and picks the sampling regime") {
    for (const Config& c : kConfigs) {
        INFO(std::string(c.name));
        const float omega = triangleSolidAngle(c.p, kCorners[0], kCorners[1], kCorners[2]);
        const double exact = solidAngleD(c.p, kCorners[0], kCorners[1], kCorners[2]);
        CHECK(omega == doctest::Approx(exact).epsilon(1e-5));
        CHECK(useSphericalSampling(omega) == c.spherical);
    }
    // The octant: pi / 2, whichever way round.
    CHECK(triangleSolidAngle(Vec3(0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)) ==
          doctest::Approx(kPi / 2).epsilon(1e-6));
    CHECK(triangleSolidAngle(Vec3(0.0f), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)) ==
          doctest::Approx(kPi / 2).epsilon(1e-6));
}

// The triangle cut into k x k similar sub-triangles: (i, j) upright for i + j <= k - 1 and
// upside down for i + j <= k - 2, over the barycentrics (b1, b2) of corners 1 and 2. Cell
// index flip k^2 + i k + j (unused indices expect nothing and get nothing); one more cell
// for samples refused.
constexpr int kGrid = 8;
constexpr int kCells = 2 * kGrid * kGrid;

int cellIndex(int i, int j, bool upsideDown) { return (upsideDown ? kGrid * kGrid : 0) + i * kGrid + j; }

int cellOf(const DVec3& bary) {
    const double b1 = std::clamp(bary.y, 0.0, 1.0) * kGrid, b2 = std::clamp(bary.z, 0.0, 1.0) * kGrid;
    const int i = std::min(int(b1), kGrid - 1);
    const int j = std::min(int(b2), kGrid - 1 - i);
    return cellIndex(i, j, i + j < kGrid - 1 && (b1 - i) + (b2 - j) > 1.0);
}

// Corners of the sub-triangle (i, j) of triangle t split n x n.
std::array<DVec3, 3> subTriangle(const std::array<DVec3, 3>& t, int n, int i, int j, bool upsideDown) {
    const auto at = [&](double b1, double b2) { return (1.0 - b1 - b2) * t[0] + b1 * t[1] + b2 * t[2]; };
    const double h = 1.0 / n;
    if (!upsideDown) return {at(i * h, j * h), at((i + 1) * h, j * h), at(i * h, (j + 1) * h)};
    return {at((i + 1) * h, (j + 1) * h), at(i * h, (j + 1) * h), at((i + 1) * h, j * h)};
}

// Calls f(i, j, upsideDown) for every sub-triangle of an n x n split.
template <class F>
void forEachSubTriangle(int n, const F& f) {
    for (int i = 0; i < n; ++i)
        for (int j = 0; i + j < n; ++j) {
            f(i, j, false);
            if (i + j < n - 1) f(i, j, true);
        }
}

double solidAngleD(const DVec3& p, const std::array<DVec3, 3>& t) {
    const DVec3 a = t[0] - p, b = t[1] - p, c = t[2] - p;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b - a, c - a));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::fabs(std::atan2(num, den));
}

// The probability of every cell under density pdfW(point on the triangle), summed over an
// 8 x 8 split of the cell: perSolidAngle, pdfW(centre) x the piece's solid angle (exact for
// a density constant in solid angle); else pdfW(centre) x cos / d^2 at the centre x the
// piece's area (exact for a density constant in area, d^2 / (cos A)). The refused-sample
// cell gets the rest.
template <class PdfW>
std::vector<double> cellProbabilities(const Vec3& p, const Vec3 c[3], const PdfW& pdfW, bool perSolidAngle = true) {
    const DVec3 normal = glm::normalize(glm::cross(DVec3(c[1]) - DVec3(c[0]), DVec3(c[2]) - DVec3(c[0])));
    const std::array<DVec3, 3> t = {DVec3(c[0]), DVec3(c[1]), DVec3(c[2])};
    std::vector<double> prob(kCells + 1, 0.0);
    forEachSubTriangle(kGrid, [&](int i, int j, bool flip) {
        const std::array<DVec3, 3> cell = subTriangle(t, kGrid, i, j, flip);
        forEachSubTriangle(8, [&](int a, int b, bool g) {
            const std::array<DVec3, 3> piece = subTriangle(cell, 8, a, b, g);
            const DVec3 centre = (piece[0] + piece[1] + piece[2]) / 3.0, d = centre - DVec3(p);
            const double measure =
                perSolidAngle ? solidAngleD(DVec3(p), piece)
                              : 0.5 * glm::length(glm::cross(piece[1] - piece[0], piece[2] - piece[0])) *
                                    std::fabs(glm::dot(normal, d)) / std::pow(glm::dot(d, d), 1.5);
            prob[size_t(cellIndex(i, j, flip))] += double(pdfW(Vec3(centre))) * measure;
        });
    });
    double sum = 0.0;
    for (int k = 0; k < kCells; ++k) sum += prob[size_t(k)];
    prob[kCells] = std::fmax(1e-12, 1.0 - sum);
    return prob;
}

TEST_CASE("spherical triangle: points land on the triangle as pdfArea says (chi-square over sub-triangles)") {
    // Exact cells: sub-triangles of the emitter, each expecting the integral of the density
    // over its solid angle. Unlike a histogram of directions it resolves slivers and
    // grazing views, where a cubature over (cos theta, phi) cells misses thin regions.
    // Both modes that sample spherically: SolidAngle wherever stable, Adaptive only where
    // the solid angle is large (here: near, large; the others by area).
    const double alpha = rt::test::sidakAlpha(kAlpha, 2 * 2 * int(std::size(kConfigs)));
    const Scene s = oneTriangle(kCorners[0], kCorners[1], kCorners[2]);
    const Vec3 n = glm::normalize(glm::cross(kCorners[1] - kCorners[0], kCorners[2] - kCorners[0]));
    uint64_t stream = 0;
    for (const TriangleSampling mode : {TriangleSampling::SolidAngle, TriangleSampling::Adaptive})
    for (const Config& config : kConfigs) {
        const LightSet lights(s, LightSelection::Power, mode);
        Config c = config;
        INFO(std::string(c.name) << (mode == TriangleSampling::Adaptive ? ", adaptive" : ", solid angle"));
        if (mode == TriangleSampling::Adaptive) {
            c.spherical = lights.sphericalSolidAngle(0, c.p) > 0.0f;
            CHECK(c.spherical == (&config == &kConfigs[0] || &config == &kConfigs[3]));
        } else {
            CHECK(c.spherical == (lights.sphericalSolidAngle(0, c.p) > 0.0f));
        }
        std::vector<double> observed(kCells + 1, 0.0);
        Rng rng(31, ++stream, 0);
        int mismatched = 0, checked = 0;
        for (int i = 0; i < kSamples; ++i) {
            LightSample ls;
            if (!lights.sample(c.p, rng.next1D(), next2D(rng), ls)) {
                observed[kCells] += 1.0;
                continue;
            }
            DVec3 x, b;
            REQUIRE(hitTriangle(c.p, ls.wi, kCorners[0], kCorners[1], kCorners[2], x, b, 1e-5));
            observed[size_t(cellOf(b))] += 1.0;
            // Sample/pdf consistency: the density a BSDF-sampled hit at that point gets.
            if (i < 2000) {
                ++checked;
                const float pdfHit = lights.pdfArea(0, c.p, Vec3(x), n);
                const bool same = c.spherical ? pdfHit == ls.pdf : std::fabs(pdfHit - ls.pdf) <= 1e-4f * ls.pdf;
                mismatched += !same;
            }
        }
        CHECK(checked > 1900);
        CHECK(mismatched == 0);
        std::vector<double> expected =
            cellProbabilities(c.p, kCorners, [&](const Vec3& x) { return lights.pdfArea(0, c.p, x, n); }, c.spherical);
        double total = 0.0;
        for (int k = 0; k < kCells; ++k) total += expected[size_t(k)];
        CHECK(total == doctest::Approx(1.0).epsilon(c.spherical ? 1e-5 : 1e-3));
        for (double& e : expected) e *= kSamples;
        const auto result = rt::test::chiSquare(observed, expected);
        CHECK_MESSAGE(result.passes(alpha), result.describe());
    }
}

TEST_CASE("spherical triangle: directions match pdfArea (chi-square over the sphere), which integrates to one") {
    // SphericalHistogram's cells around the direction to the centroid, where its cubature
    // resolves the triangle's sides (not for the grazing and nearly-on-the-light views,
    // whose thin slivers of directions fall between its nodes; the test above covers them).
    const double alpha = rt::test::sidakAlpha(kAlpha, 2 * int(std::size(kConfigs)));
    const Scene s = oneTriangle(kCorners[0], kCorners[1], kCorners[2]);
    const LightSet lights(s, LightSelection::Power, TriangleSampling::SolidAngle);
    const Vec3 n(0, 0, -1);
    uint64_t stream = 0;
    for (const Config& c : {kConfigs[0], kConfigs[1], kConfigs[3]}) {
        INFO(std::string(c.name));
        const Vec3 axis = glm::normalize((kCorners[0] + kCorners[1] + kCorners[2]) / 3.0f - c.p);
        double cap = 0.0;
        for (const Vec3& v : kCorners) cap = std::fmax(cap, 1.0 - glm::dot(DVec3(axis), glm::normalize(DVec3(v - c.p))));
        rt::test::SphericalHistogram histogram(Frame(axis), 16, 32, std::fmin(2.0, 1.25 * cap));
        Rng rng(21, ++stream, 0);
        for (int i = 0; i < kSamples; ++i) {
            LightSample ls;
            if (lights.sample(c.p, rng.next1D(), next2D(rng), ls)) histogram.add(ls.wi);
            else histogram.addOther();
        }
        const auto pdfW = [&](const Vec3& w) -> float {
            DVec3 x, b;
            if (!hitTriangle(c.p, w, kCorners[0], kCorners[1], kCorners[2], x, b)) return 0.0f;
            return lights.pdfArea(0, c.p, Vec3(x), n);
        };
        double integral = 0.0;
        const auto result = histogram.test(pdfW, &integral);
        CHECK_MESSAGE(result.passes(alpha), result.describe());
        // The cubature's error at the triangle's sides (a step in the density) is what
        // limits this, not the density.
        CHECK(integral == doctest::Approx(1.0).epsilon(2e-3));
    }
}

TEST_CASE("spherical triangle: the density integrates to one over the sphere (brute force)") {
    // Independent of the histogram's cubature: E[4 pi pdf(w)] over uniform directions w.
    const Scene s = oneTriangle(kCorners[0], kCorners[1], kCorners[2]);
    const LightSet lights(s, LightSelection::Power, TriangleSampling::SolidAngle);
    for (const Config& c : {kConfigs[0], kConfigs[3]}) {
        INFO(std::string(c.name));
        Rng rng(23, 0, 0);
        const int n = 400000;
        double sum = 0.0, sum2 = 0.0;
        for (int i = 0; i < n; ++i) {
            const Vec2 u = next2D(rng);
            const double z = 1.0 - 2.0 * u.x, r = std::sqrt(std::fmax(0.0, 1.0 - z * z)), phi = 2.0 * 3.14159265358979 * u.y;
            const Vec3 w(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
            DVec3 x, b;
            const double f = hitTriangle(c.p, w, kCorners[0], kCorners[1], kCorners[2], x, b)
                                 ? 4.0 * 3.14159265358979 * lights.pdfArea(0, c.p, Vec3(x), Vec3(0, 0, -1))
                                 : 0.0;
            sum += f;
            sum2 += f * f;
        }
        const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
        INFO(mean << " +- " << se);
        CHECK(std::fabs(mean - 1.0) < 5.0 * se);
        CHECK(se < 0.01);
    }
}

TEST_CASE("spherical triangle: irradiance from a triangle emitter is Lambert's polygon formula") {
    // E = L/2 sum of edge terms, for receivers whose horizon the light lies above; the
    // estimator's mean within 5 standard errors (from the sample variance).
    const Scene s = oneTriangle(kCorners[0], kCorners[1], kCorners[2]);
    const LightSet lights(s, LightSelection::Power, TriangleSampling::SolidAngle),
        byArea(s, LightSelection::Power, TriangleSampling::Area);
    const Vec3 up(0, 0, 1);
    for (size_t config = 0; config < std::size(kConfigs); ++config) {
        const Config& c = kConfigs[config];
        INFO(std::string(c.name));
        const double exact = lambertIrradiance(c.p, up, kCorners, 1.0);
        double variance[2];
        for (int k = 0; k < 2; ++k) {
            const LightSet& set = k == 0 ? lights : byArea;
            Rng rng(25, uint64_t(k), 0);
            const int n = 100000;
            double sum = 0.0, sum2 = 0.0;
            for (int i = 0; i < n; ++i) {
                LightSample ls;
                double f = 0.0;
                if (set.sample(c.p, rng.next1D(), next2D(rng), ls))
                    f = double(ls.emitted.x) * std::fmax(0.0f, glm::dot(up, ls.wi)) / ls.pdf;
                CHECK(std::isfinite(f));
                sum += f;
                sum2 += f * f;
            }
            const double mean = sum / n;
            variance[k] = std::fmax(0.0, sum2 / n - mean * mean);
            const double se = std::sqrt(variance[k] / n);
            INFO((k == 0 ? "solid angle: " : "area: ") << mean << " +- " << se << " vs " << exact);
            CHECK(std::fabs(mean - exact) < 5.0 * se + 1e-6 * exact);
        }
        MESSAGE(c.name << ": variance of the irradiance estimate, solid angle / area sampling = "
                       << variance[0] / variance[1]);
        // Near the light, uniform solid angle leaves only the receiver's cosine to vary.
        if (config == 0 || config == 3) CHECK(variance[0] < 0.5 * variance[1]);
    }
}

TEST_CASE("spherical triangle: degenerate and sliver triangles never give NaN") {
    struct Case {
        const char* name;
        Vec3 a, b, c, p;
    };
    const Case cases[] = {
        {"sliver", Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(1, 1e-3f, 1), Vec3(1, -0.2f, 0.5f)},
        {"needle", Vec3(0, 0, 1), Vec3(1e-4f, 0, 1), Vec3(0, 3, 1), Vec3(0, 1, 0.9f)},
        {"collinear", Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(2, 0, 1), Vec3(0.5f, 0.5f, 0)},
        {"point in the plane", Vec3(-1, -1, 1), Vec3(0, 1, 1), Vec3(1, -1, 1), Vec3(5, 0, 1)},
        {"point on the light", Vec3(-1, -1, 1), Vec3(0, 1, 1), Vec3(1, -1, 1), Vec3(0, -0.3f, 1)},
        {"point at a corner", Vec3(-1, -1, 1), Vec3(0, 1, 1), Vec3(1, -1, 1), Vec3(-1, -1, 1)},
        {"one corner twice", Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(0, 0, 0)},
    };
    for (const Case& k : cases) {
        INFO(std::string(k.name));
        const Scene s = oneTriangle(k.a, k.b, k.c, true);
        const float omega = triangleSolidAngle(k.p, k.a, k.b, k.c);
        CHECK(std::isfinite(omega));
        CHECK(omega >= 0.0f);
        Rng rng(27, 0, 0);
        for (int i = 0; i < 2000; ++i) {
            const Vec2 u = i < 9 ? Vec2(0.5f * float(i % 3), 0.5f * float(i / 3)) * 0x1.fffffep-1f : next2D(rng);
            Vec3 b;
            if (sampleSphericalTriangle(k.p, k.a, k.b, k.c, omega, u, b)) {
                CHECK(isFinite(b));
                CHECK(b.x + b.y + b.z == doctest::Approx(1.0f));
            }
            if (primitiveArea(s, 0) > 0.0f) {
                const LightSet lights(s, LightSelection::Power, TriangleSampling::SolidAngle);
                LightSample ls;
                if (lights.sample(k.p, 0.5f, u, ls)) {
                    CHECK(std::isfinite(ls.pdf));
                    CHECK(ls.pdf > 0.0f);
                    CHECK(isFinite(ls.wi));
                    CHECK(std::isfinite(lights.pdfArea(0, k.p, ls.target, glm::normalize(glm::cross(k.b - k.a, k.c - k.a)))));
                }
            }
        }
    }
}

TEST_CASE("spherical triangle: slivers seen from near are still uniform in solid angle") {
    // Thin triangles (an angle of about 0.1 degree; a side 1e-4 of the others) spanning
    // much of the view, sampled directly: cells expect their share of the exact solid angle.
    struct Sliver {
        Vec3 c[3];
        Vec3 p;
    };
    const Sliver slivers[] = {{{Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(1, 2e-3f, 1)}, Vec3(1, -0.2f, 0.5f)},
                              {{Vec3(0, 0, 1), Vec3(0, 3, 1), Vec3(1e-2f, 0, 1)}, Vec3(0, 1, 0.99f)}};
    uint64_t stream = 0;
    for (const Sliver& k : slivers) {
        const double omega = solidAngleD(DVec3(k.p), {DVec3(k.c[0]), DVec3(k.c[1]), DVec3(k.c[2])});
        CAPTURE(omega);
        REQUIRE(useSphericalSampling(triangleSolidAngle(k.p, k.c[0], k.c[1], k.c[2])));
        std::vector<double> observed(kCells + 1, 0.0);
        Rng rng(29, ++stream, 0);
        for (int i = 0; i < kSamples; ++i) {
            Vec3 bary;
            if (sampleSphericalTriangle(k.p, k.c[0], k.c[1], k.c[2], triangleSolidAngle(k.p, k.c[0], k.c[1], k.c[2]), next2D(rng), bary))
                observed[size_t(cellOf(DVec3(bary)))] += 1.0;
            else
                observed[kCells] += 1.0;
        }
        std::vector<double> expected = cellProbabilities(k.p, k.c, [&](const Vec3&) { return float(1.0 / omega); });
        for (double& e : expected) e *= kSamples;
        const auto result = rt::test::chiSquare(observed, expected);
        CHECK_MESSAGE(result.passes(rt::test::sidakAlpha(kAlpha, 2)), result.describe());
    }
}

}  // namespace
}  // namespace rt
