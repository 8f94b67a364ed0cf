// Component-wise closeness of two vectors (colours, points), printing both when it fails.
#pragma once
#include <doctest/doctest.h>

#include <cmath>

#include "core/math.h"

namespace rt::test {

inline void checkNear(const Vec3& a, const Vec3& b, float tolerance = 1e-5f) {
    CAPTURE(a.x);
    CAPTURE(a.y);
    CAPTURE(a.z);
    CAPTURE(b.x);
    CAPTURE(b.y);
    CAPTURE(b.z);
    CHECK(std::fabs(a.x - b.x) <= tolerance);
    CHECK(std::fabs(a.y - b.y) <= tolerance);
    CHECK(std::fabs(a.z - b.z) <= tolerance);
}

}  // namespace rt::test
