// Axis-aligned bounding box: the only geometry the BVH builder knows.
#pragma once
#include "core/math.h"

namespace rt {

struct Aabb {
    // The default box is empty (lo > hi on every axis), so extending it by
    // anything gives that thing's box.
    Vec3 lo{kInfinity};
    Vec3 hi{-kInfinity};

    bool isEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }

    void extend(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void extend(const Aabb& box) {
        lo = glm::min(lo, box.lo);
        hi = glm::max(hi, box.hi);
    }

    // Halves first: (lo + hi) would overflow for boxes near the float range.
    Vec3 center() const { return 0.5f * lo + 0.5f * hi; }

    bool contains(const Aabb& box) const {
        return glm::all(glm::lessThanEqual(lo, box.lo)) && glm::all(glm::lessThanEqual(box.hi, hi));
    }

    // Half the surface area: the SAH's hit probability is proportional to it
    // (MacDonald & Booth 1990). In double, so a box of huge coordinates does not
    // overflow and one of tiny coordinates does not underflow.
    double halfArea() const {
        if (isEmpty()) return 0.0;
        const DVec3 d = DVec3(hi) - DVec3(lo);
        return d.x * d.y + d.y * d.z + d.z * d.x;
    }
};

}  // namespace rt
