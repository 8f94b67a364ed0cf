// Wide BVH storage: nodes of kWideWidth children whose boxes are tested together
// (Wald, Benthin & Boulos, "Getting Rid of Packets", IRT 2008; Dammertz, Hanika &
// Keller, "Shallow Bounding Volume Hierarchies for Fast SIMD Ray Tracing of
// Incoherent Rays", EGSR 2008), in two layouts:
//   FloatNode      child boxes as floats, one array per plane (structure of arrays)
//   QuantizedNode  child boxes as 8-bit offsets from the node's own box (quantize.h)
// and leaves of two kinds: TriangleBlock (kWideWidth triangles, structure of
// arrays, for the SIMD watertight test) and runs of WideSphere.
//
// Both node layouts present the same face to the kernels: plane(p, chunk) gives
// lanes [chunk * kSimdWidth, (chunk + 1) * kSimdWidth) of child plane p, where
// p = 2 * axis + (0: lower, 1: upper plane); validChildren() the slots in use.
#pragma once
#include <cstdint>
#include <type_traits>

#include "accel/aabb.h"
#include "accel/quantize.h"
#include "platform/simd.h"

namespace rt {

// Children per node and triangles per leaf block: the lane width, at least 4 (the
// scalar build runs 4-wide nodes in four one-lane steps).
constexpr int kWideWidth = platform::kSimdWidth < 4 ? 4 : platform::kSimdWidth;
constexpr int kWideChunks = kWideWidth / platform::kSimdWidth;
static_assert(kWideWidth % platform::kSimdWidth == 0);
static_assert(kWideWidth < 32, "child masks are uint32_t");

// Where a child slot points: an inner node, or a leaf of 1..32 triangles (one
// block) or spheres (consecutive WideSphere entries).
class ChildRef {
public:
    static constexpr int kMaxLeafCount = 32;
    static constexpr uint32_t kMaxLeafIndex = (1u << 25) - 1;

    ChildRef() = default;  // trivial, so traversal stacks cost nothing to declare
    static ChildRef inner(uint32_t node) { return ChildRef(node); }
    static ChildRef triangles(uint32_t block, int count) { return leaf(0, block, count); }
    static ChildRef spheres(uint32_t first, int count) { return leaf(kSpheres, first, count); }

    bool isInner() const { return (bits_ & kLeaf) == 0; }
    bool isSpheres() const { return (bits_ & kSpheres) != 0; }
    uint32_t index() const { return isInner() ? bits_ : bits_ & kMaxLeafIndex; }
    int count() const { return static_cast<int>((bits_ >> kCountShift) & 31u) + 1; }

private:
    static constexpr uint32_t kLeaf = 1u << 31;
    static constexpr uint32_t kSpheres = 1u << 30;
    static constexpr int kCountShift = 25;

    explicit ChildRef(uint32_t bits) : bits_(bits) {}
    static ChildRef leaf(uint32_t kind, uint32_t index, int count) {
        return ChildRef(kLeaf | kind | static_cast<uint32_t>(count - 1) << kCountShift | index);
    }

    uint32_t bits_;
};
static_assert(kWideWidth <= ChildRef::kMaxLeafCount);
static_assert(std::is_trivially_default_constructible_v<ChildRef>);

// A node as the collapse makes it, before conversion to a layout. Slots
// [0, count) are in use; the others keep the empty box.
struct WideBuildNode {
    Aabb bounds[kWideWidth];
    ChildRef child[kWideWidth] = {};
    int count = 0;
};

struct alignas(64) FloatNode {
    // Unused slots hold the empty box (lo = +inf, hi = -inf), which every ray
    // misses: (+inf - o) * d^-1 is +inf for the near plane whatever d's sign.
    float planes[6][kWideWidth];
    ChildRef child[kWideWidth];

    explicit FloatNode(const WideBuildNode& node) {
        for (int slot = 0; slot < kWideWidth; ++slot) {
            for (int axis = 0; axis < 3; ++axis) {
                planes[2 * axis][slot] = node.bounds[slot].lo[axis];
                planes[2 * axis + 1][slot] = node.bounds[slot].hi[axis];
            }
            child[slot] = node.child[slot];
        }
    }
    platform::vfloat plane(int p, int chunk) const {
        return platform::vfloat::load(planes[p] + chunk * platform::kSimdWidth);
    }
    static uint32_t validChildren() { return (1u << kWideWidth) - 1u; }
};

struct alignas(64) QuantizedNode {
    float origin[3];
    int8_t exponent[3];  // the step per axis, 2^exponent (quantize.h)
    uint8_t childCount;
    uint8_t q[6][kWideWidth];  // unused slots are masked by childCount, not by their boxes
    ChildRef child[kWideWidth];

    explicit QuantizedNode(const WideBuildNode& node) : childCount(static_cast<uint8_t>(node.count)) {
        Aabb box;
        for (int slot = 0; slot < node.count; ++slot) box.extend(node.bounds[slot]);
        for (int axis = 0; axis < 3; ++axis) {
            const QuantizedAxis frame = makeQuantizedAxis(box.lo[axis], box.hi[axis]);
            origin[axis] = frame.origin;
            exponent[axis] = static_cast<int8_t>(frame.exponent);
            for (int slot = 0; slot < kWideWidth; ++slot) {
                const bool used = slot < node.count;
                q[2 * axis][slot] = used ? quantizeDown(frame, node.bounds[slot].lo[axis]) : 0;
                q[2 * axis + 1][slot] = used ? quantizeUp(frame, node.bounds[slot].hi[axis]) : 0;
            }
        }
        for (int slot = 0; slot < kWideWidth; ++slot) child[slot] = node.child[slot];
    }
    // origin + q * step, the same two roundings as QuantizedAxis::dequantize.
    platform::vfloat plane(int p, int chunk) const {
        const int axis = p >> 1;
        return platform::vfloat::loadBytes(q[p] + chunk * platform::kSimdWidth) *
                   platform::vfloat(QuantizedAxis::stepOf(exponent[axis])) +
               platform::vfloat(origin[axis]);
    }
    uint32_t validChildren() const { return (1u << childCount) - 1u; }
};

static_assert(sizeof(FloatNode) % 64 == 0 && sizeof(QuantizedNode) % 64 == 0);

// kWideWidth triangles; a leaf of fewer repeats its last triangle in the spare lanes
// (same hit, same id, so no lane mask is needed).
struct alignas(4 * kWideWidth) TriangleBlock {
    float v[3][3][kWideWidth];  // [vertex][axis][lane]
    uint32_t prim[kWideWidth];  // scene primitive ids
};

struct WideSphere {
    Vec3 center;
    float radius;
    uint32_t prim;
};

}  // namespace rt
