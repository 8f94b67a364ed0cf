// The ray-query interface the integrators see. It knows triangles, spheres and
// rays, nothing of materials or lights. Primitive ids: triangles 0..T-1 in the
// order given, then spheres T..T+S-1.
#pragma once
#include <cstddef>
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
    virtual bool intersect(const Ray& ray, Hit& hit) const = 0;
    // Whether anything is hit with t in (0, ray.tMax); stops at the first hit found.
    virtual bool occluded(const Ray& ray) const = 0;
    virtual AccelStats stats() const = 0;

    // intersect() for every lane of `active`: lane i of hits gets what intersect()
    // would return for rays.ray(i). Returns the lanes that hit; lanes that miss and
    // lanes outside `active` are left untouched. Same results as single rays, bit
    // for bit. This default loops over single rays; layouts with a packet kernel
    // override it.
    virtual PacketMask intersectPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const;
    // occluded() for every lane of `active`; returns the occluded lanes (a subset of active).
    virtual PacketMask occludedPacket(const RayPacket& rays, PacketMask active) const;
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
// Throws std::invalid_argument for any other value of RT_BVH_LAYOUT.
AccelLayout defaultAccelLayout();

// Binned-SAH BVH over the scene's triangles and spheres, in defaultAccelLayout().
std::unique_ptr<Accel> buildAccel(const Scene& scene);
std::unique_ptr<Accel> buildAccel(const Scene& scene, AccelLayout layout);

}  // namespace rt
