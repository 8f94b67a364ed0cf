// Instancing (scene/instance.h, accel/instance_accel.h): an instanced scene against the
// same scene flattened with `mesh` lines (the same transforms, so the same world
// triangles bit for bit): hits ray by ray, surface points, rendered images pixel by
// pixel; the two-level accel against a brute-force loop over every placed triangle, and
// any-hit against closest-hit; mirrored instances; emitting instances flattened; what
// the scene's other walkers (bounds, fingerprint, bytes, features, radiosity) make of
// instances. Bad `instance` lines: loader_bad_input_test.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/accel.h"
#include "accel/triangle_test.h"
#include "core/rng.h"
#include "core/spawn.h"
#include "core/warp.h"
#include "image_ztest.h"
#include "random_draws.h"
#include "light/light_set.h"
#include "render_harness.h"
#include "scene/features.h"
#include "scene/input_error.h"
#include "scene/instance.h"
#include "scene/load.h"
#include "scene/obj_loader.h"
#include "scene/recenter.h"
#include "scene/scene_fingerprint.h"
#include "scene/surface.h"
#include "scratch_dir.h"

namespace rt {
namespace {

using test::random2;
using test::random3;
using test::randomDirection;
using test::ScratchDir;

// An off-centre ellipsoid with its true normals as `vn`: no symmetry a mirror could
// hide, smooth shading to carry through the inverse transpose.
std::string ellipsoidObj(int rings, int segments) {
    std::ostringstream o;
    o.precision(9);
    const Vec3 centre(0.3f, 0.1f, 0.0f), radii(0.9f, 0.6f, 0.4f);
    for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j < segments; ++j) {
            const double phi = 2.0 * M_PI * j / segments;
            const DVec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            const DVec3 p = DVec3(centre) + DVec3(radii) * d;
            const DVec3 n = d / DVec3(radii);
            o << "v " << p.x << ' ' << p.y << ' ' << p.z << "\nvn " << n.x << ' ' << n.y << ' ' << n.z << "\n";
        }
    }
    auto at = [&](int i, int j) { return 1 + i * segments + (j % segments); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i > 0) o << "f " << a << "//" << a << ' ' << d << "//" << d << ' ' << c << "//" << c << "\n";
            if (i + 1 < rings) o << "f " << a << "//" << a << ' ' << c << "//" << c << ' ' << b << "//" << b << "\n";
        }
    return o.str();
}

struct Placement {
    const char* options;  // the transform and material options of the line
    bool mirrors;         // `mesh` refuses a negative scale: loadObj places these directly
    glm::mat4 transform;
    const char* material;  // or nullptr
};

// Scale, rotate, translate as the parser composes them.
glm::mat4 placed(float scale, Vec3 axis, float degrees, Vec3 translation) {
    return glm::translate(glm::mat4(1.0f), translation) *
           glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::normalize(axis)) *
           glm::scale(glm::mat4(1.0f), Vec3(scale));
}

std::vector<Placement> placements() {
    return {
        {"translate -2 0 0", false, placed(1.0f, {0, 1, 0}, 0.0f, {-2, 0, 0}), nullptr},
        {"scale 0.7 rotate 0 1 0 40 translate 0 0 1", false, placed(0.7f, {0, 1, 0}, 40.0f, {0, 0, 1}), nullptr},
        {"material red scale 1.3 rotate 1 1 0 75 translate 2 0.2 -0.5", false,
         placed(1.3f, {1, 1, 0}, 75.0f, {2, 0.2f, -0.5f}), "red"},
        {"scale -0.8 translate -1 0.3 -1.5", true, placed(-0.8f, {0, 1, 0}, 0.0f, {-1, 0.3f, -1.5f}), nullptr},
        {"material red scale -1.1 rotate 0 0 1 30 translate 1.2 -0.2 2", true,
         placed(-1.1f, {0, 0, 1}, 30.0f, {1.2f, -0.2f, 2}), "red"},
        {"scale 0.5 rotate 1 0 0 -60 translate -2.3 0.8 2", false, placed(0.5f, {1, 0, 0}, -60.0f, {-2.3f, 0.8f, 2}),
         nullptr},
    };
}

const char* kHeader =
    "camera eye 0 2.5 -7 target 0 0 0.3 fov 45\n"
    "film 24 24\n"
    "material white kd 0.7\n"
    "material red kd 0.7 0.25 0.2\n"
    "material lamp ke 6\n"
    "quad -4 -1 -4  -4 -1 4  4 -1 4  4 -1 -4 white\n"
    "quad -1 3 -1  1 3 -1  1 3 1  -1 3 1 lamp\n";

// The scene written with `instance` lines, loaded.
Scene instancedScene(const ScratchDir& dir, const std::string& extra = "") {
    std::string text = kHeader;
    for (const Placement& p : placements()) text += std::string("instance blob.obj ") + p.options + "\n";
    text += extra;
    std::vector<std::string> warnings;
    return loadScene(dir.write("instanced.scene", text), warnings);
}

// The same scene flattened: `mesh` lines, and loadObj itself for the mirrored ones.
Scene flattenedScene(const ScratchDir& dir) {
    std::string text = kHeader;
    for (const Placement& p : placements())
        if (!p.mirrors) text += std::string("mesh blob.obj ") + p.options + "\n";
    std::vector<std::string> warnings;
    Scene scene = loadScene(dir.write("flattened.scene", text), warnings);
    for (const Placement& p : placements()) {
        if (!p.mirrors) continue;
        ObjOptions options;
        options.transform = p.transform;
        if (p.material) options.material = 1;  // "red", second in the header
        loadObj(dir.file("blob.obj"), scene, warnings, options);
    }
    return scene;
}

std::string writeBlob(const ScratchDir& dir) { return dir.write("blob.obj", ellipsoidObj(10, 20)); }

// The hit triangle's world corners, in a canonical order (flattening may swap two).
using Corners = std::array<std::array<float, 3>, 3>;
Corners worldCorners(const Scene& scene, const Hit& hit) {
    Corners c;
    const Scene& mesh = hit.onInstance() ? *scene.prototypes[scene.instances[hit.instanceIndex()].prototype] : scene;
    const Triangle& tri = mesh.triangles[hit.prim];
    for (int k = 0; k < 3; ++k) {
        Vec3 p = mesh.positions[tri.v[size_t(k)]];
        if (hit.onInstance()) p = scene.instances[hit.instanceIndex()].toWorld.point(p);
        c[size_t(k)] = {p.x, p.y, p.z};
    }
    std::sort(c.begin(), c.end());
    return c;
}

// Rays of three kinds: from random points toward random directions, and aimed at random
// points of random triangles of the flattened scene (most of them meet an instance).
std::vector<Ray> testRays(const Scene& flat, int count) {
    Rng rng(7, 0, 0);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Vec3 org;
        for (int a = 0; a < 3; ++a) org[a] = -4.0f + 8.0f * rng.next1D();
        if (i % 3 == 0) {
            rays.push_back(Ray{org, randomDirection(rng)});
            continue;
        }
        const Triangle& tri = flat.triangles[std::min(flat.triangles.size() - 1, size_t(rng.next1D() * flat.triangles.size()))];
        const Vec2 b = sampleUniformTriangle(random2(rng));
        const Vec3 target = (1.0f - b.x - b.y) * flat.positions[tri.v[0]] + b.x * flat.positions[tri.v[1]] +
                            b.y * flat.positions[tri.v[2]];
        rays.push_back(Ray{org, glm::normalize(target - org)});
    }
    return rays;
}

TEST_CASE("instances: Affine::point is glm's matrix times (p, 1) bit for bit, and inverse undoes it") {
    Rng rng(3, 0, 0);
    for (const Placement& p : placements()) {
        const Affine a = Affine::fromMatrix(p.transform);
        const Affine inv = a.inverse();
        for (int i = 0; i < 100; ++i) {
            Vec3 x;
            for (int k = 0; k < 3; ++k) x[k] = 10.0f * rng.next1D() - 5.0f;
            const Vec3 glmPoint(p.transform * glm::vec4(x, 1.0f));
            CHECK(a.point(x) == glmPoint);
            const Vec3 back = inv.point(a.point(x));
            CHECK(glm::length(back - x) < 1e-5f);
        }
        CHECK((a.determinant() < 0.0f) == p.mirrors);
    }
}

TEST_CASE("instances: the two-level accel hits what the flattened scene's accel hits") {
    ScratchDir dir;
    writeBlob(dir);
    const Scene inst = instancedScene(dir);
    const Scene flat = flattenedScene(dir);
    REQUIRE(inst.prototypes.size() == 1);  // one file, loaded once
    REQUIRE(inst.instances.size() == placements().size());
    REQUIRE(flat.triangles.size() == inst.triangles.size() + instancedTriangleCount(inst));
    const std::vector<Ray> rays = testRays(flat, 6000);
    for (AccelLayout layout : kAccelLayouts) {
        const std::string layoutName = accelLayoutName(layout);
        CAPTURE(layoutName);
        const std::unique_ptr<Accel> a = buildAccel(inst, layout), b = buildAccel(flat, layout);
        int hits = 0, instanceHits = 0, mirroredHits = 0, disagree = 0;
        float worst = 0.0f;  // the largest t difference in units of the slack
        for (const Ray& ray : rays) {
            Hit hi, hf;
            const bool fi = a->intersect(ray, hi), ff = b->intersect(ray, hf);
            if (fi && ff && worldCorners(inst, hi) == worldCorners(flat, hf)) {
                ++hits;
                instanceHits += hi.onInstance();
                mirroredHits += hi.onInstance() && inst.instances[hi.instanceIndex()].mirrors();
                const SurfacePoint si = surfaceAt(inst, ray, hi), sf = surfaceAt(flat, ray, hf);
                // The object-space ray is the world ray rounded: its origin and direction
                // off by a few ulps of the coordinates, which moves t by that over the
                // cosine to the surface.
                const float cosine = std::fabs(glm::dot(ray.dir, sf.ng));
                const float slack = errorGamma(1) * (maxComponent(glm::abs(ray.org)) + hf.t) / cosine;
                worst = std::max(worst, std::fabs(hi.t - hf.t) / slack);
                CHECK(std::fabs(hi.t - hf.t) <= 8.0f * slack);  // 2.5 measured
                CHECK(glm::length(si.p - sf.p) <= 16.0f * slack + 2.0f * glm::length(si.pError + sf.pError));
                CHECK(glm::dot(si.ng, sf.ng) > 0.99999f);  // mirrored ones too: the same front side
                CHECK(glm::dot(si.ns, sf.ns) > 0.9999f);   // normals packed before or after the transform
                CHECK(inst.materials[si.material].kd == flat.materials[sf.material].kd);
                if (hi.onInstance()) CHECK(si.prim == kNoPrimitive);
            } else if (fi || ff) {
                // A ray through a shared edge or vertex may take either neighbour, and
                // one that grazes a silhouette may hit in one scene and not the other:
                // the rays differ by the transform's rounding.
                ++disagree;
                if (fi && ff) CHECK(std::fabs(hi.t - hf.t) <= 1e-3f * hf.t);
            }
        }
        INFO("hits " << hits << ", instance hits " << instanceHits << ", disagreements " << disagree
                     << ", worst t difference " << worst << " slack units");
        CHECK(instanceHits > 2000);  // the comparison is mostly about instances
        CHECK(mirroredHits > 500);
        // Edges are a measure-zero set: of 6000 rays, a few at most.
        CHECK(disagree <= 6);
    }
}

// Every own triangle and every placed triangle, the ray moved into each instance's
// object space as the accel moves it.
Hit bruteForce(const Scene& scene, const Ray& ray) {
    Hit closest;
    float tMax = ray.tMax;
    auto test = [&](const Scene& mesh, const Ray& r, uint32_t instance) {
        const WatertightRay wr(r.org, r.dir);
        for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            const Triangle& tri = mesh.triangles[t];
            TriangleHit th;
            if (intersectTriangle(wr, mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]],
                                  tMax, th)) {
                closest = Hit{th.t, t, th.u, th.v, instance};
                tMax = th.t;
            }
        }
    };
    test(scene, ray, 0);
    for (uint32_t i = 0; i < scene.instances.size(); ++i) {
        const Affine& m = scene.instances[i].toObject;
        test(*scene.prototypes[scene.instances[i].prototype], Ray{m.point(ray.org), m.vector(ray.dir), ray.tMax}, i + 1);
    }
    return closest;
}

TEST_CASE("instances: closest hits equal brute force, any-hit agrees with closest-hit") {
    ScratchDir dir;
    writeBlob(dir);
    const Scene inst = instancedScene(dir);
    const std::vector<Ray> rays = testRays(flattenedScene(dir), 1500);
    for (AccelLayout layout : kAccelLayouts) {
        const std::string layoutName = accelLayoutName(layout);
        CAPTURE(layoutName);
        const std::unique_ptr<Accel> accel = buildAccel(inst, layout);
        int ties = 0;
        for (const Ray& ray : rays) {
            Hit hit;
            const bool found = accel->intersect(ray, hit);
            const Hit ref = bruteForce(inst, ray);
            REQUIRE(found == ref.valid());
            if (!found) {
                CHECK(!accel->occluded(ray));
                continue;
            }
            // The same ray per instance and the same triangle test: the same t; the
            // triangle too, but for ties at a shared edge.
            CHECK(hit.t == ref.t);
            if (hit.prim != ref.prim || hit.instance != ref.instance) ++ties;
            Ray before = ray, after = ray;
            before.tMax = hit.t * (1.0f - 1e-5f);
            after.tMax = hit.t * (1.0f + 1e-5f);
            CHECK(!accel->occluded(before));
            CHECK(accel->occluded(after));
            Hit unused;
            CHECK(!accel->intersect(before, unused));
        }
        CHECK(ties <= 2);
    }
}

TEST_CASE("instances: packets answer as single rays, bit for bit, and leave other lanes alone") {
    ScratchDir dir;
    writeBlob(dir);
    const Scene inst = instancedScene(dir);
    std::vector<Ray> rays = testRays(flattenedScene(dir), 1600);
    // Camera-like packets too: 16 rays from one point into a small cone.
    for (int i = 0; i < 800; ++i)
        rays.push_back(Ray{Vec3(0, 2.5f, -7), glm::normalize(Vec3(-0.6f + 0.0015f * (i % 800), 0.2f - 0.0005f * i, 1))});
    for (size_t r = 0; r < rays.size(); r += 5) rays[r].tMax = 4.0f;  // some shadow-ray lengths
    for (AccelLayout layout : kAccelLayouts) {
        const std::string layoutName = accelLayoutName(layout);
        CAPTURE(layoutName);
        const std::unique_ptr<Accel> accel = buildAccel(inst, layout);
        int compared = 0;
        for (size_t first = 0; first + kPacketSize <= rays.size(); first += kPacketSize) {
            RayPacket packet;
            for (int lane = 0; lane < kPacketSize; ++lane) packet.set(lane, rays[first + size_t(lane)]);
            const PacketMask active = first % 3 ? kAllLanes : 0x5b6du;
            HitPacket hits;
            for (int lane = 0; lane < kPacketSize; ++lane) hits.set(lane, Hit{-1.0f, 7, 0.5f, 0.5f, 99});
            const PacketMask found = accel->intersectPacket(packet, active, hits);
            const PacketMask blocked = accel->occludedPacket(packet, active);
            for (int lane = 0; lane < kPacketSize; ++lane) {
                const Hit h = hits.hit(lane);
                Hit single;
                const bool inLane = active >> lane & 1u;
                const bool hit = inLane && accel->intersect(packet.ray(lane), single);
                CHECK(bool(found >> lane & 1u) == hit);
                CHECK(bool(blocked >> lane & 1u) == (inLane && accel->occluded(packet.ray(lane))));
                if (hit) {
                    ++compared;
                    CHECK(h.t == single.t);
                    CHECK(h.prim == single.prim);
                    CHECK(h.instance == single.instance);
                    CHECK(h.u == single.u);
                    CHECK(h.v == single.v);
                } else {
                    CHECK(h.t == -1.0f);  // untouched
                    CHECK(h.instance == 99);
                }
            }
        }
        CHECK(compared > 1000);
    }
    // So a render is the same image with camera packets or without.
    test::RenderJob job;
    job.spp = 2;
    const Film withPackets = test::renderScene(inst, job).film;
    job.cameraPackets = false;
    const Film without = test::renderScene(inst, job).film;
    CHECK(withPackets.rawSums() == without.rawSums());
}

TEST_CASE("instances: the same image as the flattened scene, pixel by pixel") {
    ScratchDir dir;
    writeBlob(dir);
    const Scene inst = instancedScene(dir);
    const Scene flat = flattenedScene(dir);
    test::RenderJob job;
    job.spp = 4;
    job.threads = 2;
    test::checkScenesAgree(flat, inst, job, 1001, "instanced against flattened");
}

// Rays from random points toward random points of random placed triangles.
std::vector<Ray> raysAtInstances(const Scene& scene, int count, float spread) {
    Rng rng(5, 0, 0);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Instance& instance = scene.instances[std::min(scene.instances.size() - 1, size_t(rng.next1D() * scene.instances.size()))];
        const Scene& proto = *scene.prototypes[instance.prototype];
        const Triangle& tri = proto.triangles[std::min(proto.triangles.size() - 1, size_t(rng.next1D() * proto.triangles.size()))];
        const Vec2 b = sampleUniformTriangle(random2(rng));
        const Vec3 target = instance.toWorld.point((1.0f - b.x - b.y) * proto.positions[tri.v[0]] +
                                                   b.x * proto.positions[tri.v[1]] + b.y * proto.positions[tri.v[2]]);
        const Vec3 org = target + spread * (random3(rng) - Vec3(0.5f));
        rays.push_back(Ray{org, glm::normalize(target - org)});
    }
    return rays;
}

TEST_CASE("instances: rays leaving an instance's surface never find it again") {
    ScratchDir dir;
    writeBlob(dir);
    Scene scene = instancedScene(dir);
    // Near the origin at scale 1, then 300 times larger and 2e4 from the origin, where
    // the transforms round far more than the triangle test's bound on t.
    for (const float scale : {1.0f, 300.0f}) {
        CAPTURE(scale);
        if (scale > 1.0f)
            for (Instance& i : scene.instances) {
                Affine a = i.toWorld;
                a.linear *= scale;
                a.translation = scale * a.translation + Vec3(2e4f, -1e4f, 5e3f);
                i = makeInstance(i.prototype, a, i.material);
            }
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        Rng rng(11, 0, 0);
        int spawned = 0, again = 0;
        for (const Ray& ray : raysAtInstances(scene, 3000, 8.0f * scale)) {
            Hit hit;
            if (!accel->intersect(ray, hit) || !hit.onInstance()) continue;
            const SurfacePoint sp = surfaceAt(scene, ray, hit);
            for (int k = 0; k < 4; ++k) {
                const Vec3 w = randomDirection(rng);  // both sides
                Hit next;
                ++spawned;
                if (accel->intersect(Ray{offsetRayOrigin(sp.p, sp.pError, sp.ng, w), w}, next) &&
                    next.instance == hit.instance && next.prim == hit.prim)
                    ++again;
            }
        }
        CHECK(spawned > 8000);
        CHECK(again == 0);
    }
}

TEST_CASE("instances: an emitting instance is flattened, mirrored ones with their fronts kept") {
    ScratchDir dir;
    writeBlob(dir);
    // A one-sided emitting quad as a mesh, placed mirrored: its front must stay the side
    // the flattened twin (loadObj with the same transform) emits from.
    dir.write("panel.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    const Scene inst = instancedScene(dir, "instance panel.obj material lamp scale -0.5 translate 0 2 0\n");
    CHECK(inst.instances.size() == placements().size());  // the panel was flattened
    CHECK(inst.instancesFlattened == 1);
    Scene twin;
    std::vector<std::string> warnings;
    ObjOptions options;
    options.transform = placed(-0.5f, {0, 1, 0}, 0.0f, {0, 2, 0});
    loadObj(dir.file("panel.obj"), twin, warnings, options);
    REQUIRE(twin.triangles.size() == 2);
    for (size_t t = 0; t < 2; ++t) {
        const Triangle& a = inst.triangles[inst.triangles.size() - 2 + t];
        const Triangle& b = twin.triangles[t];
        for (int k = 0; k < 3; ++k) CHECK(inst.positions[a.v[size_t(k)]] == twin.positions[b.v[size_t(k)]]);
        CHECK(inst.materials[a.material].emits());
    }
    // The light set sees it.
    const LightSet lights(inst, LightSelection::Power, TriangleSampling::Adaptive, EnvironmentSampling::Importance);
    const Features f = detectFeatures(inst, lights);
    CHECK(f.instances == placements().size());
    CHECK(f.instancesFlattened == 1);
    CHECK(f.instancedTriangles == instancedTriangleCount(inst));
    CHECK(f.smoothNormals);
}

TEST_CASE("instances: bounds, render origin, fingerprint, bytes and radiosity") {
    ScratchDir dir;
    writeBlob(dir);
    Scene inst = instancedScene(dir);
    const Scene flat = flattenedScene(dir);
    Vec3 lo, hi, flo, fhi;
    REQUIRE(geometryBounds(inst, lo, hi));
    REQUIRE(geometryBounds(flat, flo, fhi));
    CHECK(lo == flo);  // the placed vertices, so the framed camera is the flattened one's
    CHECK(hi == fhi);

    Fingerprint base, moved;
    addToFingerprint(base, inst);
    Scene other = inst;
    other.instances[2].toWorld.translation.x += 0.5f;
    addToFingerprint(moved, other);
    CHECK(base.value() != moved.value());

    // 60 more placements: a few hundred bytes each, not a copy.
    const SceneBytes before = sceneBytes(inst);
    for (int i = 0; i < 60; ++i) {
        Affine a;
        a.translation = Vec3(float(i), 5.0f, 0.0f);
        inst.instances.push_back(makeInstance(0, a));
    }
    const SceneBytes after = sceneBytes(inst);
    CHECK(after.geometry - before.geometry <= 60 * 2 * sizeof(Instance));  // the array's capacity doubles
    CHECK(after.normals == before.normals);
    const std::unique_ptr<Accel> big = buildAccel(inst), small = buildAccel(instancedScene(dir));
    CHECK(big->stats().bytes - small->stats().bytes < 60 * 200);

    // A far-away scene is moved near the origin with its instances: the hits move along.
    Scene far = instancedScene(dir);
    const Vec3 shift(3e4f, -2e4f, 1e4f);
    for (Instance& i : far.instances) {
        Affine a = i.toWorld;
        a.translation += shift;
        i = makeInstance(i.prototype, a, i.material);
    }
    for (Vec3& p : far.positions) p += shift;
    far.camera.eye += shift;
    const Vec3 origin = moveToRenderOrigin(far);
    CHECK(glm::length(origin - shift) < 10.0f);  // the eye clamped to the box: near the scene
    const std::unique_ptr<Accel> nearAccel = buildAccel(instancedScene(dir)), farAccel = buildAccel(far);
    const Vec3 offset = shift - origin;  // scene coordinates minus rendering ones, about
    int same = 0, total = 0;
    for (const Ray& ray : testRays(flat, 600)) {
        Hit a, b;
        const bool fa = nearAccel->intersect(ray, a), fb = farAccel->intersect(Ray{ray.org + offset, ray.dir}, b);
        total += fa;
        same += fa && fb && a.instance == b.instance && a.prim == b.prim;
    }
    CHECK(same >= total * 98 / 100);  // coordinates rounded at 3e4: edges shift by ulps

    test::RenderJob job;
    job.integrator = "radiosity";
    CHECK_THROWS_WITH_AS(test::renderScene(instancedScene(dir), job), doctest::Contains("radiosity: the scene has instances"),
                         InputError);
}

}  // namespace
}  // namespace rt
