// Orthonormal frame around a unit normal; local z is the normal.
#pragma once
#include "core/math.h"

namespace rt {

struct Frame {
    Vec3 s, t, n;

    Frame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}
    // Branchless basis of Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 2017.
    explicit Frame(const Vec3& normal) : n(normal) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        s = Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        t = Vec3(b, sign + n.y * n.y * a, -n.y);
    }

    Vec3 toLocal(const Vec3& w) const { return Vec3(glm::dot(w, s), glm::dot(w, t), glm::dot(w, n)); }
    Vec3 toWorld(const Vec3& w) const { return w.x * s + w.y * t + w.z * n; }
};

}  // namespace rt
