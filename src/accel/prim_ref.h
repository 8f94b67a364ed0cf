// A primitive as the BVH builder (bvh_build.h) takes and moves it: box, centroid and
// id together, so the passes over a node read one contiguous run of the array
// (partitioned in place) rather than gathering through a permutation from all over
// the inputs. Callers make them directly (accel/primitives.h), with no arrays of
// boxes and centroids alongside.
#pragma once
#include <cstdint>

#include "accel/aabb.h"
#include "platform/float4.h"

namespace rt {

// A box in four lanes (the fourth unused, 0): extending it is one vector min and max.
// Trivial to construct, so the builder's per-node bin arrays cost nothing until filled.
struct Box4 {
    platform::float4 lo, hi;

    static Box4 of(const Vec3& lo, const Vec3& hi) {
        Box4 box;
        box.lo = platform::float4{lo.x, lo.y, lo.z, 0.0f};
        box.hi = platform::float4{hi.x, hi.y, hi.z, 0.0f};
        return box;
    }
    static Box4 of(const Aabb& box) { return of(box.lo, box.hi); }
    static Box4 empty() { return of(Vec3(kInfinity), Vec3(-kInfinity)); }
    void extend(const Box4& box) {
        lo = platform::min4(lo, box.lo);
        hi = platform::max4(hi, box.hi);
    }
    void extend(const Vec3& p) {
        const platform::float4 v{p.x, p.y, p.z, 0.0f};
        lo = platform::min4(lo, v);
        hi = platform::max4(hi, v);
    }
    Aabb aabb() const { return Aabb{Vec3(lo[0], lo[1], lo[2]), Vec3(hi[0], hi[1], hi[2])}; }
    // Aabb::halfArea of a box that is not empty.
    double halfArea() const {
        const double dx = double(hi[0]) - double(lo[0]), dy = double(hi[1]) - double(lo[1]),
                     dz = double(hi[2]) - double(lo[2]);
        return dx * dy + dy * dz + dz * dx;
    }
};

// The centroid must lie in the box; the id is what the tree's primOrder returns.
struct PrimRef {
    Box4 box;
    Vec3 centroid;
    uint32_t id;

    static PrimRef of(const Aabb& bounds, const Vec3& centroid, uint32_t id) {
        return PrimRef{Box4::of(bounds), centroid, id};
    }
};

}  // namespace rt
