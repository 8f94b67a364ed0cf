// Tests of the ray kernels and the BVH. The brute-force intersector below loops
// over every primitive with the same triangle and sphere tests; it stays here as
// the permanent reference every accelerator layout (kAccelLayouts) and kernel
// (single ray, packet, any-hit) is checked against.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "accel/accel.h"
#include "accel/bvh_build.h"
#include "accel/quantize.h"
#include "accel/sphere_test.h"
#include "accel/triangle_test.h"
#include "accel/wide_bvh.h"
#include "accel/wide_traverse.h"
#include "core/rng.h"
#include "core/warp.h"
#include "platform/cpu.h"
#include "platform/simd.h"
#include "platform/threads.h"
#include "scene/input_error.h"
#include "random_draws.h"

using namespace rt;

namespace {

using test::random2;
using test::random3;
using test::randomDirection;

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

// The scene in every layout: each test runs against all of them.
std::vector<std::unique_ptr<Accel>> buildAllLayouts(const Scene& scene) {
    std::vector<std::unique_ptr<Accel>> accels;
    for (AccelLayout layout : kAccelLayouts) accels.push_back(buildAccel(scene, layout));
    return accels;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// Consecutive rays in packets, with all lanes, a random subset and no lane active:
// every active lane gets the single-ray answer (the same t bit for bit; the same
// primitive and barycentrics unless another one ties at that t), and lanes outside
// the active mask, or that miss, keep what the caller put there.
void checkPacketsAgainstSingleRays(const Scene& scene, const Accel& accel, const std::vector<Ray>& rays, Rng& rng) {
    const Hit untouched{-7.0f, 0xdeadbeefu, -3.0f, -5.0f};
    int wrongHits = 0, wrongOcclusion = 0, touchedLanes = 0, packets = 0;
    for (size_t first = 0; first < rays.size(); first += kPacketSize) {
        RayPacket packet;
        PacketMask filled = 0;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            // Lanes past the end hold a ray no kernel can trace: they must never be read.
            const bool inRange = first + lane < rays.size();
            packet.set(lane, inRange ? rays[first + lane] : Ray{Vec3(NAN), Vec3(0.0f), NAN});
            filled |= static_cast<PacketMask>(inRange) << lane;
        }
        for (const PacketMask active : {filled, filled & rng.nextU32(), PacketMask(0)}) {
            ++packets;
            HitPacket hits;
            for (int lane = 0; lane < kPacketSize; ++lane) hits.set(lane, untouched);
            const PacketMask hitLanes = accel.intersectPacket(packet, active, hits);
            const PacketMask occludedLanes = accel.occludedPacket(packet, active);
            touchedLanes += platform::bitCount(hitLanes & ~active) + platform::bitCount(occludedLanes & ~active);
            for (int lane = 0; lane < kPacketSize; ++lane) {
                const Hit got = hits.hit(lane);
                const bool gotHit = hitLanes >> lane & 1u;
                if (!(active >> lane & 1u)) {
                    touchedLanes += !sameBits(got.t, untouched.t) || got.prim != untouched.prim;
                    continue;
                }
                const Ray& ray = rays[first + lane];
                Hit single;
                const bool singleHit = accel.intersect(ray, single);
                if (gotHit != singleHit) {
                    ++wrongHits;
                } else if (!gotHit) {
                    touchedLanes += !sameBits(got.t, untouched.t) || got.prim != untouched.prim ||
                                    !sameBits(got.u, untouched.u) || !sameBits(got.v, untouched.v);
                } else if (!sameBits(got.t, single.t)) {
                    ++wrongHits;
                } else if (got.prim == single.prim) {
                    wrongHits += !sameBits(got.u, single.u) || !sameBits(got.v, single.v);
                } else {
                    wrongHits += intersectPrimitive(scene, got.prim, ray, WatertightRay(ray.org, ray.dir)).t != single.t;
                }
                wrongOcclusion += static_cast<bool>(occludedLanes >> lane & 1u) != accel.occluded(ray);
            }
        }
    }
    CAPTURE(packets);
    CHECK(wrongHits == 0);
    CHECK(wrongOcclusion == 0);
    CHECK(touchedLanes == 0);
}

// Camera rays from `eye` through a grid of width x width points around `target`,
// ordered in 4x4 pixel blocks (packet order); the last block row and column are
// partial when width is not a multiple of 4.
std::vector<Ray> blockOrderedCameraRays(const Vec3& eye, const Vec3& target, float halfWidth, int width) {
    const Vec3 forward = target - eye;
    const Vec3 right = halfWidth * glm::normalize(glm::cross(forward, std::fabs(forward.y) < 0.9f * glm::length(forward) ? Vec3(0, 1, 0) : Vec3(1, 0, 0)));
    const Vec3 up = halfWidth * glm::normalize(glm::cross(right, forward));
    std::vector<Ray> rays;
    for (int by = 0; by < width; by += 4) {
        for (int bx = 0; bx < width; bx += 4) {
            for (int y = by; y < std::min(by + 4, width); ++y) {
                for (int x = bx; x < std::min(bx + 4, width); ++x) {
                    const float sx = (2.0f * x + 1.0f) / width - 1.0f, sy = (2.0f * y + 1.0f) / width - 1.0f;
                    rays.push_back(Ray{eye, glm::normalize(forward + sx * right + sy * up)});
                }
            }
        }
    }
    return rays;
}

void checkRandomRays(const Scene& scene, uint64_t seed, int rayCount, float scale = 1.0f,
                     Vec3 offset = Vec3(0.0f)) {
    for (const auto& accel : buildAllLayouts(scene)) {
        const std::string layout = accel->stats().layout;
        CAPTURE(layout);
        Rng rng(seed, 1, 0);
        std::vector<Ray> rays;
        for (int i = 0; i < rayCount; ++i) {
            rays.push_back(randomRay(rng, scene, scale, offset));
            checkAgainstBruteForce(scene, *accel, rays.back());
        }
        checkPacketsAgainstSingleRays(scene, *accel, rays, rng);
        // Coherent packets: camera rays at the scene from two sides.
        const Vec3 center = offset + Vec3(0.5f * scale);
        for (const Vec3& eye : {center + scale * Vec3(0.3f, 0.4f, -2.5f), center + scale * Vec3(2.0f, -1.5f, 1.0f)}) {
            checkPacketsAgainstSingleRays(scene, *accel, blockOrderedCameraRays(eye, center, 0.4f * scale, 30), rng);
        }
    }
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

TEST_CASE("simd lanes: width, NaN rules of min and max, masks, bytes, reductions") {
    using platform::vfloat;
    using platform::vmask;
    constexpr int W = platform::kSimdWidth;
    CHECK(platform::simdWidthFloats() == W);  // platform/cpu.h reports the same build
    CHECK(std::string(platform::simdLevel()) == platform::kSimdName);
    alignas(64) float a[W], b[W], out[W];
    alignas(64) uint8_t bytes[W];
    for (int i = 0; i < W; ++i) {
        a[i] = i % 3 == 0 ? NAN : static_cast<float>(i) - 2.5f;
        b[i] = i % 2 == 0 ? NAN : 1.0f - static_cast<float>(i);
        bytes[i] = static_cast<uint8_t>(255 - 17 * i);
    }
    const vfloat va = vfloat::load(a), vb = vfloat::load(b);
    int wrong = 0;
    min(va, vb).store(out);
    for (int i = 0; i < W; ++i) wrong += !sameBits(out[i], a[i] < b[i] ? a[i] : b[i]);
    max(va, vb).store(out);
    for (int i = 0; i < W; ++i) wrong += !sameBits(out[i], a[i] > b[i] ? a[i] : b[i]);
    (va * vb + va / vb - vb).store(out);
    for (int i = 0; i < W; ++i) wrong += !sameBits(out[i], a[i] * b[i] + a[i] / b[i] - b[i]);
    vfloat::loadBytes(bytes).store(out);
    for (int i = 0; i < W; ++i) wrong += out[i] != static_cast<float>(bytes[i]);
    const uint32_t lt = (va < vb).bits(), le = (va <= vb).bits(), gt = (va > vb).bits(), ge = (va >= vb).bits(),
                   eq = (va == va).bits();
    for (int i = 0; i < W; ++i) {
        wrong += static_cast<bool>(lt >> i & 1u) != (a[i] < b[i]);
        wrong += static_cast<bool>(le >> i & 1u) != (a[i] <= b[i]);
        wrong += static_cast<bool>(gt >> i & 1u) != (a[i] > b[i]);
        wrong += static_cast<bool>(ge >> i & 1u) != (a[i] >= b[i]);
        wrong += static_cast<bool>(eq >> i & 1u) != (a[i] == a[i]);  // false on NaN
    }
    const uint32_t all = W == 32 ? ~0u : (1u << W) - 1u;
    for (const uint32_t bits : {0u, all, 0x5555u & all, 0x8001u & all, 1u}) {
        const vmask m = vmask::fromBits(bits);
        wrong += m.bits() != bits || (!m).bits() != (~bits & all);
        wrong += (m & vmask::fromBits(lt)).bits() != (bits & lt) || (m | vmask::fromBits(lt)).bits() != (bits | lt);
        wrong += platform::any(m) != (bits != 0) || platform::none(m) != (bits == 0);
        select(m, va, vb).store(out);
        for (int i = 0; i < W; ++i) wrong += !sameBits(out[i], bits >> i & 1u ? a[i] : b[i]);
    }
    for (int i = 0; i < W; ++i) a[i] = static_cast<float>((i * 7) % W) - 3.0f;
    CHECK(platform::reduceMin(vfloat::load(a)) == -3.0f);
    CHECK(platform::reduceMax(vfloat::load(a)) == static_cast<float>(W - 1) - 3.0f);
    CHECK(platform::lowestBit(0x50u) == 4);
    CHECK(platform::bitCount(0x51u) == 3);
    CHECK(wrong == 0);
}

TEST_CASE("quantized bounds: rounded outward, and never a step looser than needed") {
    Rng rng(110, 0, 0);
    int loose = 0, cut = 0, cases = 0;
    for (float scale : {1e-30f, 1e-6f, 1.0f, 1e6f, 1e30f}) {
        for (float offset : {0.0f, -3.0f, 1000.0f}) {
            for (int i = 0; i < 2000; ++i) {
                // A parent span and a child span inside it; a tenth of them flat.
                float lo = scale * (offset + 2.0f * rng.next1D() - 1.0f);
                float hi = i % 10 == 0 ? lo : lo + scale * rng.next1D() * (i % 3 == 0 ? 1e-5f : 1.0f);
                if (i % 7 == 0) hi = std::nextafter(lo, kInfinity);
                float a = lo + (hi - lo) * rng.next1D(), b = lo + (hi - lo) * rng.next1D();
                if (a > b) std::swap(a, b);
                a = std::max(a, lo);
                b = std::min(b, hi);
                const QuantizedAxis axis = makeQuantizedAxis(lo, hi);
                const uint8_t qa = quantizeDown(axis, a), qb = quantizeUp(axis, b);
                ++cases;
                cut += !(axis.origin == lo) || !(axis.dequantize(255) >= hi);
                cut += !(axis.dequantize(qa) <= a) || !(axis.dequantize(qb) >= b);
                loose += qa < 255 && axis.dequantize(static_cast<uint8_t>(qa + 1)) <= a;
                loose += qb > 0 && axis.dequantize(static_cast<uint8_t>(qb - 1)) >= b;
                // The step is the smallest power of two that spans the parent.
                if (axis.exponent > QuantizedAxis::kMinExponent) {
                    QuantizedAxis finer = axis;
                    --finer.exponent;
                    loose += finer.dequantize(255) >= hi;
                }
            }
        }
    }
    CAPTURE(cases);
    CHECK(cut == 0);
    CHECK(loose == 0);
}

TEST_CASE("wide nodes: the planes a traversal reads contain every child box; unused slots are never hit") {
    Rng rng(111, 0, 0);
    for (int count : {1, kWideWidth / 2 + 1, kWideWidth}) {
        CAPTURE(count);
        WideBuildNode build;
        for (int slot = 0; slot < count; ++slot) {
            const Vec3 center = 10.0f * random3(rng) - 5.0f;
            build.bounds[slot] = boxAround(center, 0.001f + rng.next1D());
            build.child[slot] = ChildRef::triangles(static_cast<uint32_t>(slot), 1);
            build.count = slot + 1;
        }
        const FloatNode floatNode(build);
        const QuantizedNode quantizedNode(build);
        CHECK(quantizedNode.validChildren() == (1u << count) - 1u);
        int escaping = 0;
        alignas(64) float planes[2][6][kWideWidth];
        for (int p = 0; p < 6; ++p) {
            for (int chunk = 0; chunk < kWideChunks; ++chunk) {
                floatNode.plane(p, chunk).store(planes[0][p] + chunk * platform::kSimdWidth);
                quantizedNode.plane(p, chunk).store(planes[1][p] + chunk * platform::kSimdWidth);
            }
        }
        for (int slot = 0; slot < count; ++slot) {
            for (int axis = 0; axis < 3; ++axis) {
                for (int layout = 0; layout < 2; ++layout) {
                    escaping += !(planes[layout][2 * axis][slot] <= build.bounds[slot].lo[axis]);
                    escaping += !(planes[layout][2 * axis + 1][slot] >= build.bounds[slot].hi[axis]);
                }
                escaping += planes[0][2 * axis][slot] != build.bounds[slot].lo[axis];  // floats: exact
            }
        }
        CHECK(escaping == 0);
        // Rays from everywhere, zero direction components included: hits only in used slots.
        int unusedHit = 0;
        for (int i = 0; i < 2000; ++i) {
            Vec3 dir = randomDirection(rng);
            if (i % 3 == 0) dir[i % 9 / 3] = 0.0f;
            const WideRay ray(Ray{20.0f * random3(rng) - 10.0f, dir}, true);
            alignas(64) float tEntry[kWideWidth];
            unusedHit += hitChildren(floatNode, ray.box, kInfinity, tEntry) >> count != 0;
            unusedHit += hitChildren(quantizedNode, ray.box, kInfinity, tEntry) >> count != 0;
        }
        CHECK(unusedHit == 0);
    }
}

TEST_CASE("accel layouts: names, RT_BVH_LAYOUT, and the default") {
    for (AccelLayout layout : kAccelLayouts) CHECK(parseAccelLayout(accelLayoutName(layout)) == layout);
    CHECK_FALSE(parseAccelLayout("wide").has_value());
    const char* saved = std::getenv("RT_BVH_LAYOUT");
    const std::string savedValue = saved ? saved : "";
    Scene scene;
    addTriangle(scene, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1));
    for (AccelLayout layout : kAccelLayouts) {
        setenv("RT_BVH_LAYOUT", accelLayoutName(layout), 1);
        CHECK(defaultAccelLayout() == layout);
        CHECK(std::string(buildAccel(scene)->stats().layout) == accelLayoutName(layout));
    }
    setenv("RT_BVH_LAYOUT", "octree", 1);
    CHECK_THROWS_AS(defaultAccelLayout(), InputError);
    unsetenv("RT_BVH_LAYOUT");
    CHECK(std::string(buildAccel(scene)->stats().layout) == accelLayoutName(defaultAccelLayout()));
    if (saved) setenv("RT_BVH_LAYOUT", savedValue.c_str(), 1);
}

// Counts the kernel calls that reach a layout, and the lanes that reach its packet
// kernels: what Accel's entry points let through.
class CountingAccel final : public Accel {
public:
    mutable int calls = 0;
    mutable PacketMask lastLanes = 0;
    AccelStats stats() const override { return {}; }

private:
    bool closestHit(const Ray&, Hit& hit) const override {
        ++calls;
        hit = Hit{1.0f, 0, 0.0f, 0.0f};
        return true;
    }
    bool anyHit(const Ray&) const override { return ++calls > 0; }
    PacketMask closestHitPacket(const RayPacket&, PacketMask active, HitPacket&) const override {
        ++calls;
        return lastLanes = active;
    }
    PacketMask anyHitPacket(const RayPacket&, PacketMask active) const override {
        ++calls;
        return lastLanes = active;
    }
};

TEST_CASE("rays with NaN or Inf components miss without reaching the tree") {
    const float nan = std::nanf(""), inf = kInfinity;
    const Ray good{Vec3(0.0f, 0.0f, -1.0f), Vec3(0.0f, 0.0f, 1.0f)};
    std::vector<Ray> broken;
    for (int axis = 0; axis < 3; ++axis) {
        for (float bad : {nan, inf, -inf}) {
            Ray r = good;
            r.org[axis] = bad;
            broken.push_back(r);
            r = good;
            r.dir[axis] = bad;
            broken.push_back(r);
        }
    }
    for (float tMax : {nan, 0.0f, -1.0f}) broken.push_back(Ray{good.org, good.dir, tMax});

    const CountingAccel counting;
    Hit hit;
    for (const Ray& r : broken) {
        CHECK_FALSE(Accel::queryable(r));
        CHECK_FALSE(counting.intersect(r, hit));
        CHECK_FALSE(counting.occluded(r));
    }
    CHECK(counting.calls == 0);
    CHECK(Accel::queryable(good));
    CHECK(Accel::queryable(Ray{Vec3(1e38f), Vec3(0.0f, -0.0f, 1.0f), inf}));  // huge, zeros, open ray: fine
    CHECK(counting.intersect(good, hit));
    CHECK(counting.occluded(good));
    CHECK(counting.calls == 2);

    // Packets: the broken lanes are taken out of the mask; none left, no call.
    RayPacket packet;
    for (int lane = 0; lane < kPacketSize; ++lane) packet.set(lane, lane % 2 ? broken[lane % broken.size()] : good);
    constexpr PacketMask kEven = 0x5555u & kAllLanes;
    HitPacket hits;
    CHECK(counting.intersectPacket(packet, kAllLanes, hits) == kEven);
    CHECK(counting.lastLanes == kEven);
    CHECK(counting.occludedPacket(packet, 0x2u) == 0);
    CHECK(counting.intersectPacket(packet, kAllLanes & ~kEven, hits) == 0);
    CHECK(counting.calls == 3);

    // The real layouts: a miss, the hit left untouched, nothing occluded.
    Scene scene;
    addTriangle(scene, Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0));
    for (const auto& accel : buildAllLayouts(scene)) {
        INFO(accel->stats().layout);
        for (const Ray& r : broken) {
            Hit untouched{-7.0f, 0xdeadbeefu, -3.0f, -5.0f};
            CHECK_FALSE(accel->intersect(r, untouched));
            CHECK(untouched.prim == 0xdeadbeefu);
            CHECK_FALSE(accel->occluded(r));
        }
        CHECK(accel->intersectPacket(packet, kAllLanes, hits) == kEven);
        CHECK(accel->occludedPacket(packet, kAllLanes) == kEven);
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
    const auto checkSameTree = [](const Bvh& a, const Bvh& b) {
        CHECK(a.primOrder == b.primOrder);
        REQUIRE(a.nodes.size() == b.nodes.size());
        bool same = true;
        for (size_t i = 0; i < a.nodes.size(); ++i) {
            same = same && a.nodes[i].first == b.nodes[i].first && a.nodes[i].count == b.nodes[i].count &&
                   a.nodes[i].bounds.lo == b.nodes[i].bounds.lo && a.nodes[i].bounds.hi == b.nodes[i].bounds.hi;
        }
        CHECK(same);
        CHECK(a.sahCost == b.sahCost);
        CHECK(a.depth == b.depth);
        CHECK(a.leafCount == b.leafCount);
    };
    SUBCASE("the same input gives the same tree") {
        const std::vector<Aabb> boxes = randomBoxes(6, 5000);
        checkSameTree(buildFromBoxes(boxes), buildFromBoxes(boxes));
    }
    SUBCASE("refs with rising ids: the tree of ids 0, 1, 2, ..., each id mapped") {
        // A cluster of identical boxes too: its median splits break ties by id.
        std::vector<Aabb> boxes = randomBoxes(9, 3000);
        boxes.insert(boxes.end(), 1000, boxAround(Vec3(0.3f), 0.1f));
        std::vector<PrimRef> refs;
        for (size_t i = 0; i < boxes.size(); ++i)
            refs.push_back(PrimRef::of(boxes[i], boxes[i].center(), uint32_t(3 * i + 7)));
        Bvh byRefs = buildBvh(std::move(refs));
        for (uint32_t& id : byRefs.primOrder) id = (id - 7) / 3;
        checkSameTree(buildFromBoxes(boxes), byRefs);
    }
    SUBCASE("the parallel build: the same tree on any thread count, the serial build's splits") {
        const std::vector<Aabb> boxes = randomBoxes(7, 20000);
        BvhBuildConfig parallel;
        parallel.parallelGrain = 64;  // 20000 / 64: about 300 subtree tasks
        BvhBuildConfig serial;
        serial.parallelGrain = 1 << 30;
        const int savedThreads = platform::threadCount();
        platform::setThreadCount(1);
        const Bvh one = buildFromBoxes(boxes, parallel);
        const Bvh reference = buildFromBoxes(boxes, serial);
        checkTreeInvariants(one, boxes, parallel);
        for (int threads : {2, 3}) {
            INFO(threads << " threads");
            platform::setThreadCount(threads);
            checkSameTree(one, buildFromBoxes(boxes, parallel));
        }
        platform::setThreadCount(savedThreads);
        // Only the node numbering differs from the serial build: the same splits, so
        // the same primitive order, leaves and depth, and the cost up to summation order.
        CHECK(one.primOrder == reference.primOrder);
        CHECK(one.nodes.size() == reference.nodes.size());
        CHECK(one.leafCount == reference.leafCount);
        CHECK(one.depth == reference.depth);
        CHECK(one.sahCost == doctest::Approx(reference.sahCost).epsilon(1e-12));
    }
    SUBCASE("nodes binned in chunks on the threads: the same tree on any thread count") {
        const std::vector<Aabb> boxes = randomBoxes(8, 140000);  // over twice the 32768-primitive chunk
        const int savedThreads = platform::threadCount();
        platform::setThreadCount(1);
        const Bvh one = buildFromBoxes(boxes);
        checkTreeInvariants(one, boxes, BvhBuildConfig{});
        for (int threads : {2, 3}) {
            INFO(threads << " threads");
            platform::setThreadCount(threads);
            checkSameTree(one, buildFromBoxes(boxes));
        }
        platform::setThreadCount(savedThreads);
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
        for (const auto& accel : buildAllLayouts(empty)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);
            Hit hit{-1.0f, 7u};
            CHECK_FALSE(accel->intersect(Ray{Vec3(0), Vec3(0, 0, 1)}, hit));
            CHECK(hit.prim == 7u);
            CHECK_FALSE(accel->occluded(Ray{Vec3(0), Vec3(0, 0, 1)}));
            CHECK(accel->stats().nodes == 0);
        }
    }
    SUBCASE("one triangle, one sphere, one of each") {
        Scene triangle;
        addTriangle(triangle, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1));
        Scene sphere;
        sphere.spheres.push_back(Sphere{Vec3(0.5f, 0.5f, 0.5f), 0.25f});
        Scene both = triangle;
        both.spheres = sphere.spheres;
        for (const Scene* scene : {&triangle, &sphere, &both}) checkRandomRays(*scene, 50, 2000);

        for (const auto& accel : buildAllLayouts(both)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);
            Hit hit;
            REQUIRE(accel->intersect(Ray{Vec3(0.5f, 0.5f, -1), Vec3(0, 0, 1)}, hit));
            CHECK(hit.prim == 1u);  // the sphere: ids continue after the triangles
            CHECK(hit.t == 1.25f);
            REQUIRE(accel->intersect(Ray{Vec3(0.1f, 0.1f, -1), Vec3(0, 0, 1)}, hit));
            CHECK(hit.prim == 0u);
            CHECK(hit.t == 2.0f);
            const AccelStats stats = accel->stats();
            CHECK(stats.nodes == (stats.width == 2 ? 2 * stats.leaves - 1 : 1));  // wide: one node, two leaves
            CHECK(stats.bytes > 0);
        }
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
        for (const auto& accel : buildAllLayouts(scene)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);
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
}

TEST_CASE("wide BVH: a tree at the depth limit, and every leaf size") {
    SUBCASE("a binary tree over 40 levels deep") {
        // Nested triangles of halving size; with two bins and leaves of one, every
        // split peels off one or two of the largest.
        Scene scene;
        // (Sizes 2^30 .. 2^-37: the area test squares the area, which must stay finite and non-zero.)
        for (int i = 0; i < 68; ++i) {
            const float size = std::ldexp(1.0f, 30 - i);
            addTriangle(scene, Vec3(0.0f), Vec3(size, 0, 0.5f * size), Vec3(0, size, size));
        }
        REQUIRE(scene.triangles.size() == 68);
        WideBvhConfig config;
        config.binary.binCount = 2;
        config.binary.maxLeafSize = 1;
        config.maxLeafPrimitives = 1;
        std::vector<Aabb> bounds;
        for (const Triangle& tri : scene.triangles) {
            Aabb box;
            for (uint32_t v : tri.v) box.extend(scene.positions[v]);
            bounds.push_back(box);
        }
        CHECK(buildFromBoxes(bounds, config.binary).depth > 40);
        for (WideNodeKind kind : {WideNodeKind::floatBoxes, WideNodeKind::quantizedBoxes}) {
            const std::unique_ptr<Accel> accel = buildWideBvh(scene, kind, config);
            CHECK(wideStackEntries(accel->stats().depth) <= kWideStackCapacity);
            Rng rng(62, 0, 0);
            std::vector<Ray> rays;
            for (int i = 0; i < 2000; ++i) {
                rays.push_back(randomRay(rng, scene));
                checkAgainstBruteForce(scene, *accel, rays.back());
            }
            checkPacketsAgainstSingleRays(scene, *accel, rays, rng);
        }
    }
    SUBCASE("leaves of one primitive up to a full block") {
        const Scene scene = randomSoup(63, 700, 30);
        for (int leaf : {1, 2, kWideWidth / 2, kWideWidth}) {
            for (WideNodeKind kind : {WideNodeKind::floatBoxes, WideNodeKind::quantizedBoxes}) {
                CAPTURE(leaf);
                WideBvhConfig config;
                config.maxLeafPrimitives = leaf;
                config.binary.maxLeafSize = std::min(leaf, config.binary.maxLeafSize);
                const std::unique_ptr<Accel> accel = buildWideBvh(scene, kind, config);
                Rng rng(64, 0, 0);
                std::vector<Ray> rays;
                for (int i = 0; i < 800; ++i) {
                    rays.push_back(randomRay(rng, scene));
                    checkAgainstBruteForce(scene, *accel, rays.back());
                }
                checkPacketsAgainstSingleRays(scene, *accel, rays, rng);
            }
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
        for (const auto& accel : buildAllLayouts(sphere)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);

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
                std::vector<Ray> packetRays;
                for (const Vec3& dir : dirs) {
                    const Ray ray{org, dir};
                    packetRays.push_back(ray);
                    Hit hit;
                    ++rays;
                    if (!accel->intersect(ray, hit) || !accel->occluded(ray)) {
                        ++escaped;
                    } else {
                        const float radiusAtHit = glm::length(org + hit.t * dir - center);
                        wrongDistance += std::fabs(radiusAtHit - scale) > 0.01f * scale;
                    }
                }
                // So packets never let a ray escape either.
                checkPacketsAgainstSingleRays(sphere, *accel, packetRays, rng);
            }
            CAPTURE(rays);
            CHECK(escaped == 0);
            CHECK(wrongDistance == 0);
        }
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
        for (const auto& accel : buildAllLayouts(grid)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);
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
            std::vector<Ray> packetRays;
            for (const Vec3& target : targets) {
                const float side = rng.next1D() < 0.5f ? 1.0f : -1.0f;
                const float height = 0.2f + rng.next1D();
                const Vec3 org = target + side * height * normal + 0.3f * (random3(rng) - 0.5f);
                const Ray ray{org, target - org};
                packetRays.push_back(ray);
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
                            packetRays.push_back(Ray{org, Vec3(0, 0, -1)});  // zero direction components
                            Hit hit;
                            missed += !accel->intersect(Ray{org, Vec3(0, 0, -1)}, hit);
                            missed += !accel->occluded(Ray{org, Vec3(0, 0, -1)});
                        }
                    }
                }
            }
            checkPacketsAgainstSingleRays(grid, *accel, packetRays, rng);
            CAPTURE(targets.size());
            CHECK(missed == 0);
            CHECK(wrongDistance == 0);
        }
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
            for (const auto& accel : buildAllLayouts(scene)) {
                const std::string layout = accel->stats().layout;
        CAPTURE(layout);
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
    }
    SUBCASE("from the vertices of a closed mesh") {
        const Scene scene = icosphere(3, 1.0f, Vec3(0.5f, 0.25f, 0));
        for (const auto& accel : buildAllLayouts(scene)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);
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
    }
    SUBCASE("from points on triangles (rounded off the plane): any hit is in (0, tMax]") {
        const Scene scene = icosphere(3, 1.0f, Vec3(0));
        for (const auto& accel : buildAllLayouts(scene)) {
            const std::string layout = accel->stats().layout;
        CAPTURE(layout);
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
}

TEST_CASE("occluded is open at tMax, intersect closed") {
    Scene scene;
    addTriangle(scene, Vec3(-1, -1, 3), Vec3(1, -1, 3), Vec3(0, 1, 3));
    scene.spheres.push_back(Sphere{Vec3(5, 0, 3), 1.0f});
    for (const auto& accel : buildAllLayouts(scene)) {
        const std::string layout = accel->stats().layout;
        CAPTURE(layout);
        std::vector<Ray> packetRays;
        for (const Vec3& org : {Vec3(0.1f, 0.2f, 0.3f), Vec3(5.2f, 0.1f, -0.7f)}) {
            Ray ray{org, glm::normalize(Vec3(org.x < 2 ? 0.0f : 5.0f, 0, 3) - org)};
            Hit hit;
            REQUIRE(accel->intersect(ray, hit));
            const float tHit = hit.t;
            ray.tMax = tHit;
            CHECK(accel->intersect(ray, hit));
            CHECK_FALSE(accel->occluded(ray));  // the blocker at exactly tMax is the target itself
            packetRays.push_back(ray);
            ray.tMax = std::nextafter(tHit, 0.0f);
            CHECK_FALSE(accel->intersect(ray, hit));
            CHECK_FALSE(accel->occluded(ray));
            packetRays.push_back(ray);
            ray.tMax = 0.999f * tHit;
            CHECK_FALSE(accel->occluded(ray));
            ray.tMax = std::nextafter(tHit, kInfinity);
            CHECK(accel->occluded(ray));
            packetRays.push_back(ray);
        }
        // The same limits in packets, in one group and in two.
        Rng rng(95, 0, 0);
        checkPacketsAgainstSingleRays(scene, *accel, packetRays, rng);
        std::vector<Ray> oneGroup;
        for (const Ray& ray : packetRays) {
            if (ray.org.x < 2) oneGroup.push_back(ray);
        }
        checkPacketsAgainstSingleRays(scene, *accel, oneGroup, rng);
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
    for (const auto& accel : buildAllLayouts(bunny)) {
        const std::string layout = accel->stats().layout;
        CAPTURE(layout);
        const AccelStats stats = accel->stats();
        MESSAGE("bunny, " << layout << " (width " << stats.width << "): " << stats.nodes << " nodes, "
                          << stats.leaves << " leaves, depth " << stats.depth << ", SAH cost " << stats.sahCost << ", "
                          << stats.bytes / 1024 << " KiB (" << double(stats.bytes) / bunny.triangles.size()
                          << " B/triangle), built in " << stats.buildSeconds * 1e3 << " ms");
        if (stats.width == 2) {
            CHECK(stats.nodes == 2 * stats.leaves - 1);
        } else {
            CHECK(stats.leaves <= static_cast<size_t>(stats.width) * stats.nodes);
            CHECK(stats.nodes < stats.leaves);
        }
        CHECK(stats.sahCost < 100.0);

        // From outside toward the centroid of every triangle, however tiny: the first
        // hit may be nearer (the bunny hides itself) but is never missing. (Not toward
        // vertices: one on the silhouette can be missed by a ray rounded past it.)
        // t may exceed 1 a little where the ray grazes the triangle.
        // In triangle order the rays are roughly coherent: packets of them must agree too.
        int missed = 0;
        Rng rng(100, 0, 0);
        for (const Vec3& eye : {Vec3(2, 1.5f, 2.5f), Vec3(-2.5f, -1, -2), Vec3(0.1f, 3, 0.2f)}) {
            std::vector<Ray> rays;
            for (const Triangle& tri : bunny.triangles) {
                const Vec3 centroid =
                    (bunny.positions[tri.v[0]] + bunny.positions[tri.v[1]] + bunny.positions[tri.v[2]]) / 3.0f;
                rays.push_back(Ray{eye, centroid - eye});
                Hit hit;
                missed += !accel->intersect(rays.back(), hit) || hit.t > 1.001f;
            }
            checkPacketsAgainstSingleRays(bunny, *accel, rays, rng);
        }
        CHECK(missed == 0);

        for (int i = 0; i < 60; ++i) checkAgainstBruteForce(bunny, *accel, randomRay(rng, bunny, 1.0f, Vec3(-0.5f)));
    }
}
