// Numerical stability (issue 6): the cheapest versions of bench/stability's cases
// (bench/stability_cases.h: analytic answers, references in double, exact twins), and
// the self-intersection, offset and counter tests. Fixed seeds; tolerances of 5
// standard errors from the measured spread.
#include <doctest/doctest.h>

#include "accel/accel.h"
#include "accel/sphere_test.h"
#include "bench/stability_cases.h"
#include "core/rng.h"
#include "core/spawn.h"
#include "platform/threads.h"
#include "scene/recenter.h"
#include "scene/surface.h"

namespace rt {
namespace {

using namespace stability;

void checkRow(const Row& row) {
    INFO(row.name << " (" << row.reference << "): expected " << row.cmp.expected << ", measured " << row.cmp.measured
                  << ", worst " << row.cmp.worstWhere << "; dropped " << row.dropped << ", saturated " << row.saturated
                  << ", capped " << row.capped << " (expected " << row.cappedExpected << "); " << row.note);
    CHECK(row.pass());
}

struct Threads {
    Threads() { platform::setThreadCount(2); }
};

// ---- Stiff cases ------------------------------------------------------------------------

TEST_CASE("stability: white furnace up to albedo 0.999, sphere and box") {
    const Threads threads;
    checkRow(furnaceCase(true, 0.99f, 8, 16));
    checkRow(furnaceCase(false, 0.99f, 8, 16));
    checkRow(furnaceCase(true, 0.999f, 4, 16));
    checkRow(furnaceCase(false, 0.999f, 4, 16));
}

TEST_CASE("stability: the length cap's bias on the albedo-0.999 furnace is below 0.1%") {
    const Threads threads;
    // Roulette off: every path is the deterministic sum to the cap, and every one is capped.
    const Row cap = furnaceCapCase(0.999f, 2, 1);
    checkRow(cap);
    CHECK(std::pow(0.999, double(kMaxPathSegments)) < 1e-3);
    // Roulette after 7000 segments: the whole estimator, unbiased to well within 0.1%.
    const Row tail = furnaceMinDepthCase(0.999f, 7000, 4, 4);
    checkRow(tail);
    CHECK(5.0 * tail.cmp.standardError < 1e-3 * tail.cmp.expected);  // the check has that power
}

TEST_CASE("stability: Phong up to n = 1e5: albedo ks at normal incidence, glossy furnace") {
    const Threads threads;
    checkRow(phongAlbedoCase(1e5f, 8, 512));
    checkRow(glossyFurnaceCase(0.0f, 0.9f, 1e5f, 8, 32, 20000));
    checkRow(glossyFurnaceCase(0.45f, 0.45f, 1e3f, 8, 32, 20000));
}

TEST_CASE("stability: closed box of 0.99 mirrors, with and without roulette") {
    const Threads threads;
    checkRow(mirrorBoxCase(true, 16, 16));
    checkRow(mirrorBoxCase(false, 8, 2));
}

TEST_CASE("stability: camera inside a glass sphere: TIR rays end at the cap, the rest see n^2 Lb") {
    const Threads threads;
    const Row row = glassCase(6, 1);
    checkRow(row);
    CHECK(row.capped > 0);  // the camera does see trapped directions
}

// ---- Extreme scales, places and lights --------------------------------------------------

TEST_CASE("stability: cornell-area-spheres scaled by 1e-4 and 1e4 equals its unscaled twin") {
    const Threads threads;
    RenderSpec spec;
    spec.spp = 8;
    const Image twin = renderImage(builtinScene("cornell-area-spheres", 24), spec);
    checkRow(scaledCornellCase("cornell-area-spheres", 1e-4, twin, 24, 8));
    checkRow(scaledCornellCase("cornell-area-spheres", 1e4, twin, 24, 8));
}

TEST_CASE("stability: a light of area 2.5e-9 with the normal power equals its 1e-4 twin") {
    const Threads threads;
    checkRow(tinyLightCase(24, 16));
}

TEST_CASE("stability: far from the origin the image equals its twin at the origin") {
    // At 1e5 a float ulp is 0.0078: the 0.02-thick light box would be 2.5 ulps thick
    // while robust offsets are ~5 ulps, and light leaked onto the ceiling around it (+2%
    // there, 9 standard errors). The renderer works near the camera (scene/recenter.h).
    const Threads threads;
    checkRow(translatedCornellCase("cornell-area-diffuse", 1e5, 48, 64));
}

TEST_CASE("the render origin: the camera inside the scene's box, else the box's nearest point") {
    Scene far = transformed(builtinScene("cornell-area-diffuse", 8), 1.0, DVec3(1e5, -1e5, 1e5));
    far.pointLights.push_back({far.camera.eye + Vec3(0.5f, 0.25f, 1.0f), Spectrum(1.0f)});
    const Scene original = far;
    // The small Cornell set's camera is outside its box, in front of the open side.
    Vec3 lo(kInfinity), hi(-kInfinity);
    for (const Vec3& p : far.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const Vec3 expected = glm::clamp(far.camera.eye, lo, hi);
    const Vec3 origin = moveToRenderOrigin(far);
    CHECK(origin == expected);
    CHECK(origin != original.camera.eye);
    // Near the origin each coordinate moved exactly (Sterbenz): nothing is lost.
    for (size_t i = 0; i < far.positions.size(); ++i) CHECK(far.positions[i] + origin == original.positions[i]);
    for (size_t i = 0; i < far.spheres.size(); ++i) CHECK(far.spheres[i].center + origin == original.spheres[i].center);
    CHECK(far.pointLights[0].position + origin == original.pointLights[0].position);
    CHECK(far.camera.eye + origin == original.camera.eye);
    CHECK(far.camera.forward == original.camera.forward);
    CHECK(maxComponent(glm::abs(far.camera.eye)) < 10.0f);
    // A camera inside the box becomes the origin; moving again changes nothing.
    Scene inside = original;
    inside.camera.eye = 0.5f * (lo + hi);
    CHECK(moveToRenderOrigin(inside) == 0.5f * (lo + hi));
    CHECK(inside.camera.eye == Vec3(0.0f));
    CHECK(moveToRenderOrigin(inside) == Vec3(0.0f));
}

// ---- Degenerate geometry, grazing rays -----------------------------------------------------

TEST_CASE("stability: furnaces of slivers, needles, duplicate and zero-area triangles") {
    const Threads threads;
    for (FaceMesh mesh : {FaceMesh::Strips, FaceMesh::Fan, FaceMesh::Degenerate}) checkRow(degenerateCase(mesh, 8, 32));
}

TEST_CASE("stability: coplanar overlapping emitters are counted once") {
    // Two overlapping coplanar emitters (cut along different diagonals, so not exact
    // duplicates) where rays see one surface: light sampling counted both (pt-mis +22%,
    // pt-bsdf right) until LightSet gave each overlapped point one owner.
    const Threads threads;
    checkRow(degenerateCase(FaceMesh::Coplanar, 16, 32));
}

TEST_CASE("stability: a huge plane at z = 0 and z = 0.37 seen at grazing angles") {
    const Threads threads;
    for (float z : {0.0f, 0.37f})
        for (float fov : {20.0f, 0.01f}) checkRow(grazingPlaneCase(z, fov, 16, 16));
    checkRow(grazingPlaneCase(0.0f, 0.01f, 16, 16, true));
}

TEST_CASE("stability: every built-in scene renders without NaN/Inf or saturated samples") {
    const Threads threads;
    checkRow(builtinScenesCase(16, 2));
}

TEST_CASE("stability: a dim scene (Le 1e-9) is not rounded to black by the film") {
    // Rounding each sample to the nearest 2^-24 made samples of 1e-8 zero (77% too dark);
    // the film's rounding is dithered, unbiased (render/film.h).
    const Threads threads;
    checkRow(radianceScaleCase(1e-9f, 4, 16));
}

// ---- Ray origins on surfaces ---------------------------------------------------------------

Vec3 randomDirection(Rng& rng) {
    const float a = rng.next1D();
    return sampleUniformSphere(Vec2(a, rng.next1D()));
}

// 10^x with x uniform in [lo, hi].
float logUniform(Rng& rng, float lo, float hi) { return std::pow(10.0f, lo + (hi - lo) * rng.next1D()); }

// A direction on w's side of the plane with normal n, at an angle to the plane of 1e-1 to
// 1e-6 radians (grazing) or anywhere.
Vec3 leavingDirection(Rng& rng, const Vec3& n, bool grazing) {
    Vec3 w = randomDirection(rng);
    if (grazing) {
        const Vec3 tangent = glm::normalize(w - glm::dot(w, n) * n);
        w = glm::normalize(tangent + logUniform(rng, -6.0f, -1.0f) * n);
    } else if (glm::dot(w, n) < 0.0f) {
        w = -w;
    }
    return w;
}

enum class TriangleShape { Generic, AxisAligned, Sliver, Long };

// A triangle of log-uniform size around a centre of log-uniform coordinates in
// 1e-8..1e8 (or the origin); AxisAligned lies in a plane z = centre.z (often z = 0).
std::array<Vec3, 3> randomTriangle(Rng& rng, TriangleShape shape) {
    Vec3 c(0.0f);
    if (rng.next1D() < 0.7f)
        for (int i = 0; i < 3; ++i) c[i] = (rng.next1D() < 0.5f ? -1.0f : 1.0f) * logUniform(rng, -8.0f, 8.0f);
    const float scale = std::fmax(maxComponent(glm::abs(c)), 1e-8f);
    const float size = c == Vec3(0.0f) ? logUniform(rng, -8.0f, 8.0f) : scale * logUniform(rng, -4.0f, 1.0f);
    std::array<Vec3, 3> p;
    for (Vec3& v : p) v = c + size * randomDirection(rng);
    if (shape == TriangleShape::AxisAligned) p[0].z = p[1].z = p[2].z = c.z;
    if (shape == TriangleShape::Sliver) p[2] = p[0] + rng.next1D() * (p[1] - p[0]) + 1e-3f * size * randomDirection(rng);
    if (shape == TriangleShape::Long) p[1] = p[0] + 1e4f * (p[1] - p[0]);
    return p;
}

// Spawns rays from points where rays hit random triangles and counts those that find the
// triangle again; `rays` counts those spawned.
long triangleSelfHits(TriangleShape shape, int triangles, uint64_t seed, long& rays) {
    Rng rng(seed, 0, 0);
    long selfHits = 0;
    rays = 0;
    for (int k = 0; k < triangles; ++k) {
        Scene scene;
        scene.addMaterial(Material{});
        const std::array<Vec3, 3> p = randomTriangle(rng, shape);
        scene.positions.assign(p.begin(), p.end());
        if (!scene.addTriangle(Triangle{{0, 1, 2}})) continue;
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        const float b1 = rng.next1D(), b2 = rng.next1D();
        const Vec2 b = sampleUniformTriangle(Vec2(b1, b2));
        const Vec3 target = (1.0f - b.x - b.y) * p[0] + b.x * p[1] + b.y * p[2];
        const Vec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
        const float size = glm::length(p[1] - p[0]);
        const Vec3 org = target + size * ((rng.next1D() < 0.5f ? 1.0f : -1.0f) * n + 0.5f * randomDirection(rng));
        const Ray camera{org, glm::normalize(target - org)};
        Hit hit;
        if (!accel->intersect(camera, hit)) continue;
        const SurfacePoint sp = surfaceAt(scene, camera, hit);
        for (int j = 0; j < 16; ++j) {
            const Vec3 w = leavingDirection(rng, glm::dot(sp.ng, camera.dir) < 0.0f ? sp.ng : -sp.ng, j < 8);
            const Ray ray{offsetRayOrigin(sp.p, sp.pError, sp.ng, w), w};
            Hit again;
            ++rays;
            selfHits += accel->intersect(ray, again) || accel->occluded(ray);
        }
    }
    return selfHits;
}

TEST_CASE("spawned rays never find the triangle they leave: generic and axis-aligned, 1e-8..1e8") {
    for (TriangleShape shape : {TriangleShape::Generic, TriangleShape::AxisAligned}) {
        long rays = 0;
        const long selfHits = triangleSelfHits(shape, 3000, 11 + int(shape), rays);
        INFO("shape " << int(shape) << ": " << selfHits << " of " << rays << " rays found their triangle again");
        CHECK(rays > 30000);
        CHECK(selfHits == 0);
    }
}

TEST_CASE("spawned rays never find the sliver or long triangle they leave") {
    // On a 1:1000 sliver or a 1e4-long triangle the error of the watertight test's t
    // (~u R^2 / (h cos)) is far larger than the point's own error: 8-20% of spawned rays
    // hit the triangle again (even at t of 0.1 triangle sizes) until hits within t's
    // conservative error bound were rejected (accel/triangle_test.h).
    for (TriangleShape shape : {TriangleShape::Sliver, TriangleShape::Long}) {
        long rays = 0;
        const long selfHits = triangleSelfHits(shape, 1000, 21 + int(shape), rays);
        INFO("shape " << int(shape) << ": " << selfHits << " of " << rays << " rays found their triangle again");
        CHECK(selfHits == 0);
    }
}

TEST_CASE("spawned rays leave spheres of radius 1e-8..1e8, centres up to 100 radii out") {
    Rng rng(31, 0, 0);
    long outward = 0, inwardWrong = 0, rays = 0;
    for (int k = 0; k < 3000; ++k) {
        const float r = logUniform(rng, -8.0f, 8.0f);
        const Vec3 c = rng.next1D() < 0.2f ? Vec3(0.0f) : r * logUniform(rng, -8.0f, 2.0f) * randomDirection(rng);
        Scene scene;
        scene.addMaterial(Material{});
        scene.spheres.push_back({c, r, 0});
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        const Vec3 org = c + 3.0f * r * randomDirection(rng);
        const Ray camera{org, glm::normalize(c + 0.9f * r * randomDirection(rng) - org)};
        Hit hit;
        if (!accel->intersect(camera, hit)) continue;
        const SurfacePoint sp = surfaceAt(scene, camera, hit);
        for (int j = 0; j < 8; ++j) {
            const bool out = j % 2 == 0;
            const Vec3 w = leavingDirection(rng, out ? sp.ng : -sp.ng, j < 4);
            const Ray ray{offsetRayOrigin(sp.p, sp.pError, sp.ng, w), w};
            Hit again;
            ++rays;
            const bool found = accel->intersect(ray, again);
            if (out) {
                outward += found;
            } else {
                // The far side, solved in double from the ray's own origin.
                const DVec3 f = DVec3(ray.org) - DVec3(c), d(w);
                const double b = glm::dot(f, d), disc = b * b - (glm::dot(f, f) - double(r) * r);
                const double chord = -b + std::sqrt(std::max(0.0, disc));
                // Found, on the way out (not the entry point again), not beyond the far side.
                // From an origin within its tolerance band, sphere_test.h measures the chord
                // from the surface point, 2 r cos: shorter than this one by up to the spawn
                // offset over the cosine at grazing angles (a tangential error), and a miss
                // when it is within the band: those rays, within ~1e-5 rad of the tangent
                // plane here, are left out (a limitation of the band, see the report).
                const double surfaceChord = -2.0 * double(r) * glm::dot(DVec3(w), DVec3(sp.ng));
                const double band = kSphereSurfaceTolerance * (maxComponent(glm::abs(c)) + r);
                const bool exiting = found && b + double(again.t) > 0.0;
                inwardWrong += surfaceChord > 2.0 * band && (!exiting || again.t > 1.001 * chord + 1e-6 * r);
            }
        }
    }
    INFO(outward << " outward rays hit the sphere again, " << inwardWrong << " inward rays missed the far side, of "
                 << rays);
    CHECK(rays > 20000);
    CHECK(outward == 0);
    CHECK(inwardWrong == 0);
}

TEST_CASE("shadow rays between two mutually visible points are never blocked") {
    // p on a triangle in the plane z = c (often 0), q on a triangle facing it from above at
    // a log-uniform height: from head-on to grazing. The height is at least 1e-5 of the
    // coordinates (~170 ulps): surfaces a few ulps apart cannot be told apart by offsets
    // that must exceed the points' own error (7 ulps of the coordinates, pbrt).
    // Any triangle shape: three random points are sometimes a sliver.
    Rng rng(41, 0, 0);
    long blocked = 0, rays = 0;
    for (int k = 0; k < 3000; ++k) {
        std::array<Vec3, 3> a = randomTriangle(rng, TriangleShape::AxisAligned);
        const float size = glm::length(a[1] - a[0]);
        const float height = std::fmax(size * logUniform(rng, -4.0f, 0.0f), 1e-5f * maxComponent(glm::abs(a[0])));
        const Vec3 shift = Vec3(0.0f, 0.0f, height) + size * 2.0f * Vec3(rng.next1D() - 0.5f, rng.next1D() - 0.5f, 0.0f);
        Scene scene;
        scene.addMaterial(Material{});
        scene.positions = {a[0], a[1], a[2], a[0] + shift, a[2] + shift, a[1] + shift};
        if (!scene.addTriangle(Triangle{{0, 1, 2}}) || !scene.addTriangle(Triangle{{3, 4, 5}})) continue;
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        // A surface point as the renderer makes it (surfaceAt, from the barycentrics of a hit).
        auto pointOn = [&](uint32_t tri) {
            const float u1 = rng.next1D(), u2 = rng.next1D();
            const Vec2 b = sampleUniformTriangle(Vec2(u1, u2));
            Hit hit;
            hit.prim = tri;
            hit.u = b.x;
            hit.v = b.y;
            return surfaceAt(scene, Ray{}, hit);
        };
        for (int j = 0; j < 8; ++j) {
            const SurfacePoint p = pointOn(0), q = pointOn(1);
            const Vec3 d = q.p - p.p;
            if (!(std::fabs(d.z) > 0.0f)) continue;
            const Vec3 org = offsetRayOrigin(p.p, p.pError, p.ng, d);
            const Vec3 target = offsetRayOrigin(q.p, q.pError, q.ng, -d);
            const float dist = glm::length(target - org);
            const Ray shadow{org, (target - org) / dist, dist * (1.0f - 1e-4f)};  // as path.cpp
            ++rays;
            blocked += accel->occluded(shadow);
        }
    }
    INFO(blocked << " of " << rays << " shadow rays were blocked");
    CHECK(rays > 20000);
    CHECK(blocked == 0);
}

TEST_CASE("the offset is a small multiple of the point's float error") {
    // Bounded by twice the interpolation's error bound (pbrt) plus twice the floor of 2 ulps
    // of the longest edge (surface.cpp), plus the final ulp step.
    Rng rng(51, 0, 0);
    int tested = 0;
    for (int k = 0; k < 20000; ++k) {
        const std::array<Vec3, 3> t = randomTriangle(rng, k % 2 ? TriangleShape::Generic : TriangleShape::AxisAligned);
        Scene scene;
        scene.addMaterial(Material{});
        scene.positions.assign(t.begin(), t.end());
        if (!scene.addTriangle(Triangle{{0, 1, 2}})) continue;
        const float u1 = rng.next1D(), u2 = rng.next1D();
        const Vec2 b = sampleUniformTriangle(Vec2(u1, u2));
        Hit hit;
        hit.prim = 0;
        hit.u = b.x;
        hit.v = b.y;
        const SurfacePoint sp = surfaceAt(scene, Ray{}, hit);
        const float b0 = 1.0f - b.x - b.y;
        const Vec3 interpolation = errorGamma(7) * (glm::abs(b0 * t[0]) + glm::abs(b.x * t[1]) + glm::abs(b.y * t[2]));
        const float edge = std::fmax(glm::length(t[1] - t[0]), std::fmax(glm::length(t[2] - t[1]), glm::length(t[0] - t[2])));
        const Vec3 w = leavingDirection(rng, sp.ng, false);
        const Vec3 po = offsetRayOrigin(sp.p, sp.pError, sp.ng, w);
        Vec3 ulp;
        for (int i = 0; i < 3; ++i) ulp[i] = std::nextafter(std::fabs(po[i]), kInfinity) - std::fabs(po[i]);
        const float allowed = 2.0f * glm::length(interpolation) + 2.0f * std::sqrt(3.0f) * errorGamma(2) * edge +
                              2.0f * glm::length(ulp);
        INFO("p " << sp.p.x << " " << sp.p.y << " " << sp.p.z << ", offset " << glm::length(po - sp.p)
                  << ", interpolation error " << glm::length(interpolation) << ", edge " << edge);
        REQUIRE(glm::length(po - sp.p) <= allowed);
        REQUIRE(glm::dot(po - sp.p, sp.ng) * glm::dot(w, sp.ng) > 0.0f);  // toward w's side
        ++tested;
    }
    CHECK(tested > 15000);
}

TEST_CASE("rays with NaN or infinite components find nothing") {
    Scene scene = furnaceBox(0.5f, 1.0f, 4);
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const float nan = std::nanf("");
    for (const Ray& ray : {Ray{Vec3(nan, 0, 0), Vec3(0, 0, 1)}, Ray{Vec3(0.0f), Vec3(0, nan, 1)},
                           Ray{Vec3(0.0f), Vec3(kInfinity, 0, 1)}, Ray{Vec3(kInfinity, 0, 0), Vec3(-1, 0, 0)},
                           Ray{Vec3(0.0f), Vec3(0, 0, 1), nan}}) {
        Hit hit;
        CHECK_FALSE(accel->intersect(ray, hit));
        CHECK_FALSE(accel->occluded(ray));
    }
}

// ---- Counters on crafted input -------------------------------------------------------------

TEST_CASE("film: dithered rounding is unbiased, and the bits depend on the samples' keys only") {
    // 1e-9 is 0.0168 of the film's unit 2^-24: each sample adds 0 or 1 unit, 1 with
    // probability 0.0168 (round-to-nearest gave 0 always).
    const int n = 400000;
    const float L = 1e-9f;
    Film forward(1, 1), backward(1, 1);
    FilmCounters counters;
    for (int i = 0; i < n; ++i) forward.addSample(0, 0, Spectrum(L), hashKey(1, 0, uint64_t(i)), counters);
    for (int i = n - 1; i >= 0; --i) backward.addSample(0, 0, Spectrum(L), hashKey(1, 0, uint64_t(i)), counters);
    for (int c = 0; c < 3; ++c) CHECK(forward.sums(0, 0)[c] == backward.sums(0, 0)[c]);  // any order, same bits
    const double p = double(L) * Film::kScale;            // the fraction, in units
    const double sigma = std::sqrt(p * (1.0 - p) / n);    // of the mean, in units
    const double mean = double(forward.resolve()[0]) * Film::kScale;
    INFO("mean " << mean << " units, expected " << p << " +- " << sigma);
    CHECK(std::fabs(mean - p) <= 5.0 * sigma);
    // Whole units are never dithered; the rounding is down or up, never further.
    CHECK(Film::quantize(3.0, 0.999) == 3u * uint64_t(Film::kScale));
    CHECK(Film::quantize(0x1p-25, 0.49) == 1u);
    CHECK(Film::quantize(0x1p-25, 0.51) == 0u);
    CHECK(Film::quantize(Film::kMaxSample, 0.9) == uint64_t(1) << 63);
}

TEST_CASE("saturated and non-finite samples are counted, not written") {
    const Threads threads;
    for (float Le : {1e12f, kInfinity, std::nanf("")}) {
        Scene scene = furnaceBox(0.0f, 1.0f, 4);  // the camera sees only the emitter
        scene.materials[0].ke = Spectrum(Le);
        RenderSpec spec;
        spec.spp = 3;
        const Image image = renderImage(scene, spec);
        const uint64_t samples = 4 * 4 * 3;
        CAPTURE(Le);
        if (std::isfinite(Le)) {
            CHECK(image.stats.saturated == samples);
            CHECK(image.stats.dropped == 0);
            CHECK(image.rgb[0] == doctest::Approx(Film::kMaxSample / 3.0));  // the pixel's sum saturates
        } else {
            CHECK(image.stats.dropped == samples);
            CHECK(image.rgb[0] == 0.0);
        }
    }
}

}  // namespace
}  // namespace rt
