// Tests of the ray kernels and the BVH. The brute-force intersector below loops
// over every primitive with the same triangle and sphere tests; it stays here as
// the permanent reference every accelerator layout is checked against.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <utility>

#include "accel/accel.h"
#include "accel/bvh_build.h"
#include "accel/sphere_test.h"
#include "accel/triangle_test.h"
#include "core/rng.h"
#include "core/warp.h"

using namespace rt;

namespace {

// Draws in separate statements: the order in which function arguments are
// evaluated differs between compilers, and the tests must not.
Vec2 random2(Rng& rng) {
    const float x = rng.next1D();
    return Vec2(x, rng.next1D());
}
Vec3 random3(Rng& rng) {
    const Vec2 xy = random2(rng);
    return Vec3(xy, rng.next1D());
}
Vec3 randomDirection(Rng& rng) { return sampleUniformSphere(random2(rng)); }

// ---- The reference -------------------------------------------------------------

// Primitive `prim` alone (ids as in accel.h), or an invalid Hit. triangleRay is
// the ray's set-up for the triangle test, made once per ray by the callers.
Hit intersectPrimitive(const Scene& scene, uint32_t prim, const Ray& ray, const WatertightRay& triangleRay) {
    Hit hit;
    if (prim < scene.triangles.size()) {
        const Triangle& tri = scene.triangles[prim];
        TriangleHit th;
        if (intersectTriangle(triangleRay, scene.positions[tri.v[0]], scene.positions[tri.v[1]],
                              scene.positions[tri.v[2]], ray.tMax, th))
            hit = Hit{th.t, prim, th.u, th.v};
    } else {
        const Sphere& sphere = scene.spheres[prim - scene.triangles.size()];
        float t;
        if (intersectSphere(ray.org, ray.dir, sphere.center, sphere.radius, ray.tMax, t)) hit = Hit{t, prim};
    }
    return hit;
}

Hit bruteForceIntersect(const Scene& scene, Ray ray) {
    const WatertightRay triangleRay(ray.org, ray.dir);
    Hit closest;
    for (uint32_t prim = 0; prim < scene.primitiveCount(); ++prim) {
        const Hit hit = intersectPrimitive(scene, prim, ray, triangleRay);
        if (hit.valid()) {
            closest = hit;
            ray.tMax = hit.t;
        }
    }
    return closest;
}

bool bruteForceOccluded(const Scene& scene, const Ray& ray) {
    const WatertightRay triangleRay(ray.org, ray.dir);
    for (uint32_t prim = 0; prim < scene.primitiveCount(); ++prim) {
        if (intersectPrimitive(scene, prim, ray, triangleRay).t < ray.tMax) return true;
    }
    return false;
}

// The accelerator must agree with the reference exactly: same t bit for bit (the
// kernels and their inputs are the same), same primitive unless two tie at that t.
void checkAgainstBruteForce(const Scene& scene, const Accel& accel, const Ray& ray) {
    const Hit expected = bruteForceIntersect(scene, ray);
    const Hit untouched{-1.0f, 12345u, -1.0f, -1.0f};
    Hit hit = untouched;
    const bool found = accel.intersect(ray, hit);
    CHECK(found == expected.valid());
    if (found && expected.valid()) {
        CHECK(hit.t == expected.t);
        if (hit.prim == expected.prim) {
            CHECK(hit.u == expected.u);
            CHECK(hit.v == expected.v);
        } else {
            CHECK(intersectPrimitive(scene, hit.prim, ray, WatertightRay(ray.org, ray.dir)).t == expected.t);
        }
    } else if (!found) {
        CHECK(hit.prim == untouched.prim);  // a miss leaves the record alone
    }
    CHECK(accel.occluded(ray) == bruteForceOccluded(scene, ray));
}

// ---- Scenes --------------------------------------------------------------------

void addTriangle(Scene& scene, const Vec3& a, const Vec3& b, const Vec3& c) {
    const uint32_t first = static_cast<uint32_t>(scene.positions.size());
    scene.positions.insert(scene.positions.end(), {a, b, c});
    scene.addTriangle(Triangle{{first, first + 1, first + 2}});
}

// Random triangles and spheres in the box offset + [0, scale]^3.
Scene randomSoup(uint64_t seed, int triangleCount, int sphereCount, float scale = 1.0f,
                 Vec3 offset = Vec3(0.0f)) {
    Rng rng(seed, 0, 0);
    Scene scene;
    const float size = scale * (0.02f + 0.5f / std::cbrt(static_cast<float>(triangleCount + 1)));
    for (int i = 0; i < triangleCount; ++i) {
        const Vec3 center = offset + scale * random3(rng);
        const Vec3 p0 = center + size * (random3(rng) - 0.5f);
        const Vec3 p1 = center + size * (random3(rng) - 0.5f);
        addTriangle(scene, p0, p1, center + size * (random3(rng) - 0.5f));
    }
    for (int i = 0; i < sphereCount; ++i) {
        scene.spheres.push_back(Sphere{offset + scale * random3(rng), scale * (0.01f + 0.1f * rng.next1D())});
    }
    return scene;
}

// Rays from around the scene's box: half aimed at a random point of a random
// primitive (direction not normalised), half in uniform directions; a third
// unbounded, the rest with a random tMax.
Ray randomRay(Rng& rng, const Scene& scene, float scale = 1.0f, Vec3 offset = Vec3(0.0f)) {
    Ray ray;
    ray.org = offset + scale * (2.0f * random3(rng) - 0.5f);
    const uint32_t primCount = static_cast<uint32_t>(scene.primitiveCount());
    if (primCount > 0 && rng.next1D() < 0.5f) {
        const uint32_t prim = std::min(primCount - 1, static_cast<uint32_t>(rng.next1D() * primCount));
        Vec3 target;
        if (prim < scene.triangles.size()) {
            const Triangle& tri = scene.triangles[prim];
            const Vec2 b = sampleUniformTriangle(random2(rng));
            target = (1.0f - b.x - b.y) * scene.positions[tri.v[0]] + b.x * scene.positions[tri.v[1]] +
                     b.y * scene.positions[tri.v[2]];
        } else {
            const Sphere& sphere = scene.spheres[prim - scene.triangles.size()];
            target = sphere.center + sphere.radius * randomDirection(rng);
        }
        ray.dir = target - ray.org;
    } else {
        ray.dir = randomDirection(rng);
    }
    if (rng.next1D() < 2.0f / 3.0f) ray.tMax = 2.0f * scale * rng.next1D();
    return ray;
}

void checkRandomRays(const Scene& scene, uint64_t seed, int rayCount, float scale = 1.0f,
                     Vec3 offset = Vec3(0.0f)) {
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    Rng rng(seed, 1, 0);
    for (int i = 0; i < rayCount; ++i) checkAgainstBruteForce(scene, *accel, randomRay(rng, scene, scale, offset));
}

// The icosahedron subdivided `levels` times with its vertices pushed onto the
// sphere. Edge midpoints are shared through a map, so the mesh is closed.
Scene icosphere(int levels, float radius, Vec3 center) {
    const float g = 0.5f * (1.0f + std::sqrt(5.0f));
    std::vector<Vec3> unit = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                              {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    std::vector<std::array<uint32_t, 3>> faces = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto [it, inserted] = midpoints.try_emplace(key, static_cast<uint32_t>(unit.size()));
            if (inserted) unit.push_back(0.5f * (unit[a] + unit[b]));
            return it->second;
        };
        std::vector<std::array<uint32_t, 3>> finer;
        for (const auto& [a, b, c] : faces) {
            const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            finer.insert(finer.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
        }
        faces = std::move(finer);
    }
    Scene scene;
    for (const Vec3& p : unit) scene.positions.push_back(center + radius * glm::normalize(p));
    for (const auto& face : faces) scene.addTriangle(Triangle{face});
    return scene;
}

// Every edge of a closed mesh belongs to exactly two triangles.
bool isClosed(const Scene& scene) {
    std::map<std::pair<uint32_t, uint32_t>, int> edgeUses;
    for (const Triangle& tri : scene.triangles) {
        for (int i = 0; i < 3; ++i) ++edgeUses[std::minmax(tri.v[i], tri.v[(i + 1) % 3])];
    }
    return std::all_of(edgeUses.begin(), edgeUses.end(), [](const auto& use) { return use.second == 2; });
}

// ---- Tree checks ---------------------------------------------------------------

// Every primitive in exactly one leaf, boxes nested, leaves small, depth as reported.
void checkTreeInvariants(const Bvh& bvh, const std::vector<Aabb>& bounds, const BvhBuildConfig& config) {
    const size_t primCount = bounds.size();
    REQUIRE(bvh.primOrder.size() == primCount);
    std::vector<int> seen(primCount, 0);
    for (uint32_t prim : bvh.primOrder) ++seen[prim];
    CHECK(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
    if (primCount == 0) {
        CHECK(bvh.nodes.empty());
        return;
    }
    CHECK(bvh.nodes.size() == 2 * bvh.leafCount - 1);
    std::vector<int> slotUses(primCount, 0);
    std::vector<std::pair<uint32_t, int>> pending{{0u, 1}};
    int deepest = 0, oversizedLeaves = 0, escapingBoxes = 0;
    while (!pending.empty()) {
        const auto [index, level] = pending.back();
        pending.pop_back();
        REQUIRE(index < bvh.nodes.size());
        const BvhNode& node = bvh.nodes[index];
        if (node.isLeaf()) {
            oversizedLeaves += node.count > static_cast<uint32_t>(config.maxLeafSize);
            REQUIRE(node.first + node.count <= primCount);
            for (uint32_t slot = node.first; slot < node.first + node.count; ++slot) {
                ++slotUses[slot];
                escapingBoxes += !node.bounds.contains(bounds[bvh.primOrder[slot]]);
            }
            deepest = std::max(deepest, level);
        } else {
            for (uint32_t child : {node.first, node.first + 1}) {
                REQUIRE(child < bvh.nodes.size());
                escapingBoxes += !node.bounds.contains(bvh.nodes[child].bounds);
                pending.push_back({child, level + 1});
            }
        }
    }
    CHECK(oversizedLeaves == 0);
    CHECK(escapingBoxes == 0);
    CHECK(std::all_of(slotUses.begin(), slotUses.end(), [](int uses) { return uses == 1; }));
    CHECK(bvh.depth == deepest);
    CHECK(bvh.depth <= config.maxDepth);
    CHECK(bvh.sahCost > 0.0);
}

Bvh buildFromBoxes(const std::vector<Aabb>& bounds, const BvhBuildConfig& config = {}) {
    std::vector<Vec3> centroids;
    for (const Aabb& box : bounds) centroids.push_back(box.center());
    return buildBvh(bounds, centroids, config);
}

Aabb boxAround(const Vec3& center, float halfSize) {
    Aabb box;
    box.extend(center - halfSize);
    box.extend(center + halfSize);
    return box;
}

std::vector<Aabb> randomBoxes(uint64_t seed, int count) {
    Rng rng(seed, 2, 0);
    std::vector<Aabb> boxes;
    for (int i = 0; i < count; ++i) {
        const Vec3 center = random3(rng);
        boxes.push_back(boxAround(center, 0.05f * rng.next1D()));
    }
    return boxes;
}

}  // namespace

// ---- Kernels -------------------------------------------------------------------

TEST_CASE("triangle test: t, barycentrics, both sides, the (0, tMax] range") {
    const Vec3 p0(0, 0, 0), p1(1, 0, 0), p2(0, 1, 0);
    TriangleHit hit{};
    REQUIRE(intersectTriangle(WatertightRay(Vec3(0.25f, 0.5f, 2), Vec3(0, 0, -1)), p0, p1, p2, kInfinity, hit));
    CHECK(hit.t == 2.0f);
    CHECK(hit.u == doctest::Approx(0.25f));  // weight of p1 = x
    CHECK(hit.v == doctest::Approx(0.5f));   // weight of p2 = y
    REQUIRE(intersectTriangle(WatertightRay(Vec3(0.25f, 0.5f, -2), Vec3(0, 0, 4)), p0, p1, p2, kInfinity, hit));
    CHECK(hit.t == 0.5f);  // from behind, with a non-unit direction
    CHECK(intersectTriangle(WatertightRay(Vec3(0.25f, 0.5f, 2), Vec3(0, 0, -1)), p0, p1, p2, 2.0f, hit));
    CHECK_FALSE(intersectTriangle(WatertightRay(Vec3(0.25f, 0.5f, 2), Vec3(0, 0, -1)), p0, p1, p2,
                                  std::nextafter(2.0f, 0.0f), hit));
    CHECK_FALSE(intersectTriangle(WatertightRay(Vec3(0.25f, 0.5f, 2), Vec3(0, 0, 1)), p0, p1, p2, kInfinity, hit));
    CHECK_FALSE(intersectTriangle(WatertightRay(Vec3(0.6f, 0.6f, 1), Vec3(0, 0, -1)), p0, p1, p2, kInfinity, hit));
    // In the triangle's plane: no hit, even through its interior.
    CHECK_FALSE(intersectTriangle(WatertightRay(Vec3(-1, 0.25f, 0), Vec3(1, 0, 0)), p0, p1, p2, kInfinity, hit));
    // A collinear triangle is never hit.
    CHECK_FALSE(intersectTriangle(WatertightRay(Vec3(0.5f, 0, 1), Vec3(0, 0, -1)), p0, p1, Vec3(2, 0, 0),
                                  kInfinity, hit));
}

TEST_CASE("sphere test: outside, inside, on the surface, far away") {
    const Vec3 center(0, 0, 5);
    float t = 0.0f;
    REQUIRE(intersectSphere(Vec3(0), Vec3(0, 0, 1), center, 1.0f, kInfinity, t));
    CHECK(t == 4.0f);
    REQUIRE(intersectSphere(Vec3(0), Vec3(0, 0, 2), center, 1.0f, kInfinity, t));
    CHECK(t == 2.0f);
    CHECK_FALSE(intersectSphere(Vec3(0), Vec3(0, 0, -1), center, 1.0f, kInfinity, t));  // behind
    CHECK_FALSE(intersectSphere(Vec3(0), Vec3(0, 1, 0), center, 1.0f, kInfinity, t));
    CHECK_FALSE(intersectSphere(Vec3(0), Vec3(0, 0, 1), center, 1.0f, 3.99f, t));
    REQUIRE(intersectSphere(center, Vec3(1, 0, 0), center, 1.0f, kInfinity, t));
    CHECK(t == 1.0f);  // from inside: the far root
    // On the surface: heading in finds the far side, heading out nothing.
    const Vec3 onSurface(0, 0, 4);
    REQUIRE(intersectSphere(onSurface, Vec3(0, 0, 1), center, 1.0f, kInfinity, t));
    CHECK(t == 2.0f);
    CHECK_FALSE(intersectSphere(onSurface, Vec3(0, 0, -1), center, 1.0f, kInfinity, t));
    CHECK_FALSE(intersectSphere(onSurface, Vec3(0, 0, 1), center, 1.0f, 1.0f, t));
    // A small sphere far away: a float discriminant would lose it entirely.
    REQUIRE(intersectSphere(Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1e4f), 0.01f, kInfinity, t));
    CHECK(std::fabs(t - (1e4f - 0.01f)) <= 2e-3f);
    REQUIRE(intersectSphere(Vec3(0), glm::normalize(Vec3(0.001f, 0, 1e4f)), Vec3(0.001f, 0, 1e4f), 1e-3f,
                            kInfinity, t));
    CHECK(std::fabs(t - (glm::length(Vec3(0.001f, 0, 1e4f)) - 1e-3f)) <= 2e-3f);
}

TEST_CASE("sphere test: rays leaving surface points do not find the sphere again") {
    Rng rng(7, 0, 0);
    for (float scale : {1e-6f, 1.0f, 1e6f}) {
        const Vec3 center = scale * Vec3(3, -2, 1);
        const float radius = 0.5f * scale;
        for (int i = 0; i < 2000; ++i) {
            const Vec3 normal = randomDirection(rng);
            const Vec3 org = center + radius * normal;
            Vec3 dir = randomDirection(rng);
            if (glm::dot(dir, normal) < 0.0f) dir = -dir;
            float t = -1.0f;
            CHECK_FALSE(intersectSphere(org, dir, center, radius, kInfinity, t));
            // Heading in (not grazing): the far side, a whole chord away.
            if (glm::dot(dir, normal) > 0.01f) {
                REQUIRE(intersectSphere(org, -dir, center, radius, kInfinity, t));
                CHECK(t == doctest::Approx(2.0f * radius * glm::dot(dir, normal)).epsilon(1e-3));
                CHECK_FALSE(intersectSphere(org, -dir, center, radius, 0.5f * t, t));
            }
        }
    }
}

// ---- Builder -------------------------------------------------------------------

TEST_CASE("BVH build: zero, one and two primitives") {
    const BvhBuildConfig config;
    const Bvh none = buildFromBoxes({});
    checkTreeInvariants(none, {}, config);
    CHECK(none.depth == 0);

    const std::vector<Aabb> one{boxAround(Vec3(1, 2, 3), 0.5f)};
    const Bvh single = buildFromBoxes(one);
    checkTreeInvariants(single, one, config);
    CHECK(single.nodes.size() == 1);
    CHECK(single.sahCost == 1.0);  // one leaf of one primitive, hit with probability 1

    const std::vector<Aabb> two{boxAround(Vec3(0), 0.5f), boxAround(Vec3(100, 0, 0), 0.5f)};
    const Bvh pair = buildFromBoxes(two);
    checkTreeInvariants(pair, two, config);
    CHECK(pair.nodes.size() == 3);  // far apart: splitting is cheaper than testing both
}

TEST_CASE("BVH build: degenerate input stays within the leaf size and depth limits") {
    const BvhBuildConfig config;
    SUBCASE("identical boxes") {
        const std::vector<Aabb> same(1000, boxAround(Vec3(0.3f), 0.1f));
        const Bvh bvh = buildFromBoxes(same);
        checkTreeInvariants(bvh, same, config);
        CHECK(bvh.depth == 9);  // median splits: 1000 -> 500 -> ... -> 4 in 8 levels
    }
    SUBCASE("points on a line") {
        std::vector<Aabb> points;
        for (int i = 0; i < 300; ++i) points.push_back(boxAround(Vec3(0.01f * i, 0, 0), 0.0f));
        checkTreeInvariants(buildFromBoxes(points), points, config);
    }
    SUBCASE("exponentially spaced centroids and a small depth budget") {
        std::vector<Aabb> boxes;
        for (int i = 0; i < 120; ++i) boxes.push_back(boxAround(Vec3(std::ldexp(1.0f, -i), 0, 0), std::ldexp(0.1f, -i)));
        const Bvh free = buildFromBoxes(boxes);
        checkTreeInvariants(free, boxes, config);
        BvhBuildConfig shallow;
        shallow.maxDepth = 8;
        REQUIRE(free.depth > shallow.maxDepth);  // or the budget below tests nothing
        checkTreeInvariants(buildFromBoxes(boxes, shallow), boxes, shallow);
    }
    SUBCASE("huge and tiny coordinates") {
        for (float scale : {1e-30f, 1e-6f, 1e6f, 1e30f}) {
            std::vector<Aabb> boxes = randomBoxes(3, 500);
            for (Aabb& box : boxes) box = Aabb{scale * box.lo, scale * box.hi};
            const Bvh bvh = buildFromBoxes(boxes);
            checkTreeInvariants(bvh, boxes, config);
            CHECK(bvh.depth < 20);
        }
    }
}

TEST_CASE("BVH build: SAH splits, bin counts, determinism") {
    SUBCASE("two clusters are separated at the root") {
        std::vector<Aabb> boxes = randomBoxes(4, 200);
        for (size_t i = 0; i < 100; ++i) boxes[i] = Aabb{boxes[i].lo + Vec3(100, 0, 0), boxes[i].hi + Vec3(100, 0, 0)};
        const Bvh bvh = buildFromBoxes(boxes);
        checkTreeInvariants(bvh, boxes, BvhBuildConfig{});
        const Aabb& left = bvh.nodes[bvh.nodes[0].first].bounds;
        const Aabb& right = bvh.nodes[bvh.nodes[0].first + 1].bounds;
        CHECK(std::min(left.hi.x, right.hi.x) < 2.0f);
        CHECK(std::max(left.lo.x, right.lo.x) > 99.0f);
    }
    SUBCASE("every bin count and leaf size gives a valid tree") {
        const std::vector<Aabb> boxes = randomBoxes(5, 3000);
        for (int bins : {2, 12, 16, 32}) {
            for (int leafSize : {1, 4}) {
                BvhBuildConfig config;
                config.binCount = bins;
                config.maxLeafSize = leafSize;
                checkTreeInvariants(buildFromBoxes(boxes, config), boxes, config);
            }
        }
    }
    SUBCASE("the same input gives the same tree") {
        const std::vector<Aabb> boxes = randomBoxes(6, 5000);
        const Bvh a = buildFromBoxes(boxes), b = buildFromBoxes(boxes);
        CHECK(a.primOrder == b.primOrder);
        REQUIRE(a.nodes.size() == b.nodes.size());
        bool same = true;
        for (size_t i = 0; i < a.nodes.size(); ++i) {
            same = same && a.nodes[i].first == b.nodes[i].first && a.nodes[i].count == b.nodes[i].count &&
                   a.nodes[i].bounds.lo == b.nodes[i].bounds.lo && a.nodes[i].bounds.hi == b.nodes[i].bounds.hi;
        }
        CHECK(same);
        CHECK(a.sahCost == b.sahCost);
    }
}

// ---- Accel against brute force ---------------------------------------------------

TEST_CASE("BVH matches brute force on random soups") {
    uint64_t seed = 10;
    for (int triangles : {1, 2, 10, 100, 1000, 5000}) {
        for (int spheres : {0, 1, 20}) {
            CAPTURE(triangles);
            CAPTURE(spheres);
            seed += 2;
            checkRandomRays(randomSoup(seed, triangles, spheres), seed + 1, triangles >= 1000 ? 800 : 3000);
        }
    }
    checkRandomRays(randomSoup(seed + 2, 0, 50), seed + 3, 2000);  // spheres only
}

TEST_CASE("BVH matches brute force at huge and tiny scales") {
    for (float scale : {1e-6f, 1e6f}) {
        const Vec3 offset = scale * Vec3(-3, 2, 5);
        CAPTURE(scale);
        checkRandomRays(randomSoup(40, 1000, 10, scale, offset), 41, 1500, scale, offset);
    }
}

TEST_CASE("BVH with zero, one and two primitives") {
    SUBCASE("empty scene") {
        const Scene empty;
        const std::unique_ptr<Accel> accel = buildAccel(empty);
        Hit hit{-1.0f, 7u};
        CHECK_FALSE(accel->intersect(Ray{Vec3(0), Vec3(0, 0, 1)}, hit));
        CHECK(hit.prim == 7u);
        CHECK_FALSE(accel->occluded(Ray{Vec3(0), Vec3(0, 0, 1)}));
        CHECK(accel->stats().nodes == 0);
    }
    SUBCASE("one triangle, one sphere, one of each") {
        Scene triangle;
        addTriangle(triangle, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1));
        Scene sphere;
        sphere.spheres.push_back(Sphere{Vec3(0.5f, 0.5f, 0.5f), 0.25f});
        Scene both = triangle;
        both.spheres = sphere.spheres;
        for (const Scene* scene : {&triangle, &sphere, &both}) checkRandomRays(*scene, 50, 2000);

        const std::unique_ptr<Accel> accel = buildAccel(both);
        Hit hit;
        REQUIRE(accel->intersect(Ray{Vec3(0.5f, 0.5f, -1), Vec3(0, 0, 1)}, hit));
        CHECK(hit.prim == 1u);  // the sphere: ids continue after the triangles
        CHECK(hit.t == 1.25f);
        REQUIRE(accel->intersect(Ray{Vec3(0.1f, 0.1f, -1), Vec3(0, 0, 1)}, hit));
        CHECK(hit.prim == 0u);
        CHECK(hit.t == 2.0f);
        const AccelStats stats = accel->stats();
        CHECK(stats.nodes == 2 * stats.leaves - 1);
        CHECK(stats.bytes > 0);
    }
}

TEST_CASE("BVH over degenerate geometry") {
    SUBCASE("identical triangles and spheres: ties resolve to one of them") {
        Scene scene;
        for (int i = 0; i < 50; ++i) addTriangle(scene, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
        for (int i = 0; i < 20; ++i) scene.spheres.push_back(Sphere{Vec3(0.2f, 0.2f, 0.5f), 0.1f});
        REQUIRE(scene.triangles.size() == 50);
        checkRandomRays(scene, 60, 3000);
    }
    SUBCASE("collinear triangles, which addTriangle would skip") {
        Scene scene;
        for (int i = 0; i < 40; ++i) {
            scene.positions.insert(scene.positions.end(), {Vec3(0.1f * i, 0, 0), Vec3(0.1f * i + 0.3f, 0, 0),
                                                           Vec3(0.1f * i + 0.7f, 0, 0)});
            const uint32_t first = static_cast<uint32_t>(3 * i);
            scene.triangles.push_back(Triangle{{first, first + 1, first + 2}});
        }
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        Rng rng(61, 0, 0);
        for (int i = 0; i < 1000; ++i) {
            Ray ray = randomRay(rng, scene);
            Hit hit;
            CHECK_FALSE(accel->intersect(ray, hit));
            CHECK_FALSE(accel->occluded(ray));
            ray.dir = Vec3(0.1f * rng.next1D() * 40, 0, 0) - ray.org;  // through the line
            CHECK_FALSE(accel->intersect(ray, hit));
        }
    }
}

// ---- Watertightness ------------------------------------------------------------

TEST_CASE("closed icosphere: rays from inside never escape") {
    for (float scale : {1e-6f, 1.0f, 1e6f}) {
        CAPTURE(scale);
        const Vec3 center = scale * Vec3(2, -1, 3);
        const Scene sphere = icosphere(4, scale, center);
        REQUIRE(sphere.triangles.size() == 5120);
        REQUIRE(isClosed(sphere));
        const std::unique_ptr<Accel> accel = buildAccel(sphere);

        // Directions through every vertex and every edge midpoint, plus random ones,
        // from the centre and from off-centre points.
        std::vector<Vec3> targets(sphere.positions);
        for (const Triangle& tri : sphere.triangles) {
            for (int i = 0; i < 3; ++i)
                targets.push_back(0.5f * (sphere.positions[tri.v[i]] + sphere.positions[tri.v[(i + 1) % 3]]));
        }
        Rng rng(70, 0, 0);
        int escaped = 0, wrongDistance = 0, rays = 0;
        for (const Vec3& org : {center, center + scale * Vec3(0.3f, -0.2f, 0.1f), center + scale * Vec3(0, 0, -0.9f)}) {
            std::vector<Vec3> dirs;
            for (const Vec3& target : targets) dirs.push_back(target - org);
            for (int i = 0; i < 3000; ++i) dirs.push_back(randomDirection(rng));
            for (const Vec3& dir : dirs) {
                const Ray ray{org, dir};
                Hit hit;
                ++rays;
                if (!accel->intersect(ray, hit) || !accel->occluded(ray)) {
                    ++escaped;
                } else {
                    const float radiusAtHit = glm::length(org + hit.t * dir - center);
                    wrongDistance += std::fabs(radiusAtHit - scale) > 0.01f * scale;
                }
            }
        }
        CAPTURE(rays);
        CHECK(escaped == 0);
        CHECK(wrongDistance == 0);
    }
}

TEST_CASE("planar grids: rays through shared vertices and edges always hit") {
    constexpr int kCells = 30;
    for (bool rotated : {false, true}) {
        CAPTURE(rotated);
        // Unrotated: a regular grid in z = 0 with non-dyadic spacing. Rotated: the
        // vertices jittered and turned off the axes, so they round off the plane.
        const glm::mat3 rotation = rotated ? glm::mat3(glm::normalize(Vec3(1, 2, 2)), glm::normalize(Vec3(-2, 1, 0)),
                                                       glm::cross(glm::normalize(Vec3(1, 2, 2)), glm::normalize(Vec3(-2, 1, 0))))
                                           : glm::mat3(1.0f);
        Rng rng(80, 0, 0);
        Scene grid;
        for (int j = 0; j <= kCells; ++j) {
            for (int i = 0; i <= kCells; ++i) {
                Vec2 p = 0.1f * Vec2(static_cast<float>(i), static_cast<float>(j));
                if (rotated && i > 0 && j > 0 && i < kCells && j < kCells) p += 0.06f * (random2(rng) - 0.5f);
                grid.positions.push_back(rotation * Vec3(p, 0.0f));
            }
        }
        auto vertex = [](int i, int j) { return static_cast<uint32_t>(j * (kCells + 1) + i); };
        for (int j = 0; j < kCells; ++j) {
            for (int i = 0; i < kCells; ++i) {
                grid.addTriangle(Triangle{{vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1)}});
                grid.addTriangle(Triangle{{vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1)}});
            }
        }
        const std::unique_ptr<Accel> accel = buildAccel(grid);
        const Vec3 normal = rotation * Vec3(0, 0, 1);

        // Targets: interior vertices and points on interior edges; origins on both sides.
        std::vector<Vec3> targets;
        for (int j = 1; j < kCells; ++j) {
            for (int i = 1; i < kCells; ++i) {
                const Vec3& v = grid.positions[vertex(i, j)];
                targets.push_back(v);
                for (const uint32_t other : {vertex(i + 1, j), vertex(i, j + 1), vertex(i + 1, j + 1)}) {
                    targets.push_back(glm::mix(v, grid.positions[other], rng.next1D()));
                }
            }
        }
        int missed = 0, wrongDistance = 0;
        for (const Vec3& target : targets) {
            const float side = rng.next1D() < 0.5f ? 1.0f : -1.0f;
            const float height = 0.2f + rng.next1D();
            const Vec3 org = target + side * height * normal + 0.3f * (random3(rng) - 0.5f);
            const Ray ray{org, target - org};
            Hit hit;
            if (!accel->intersect(ray, hit) || !accel->occluded(ray)) {
                ++missed;
            } else {
                wrongDistance += std::fabs(hit.t - 1.0f) > 1e-4f;  // the target is at t = 1
            }
        }
        if (!rotated) {
            // Straight down through grid lines and vertices: edge functions exactly 0.
            for (int j = 1; j < kCells; ++j) {
                for (int i = 1; i < kCells; ++i) {
                    const Vec3& v = grid.positions[vertex(i, j)];
                    for (const Vec3& org : {Vec3(v.x, v.y, 1), Vec3(v.x, v.y + 0.05f * rng.next1D(), 1),
                                            Vec3(v.x + 0.05f * rng.next1D(), v.y, 1)}) {
                        Hit hit;
                        missed += !accel->intersect(Ray{org, Vec3(0, 0, -1)}, hit);
                        missed += !accel->occluded(Ray{org, Vec3(0, 0, -1)});
                    }
                }
            }
        }
        CAPTURE(targets.size());
        CHECK(missed == 0);
        CHECK(wrongDistance == 0);
    }
}

// ---- Surfaces and tMax ---------------------------------------------------------

TEST_CASE("rays starting on a surface never hit it at t <= 0") {
    Rng rng(90, 0, 0);
    SUBCASE("exactly on a triangle in z = 0: no hit at t <= 0, none at all along z") {
        // Off the z axis, rounding in the shear may find the triangle again at a
        // t of rounding size: the integrator offsets spawned rays.
        for (float scale : {1e-6f, 1.0f, 1e6f}) {
            Scene scene;
            addTriangle(scene, Vec3(0, 0, 0), Vec3(scale, 0, 0), Vec3(0, scale, 0));
            const std::unique_ptr<Accel> accel = buildAccel(scene);
            for (int i = 0; i < 3000; ++i) {
                const Vec2 b = sampleUniformTriangle(random2(rng));
                Vec3 dir = randomDirection(rng);
                if (i % 4 == 0) dir.z = 0.0f;  // in the plane
                const bool alongZ = std::fabs(dir.z) >= std::fmax(std::fabs(dir.x), std::fabs(dir.y));
                for (float tMax : {1e-3f * scale, kInfinity}) {
                    const Ray ray{scale * Vec3(b, 0.0f), dir, tMax};
                    Hit hit;
                    if (accel->intersect(ray, hit)) {
                        CHECK_FALSE(alongZ);
                        CHECK(hit.t > 0.0f);
                        CHECK(hit.t <= 1e-6f * scale);
                    }
                    if (alongZ || dir.z == 0.0f) CHECK_FALSE(accel->occluded(ray));
                }
            }
        }
    }
    SUBCASE("from the vertices of a closed mesh") {
        const Scene scene = icosphere(3, 1.0f, Vec3(0.5f, 0.25f, 0));
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        for (const Vec3& v : scene.positions) {
            const Vec3 outward = v - Vec3(0.5f, 0.25f, 0);
            Hit hit;
            CHECK_FALSE(accel->intersect(Ray{v, outward}, hit));
            CHECK_FALSE(accel->occluded(Ray{v, outward, 1e-3f}));
            CHECK_FALSE(accel->intersect(Ray{v, -outward, 1e-3f}, hit));
            REQUIRE(accel->intersect(Ray{v, -outward}, hit));
            CHECK(hit.t > 1.9f);  // across the whole sphere
        }
    }
    SUBCASE("from points on triangles (rounded off the plane): any hit is in (0, tMax]") {
        const Scene scene = icosphere(3, 1.0f, Vec3(0));
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        for (const Triangle& tri : scene.triangles) {
            const Vec2 b = sampleUniformTriangle(random2(rng));
            const Vec3 org = (1.0f - b.x - b.y) * scene.positions[tri.v[0]] + b.x * scene.positions[tri.v[1]] +
                             b.y * scene.positions[tri.v[2]];
            const Ray ray{org, randomDirection(rng), 1e-3f};
            Hit hit;
            if (accel->intersect(ray, hit)) CHECK((hit.t > 0.0f && hit.t <= ray.tMax));
        }
    }
}

TEST_CASE("occluded is open at tMax, intersect closed") {
    Scene scene;
    addTriangle(scene, Vec3(-1, -1, 3), Vec3(1, -1, 3), Vec3(0, 1, 3));
    scene.spheres.push_back(Sphere{Vec3(5, 0, 3), 1.0f});
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    for (const Vec3& org : {Vec3(0.1f, 0.2f, 0.3f), Vec3(5.2f, 0.1f, -0.7f)}) {
        Ray ray{org, glm::normalize(Vec3(org.x < 2 ? 0.0f : 5.0f, 0, 3) - org)};
        Hit hit;
        REQUIRE(accel->intersect(ray, hit));
        const float tHit = hit.t;
        ray.tMax = tHit;
        CHECK(accel->intersect(ray, hit));
        CHECK_FALSE(accel->occluded(ray));  // the blocker at exactly tMax is the target itself
        ray.tMax = std::nextafter(tHit, 0.0f);
        CHECK_FALSE(accel->intersect(ray, hit));
        CHECK_FALSE(accel->occluded(ray));
        ray.tMax = 0.999f * tHit;
        CHECK_FALSE(accel->occluded(ray));
        ray.tMax = std::nextafter(tHit, kInfinity);
        CHECK(accel->occluded(ray));
    }
}

// ---- A real mesh ---------------------------------------------------------------

namespace {

// The 'v' and 'f' lines of a triangle OBJ with plain 1-based indices.
bool readTriangleObj(const std::string& path, Scene& scene) {
    std::ifstream file(path);
    if (!file) return false;
    std::string line;
    while (std::getline(file, line)) {
        if (line.size() < 2 || line[1] != ' ') continue;
        char* cursor = &line[2];
        if (line[0] == 'v') {
            Vec3 p;
            for (int axis = 0; axis < 3; ++axis) p[axis] = std::strtof(cursor, &cursor);
            scene.positions.push_back(p);
        } else if (line[0] == 'f') {
            Triangle tri;
            for (uint32_t& index : tri.v) index = static_cast<uint32_t>(std::strtoul(cursor, &cursor, 10)) - 1;
            scene.addTriangle(tri);
        }
    }
    return true;
}

}  // namespace

TEST_CASE("Stanford bunny: build statistics, rays at every triangle hit, brute force agrees") {
    Scene bunny;
    if (!readTriangleObj("../shared/meshes/bunny.obj", bunny)) {
        MESSAGE("../shared/meshes/bunny.obj not found (run from the repository root): bunny test skipped");
        return;
    }
    REQUIRE(bunny.triangles.size() == 75408);
    const std::unique_ptr<Accel> accel = buildAccel(bunny);
    const AccelStats stats = accel->stats();
    MESSAGE("bunny: " << stats.nodes << " nodes, " << stats.leaves << " leaves, depth " << stats.depth
                      << ", SAH cost " << stats.sahCost << ", " << stats.bytes / 1024 << " KiB, built in "
                      << stats.buildSeconds * 1e3 << " ms");
    CHECK(stats.nodes == 2 * stats.leaves - 1);
    CHECK(stats.sahCost < 100.0);

    // From outside toward the centroid of every triangle, however tiny: the first
    // hit may be nearer (the bunny hides itself) but is never missing. (Not toward
    // vertices: one on the silhouette can be missed by a ray rounded past it.)
    // t may exceed 1 a little where the ray grazes the triangle.
    int missed = 0;
    for (const Vec3& eye : {Vec3(2, 1.5f, 2.5f), Vec3(-2.5f, -1, -2), Vec3(0.1f, 3, 0.2f)}) {
        for (const Triangle& tri : bunny.triangles) {
            const Vec3 centroid =
                (bunny.positions[tri.v[0]] + bunny.positions[tri.v[1]] + bunny.positions[tri.v[2]]) / 3.0f;
            const Ray ray{eye, centroid - eye};
            Hit hit;
            missed += !accel->intersect(ray, hit) || hit.t > 1.001f;
        }
    }
    CHECK(missed == 0);

    Rng rng(100, 0, 0);
    for (int i = 0; i < 60; ++i) checkAgainstBruteForce(bunny, *accel, randomRay(rng, bunny, 1.0f, Vec3(-0.5f)));
}
