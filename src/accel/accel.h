// The ray-query interface the integrators see. It knows triangles, spheres and
// rays, nothing of materials or lights. Primitive ids: triangles 0..T-1 in the
// order given, then spheres T..T+S-1.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "accel/ray_packet.h"
#include "core/ray.h"
#include "scene/scene.h"

namespace rt {

struct AccelStats {
    const char* layout = "";  // accelLayoutName of the layout
    int width = 2;            // children per inner node
    size_t nodes = 0;         // inner nodes (the binary layout: inner nodes and leaves)
    size_t leaves = 0;
    int depth = 0;
    double sahCost = 0.0;     // of the binary SAH tree every layout is built from
    double buildSeconds = 0.0;
    size_t bytes = 0;         // nodes, leaves and primitive data, as traversed
};

class Accel {
public:
    virtual ~Accel() = default;
    // Closest hit with t in (0, ray.tMax]; returns false and leaves hit untouched on a miss.
    bool intersect(const Ray& ray, Hit& hit) const { return queryable(ray) && closestHit(ray, hit); }
    // Whether anything is hit with t in (0, ray.tMax); stops at the first hit found.
    bool occluded(const Ray& ray) const { return queryable(ray) && anyHit(ray); }

    // intersect() for every lane of `active`: lane i of hits gets what intersect()
    // would return for rays.ray(i). Returns the lanes that hit; lanes that miss and
    // lanes outside `active` are left untouched. Same results as single rays, bit
    // for bit.
    PacketMask intersectPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const {
        active = queryableLanes(rays, active);
        return active ? closestHitPacket(rays, active, hits) : 0;
    }
    // occluded() for every lane of `active`; returns the occluded lanes (a subset of active).
    PacketMask occludedPacket(const RayPacket& rays, PacketMask active) const {
        active = queryableLanes(rays, active);
        return active ? anyHitPacket(rays, active) : 0;
    }

    virtual AccelStats stats() const = 0;

    // Whether a ray can hit anything: finite origin and direction components and
    // tMax > 0. The others (NaN or Inf from a broken path, a degenerate sample) miss
    // without touching the tree: a NaN slab test would visit every node.
    static bool queryable(const Ray& ray) {
        // 0 x is 0 for finite x and NaN for NaN or Inf, so the sum is 0 exactly when all
        // six are finite (one compare, no branch per component).
        const Vec3 zero = 0.0f * ray.org + 0.0f * ray.dir;
        return zero.x + zero.y + zero.z == 0.0f && ray.tMax > 0.0f;
    }
    // The lanes of `active` whose rays are queryable().
    static PacketMask queryableLanes(const RayPacket& rays, PacketMask active);

    // The float just below tMax > 0 (+inf: the largest finite one): any-hit queries
    // are open at tMax.
    static float openEnd(float tMax) { return nextFloatDown(tMax); }

protected:
    // The layouts' kernels, called with queryable rays only.
    virtual bool closestHit(const Ray& ray, Hit& hit) const = 0;
    virtual bool anyHit(const Ray& ray) const = 0;
    // These loop over single rays; layouts with a packet kernel override them.
    virtual PacketMask closestHitPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const;
    virtual PacketMask anyHitPacket(const RayPacket& rays, PacketMask active) const;
};

// Node layouts, all built from the same binned-SAH binary tree:
//   binary     the binary tree itself, scalar traversal (the reference)
//   float      wide nodes (children per node = SIMD width, at least 4), float child boxes
//   quantized  the same wide nodes with 8-bit child boxes relative to the parent
enum class AccelLayout { binary, wideFloat, wideQuantized };
constexpr AccelLayout kAccelLayouts[] = {AccelLayout::binary, AccelLayout::wideFloat, AccelLayout::wideQuantized};

// "binary", "float", "quantized".
const char* accelLayoutName(AccelLayout layout);
std::optional<AccelLayout> parseAccelLayout(const std::string& name);

// The layout buildAccel(scene) uses: the environment variable RT_BVH_LAYOUT
// (binary|float|quantized) when set, else the fastest measured (bench/README.md).
// Throws InputError (one line; the command line exits 2) for any other value.
AccelLayout defaultAccelLayout();

// Binned-SAH BVH over the scene's triangles and spheres, in defaultAccelLayout(); two
// levels when the scene has instances (accel/instance_accel.h).
std::unique_ptr<Accel> buildAccel(const Scene& scene);
std::unique_ptr<Accel> buildAccel(const Scene& scene, AccelLayout layout);
// The one-level BVH over the scene's own triangles and spheres, its instances left out.
std::unique_ptr<Accel> buildFlatAccel(const Scene& scene, AccelLayout layout);

}  // namespace rt
