// Octahedral 32-bit normals (core/packed_normal.h) against the vectors they pack: the
// angle between the two over a dense sweep of the sphere, the poles, the axes and the
// octahedron's folded edges, and that what comes back is unit length.
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "core/packed_normal.h"
#include "core/rng.h"

using namespace rt;

namespace {

double angleBetween(const Vec3& a, const Vec3& b) {
    const glm::dvec3 da(a), db(b);
    // atan2 of the cross and dot products keeps small angles accurate.
    return std::atan2(glm::length(glm::cross(da, db)), glm::dot(da, db));
}

struct Worst {
    double angle = 0.0, lengthError = 0.0;
    void add(const Vec3& unit) {
        const Vec3 back = unpackNormal(packNormal(unit));
        angle = std::fmax(angle, angleBetween(unit, back));
        lengthError = std::fmax(lengthError, std::fabs(glm::length(glm::dvec3(back)) - 1.0));
    }
};

}  // namespace

TEST_CASE("packed normals come back within kPackedNormalMaxAngle, unit length, over the sphere") {
    Worst worst;
    // A latitude-longitude sweep dense enough to land between many grid points of
    // every octant (the grid step is about 3e-5 of the square).
    const int n = 1500;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            const double theta = 3.14159265358979323846 * i / n, phi = 3.14159265358979323846 * j / n;
            const Vec3 v(glm::normalize(
                glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta))));
            worst.add(v);
        }
    Rng rng(7, 0, 0);
    for (int i = 0; i < 200000; ++i) {
        const Vec3 v(rng.next1D() * 2.0f - 1.0f, rng.next1D() * 2.0f - 1.0f, rng.next1D() * 2.0f - 1.0f);
        if (glm::dot(v, v) > 1e-6f) worst.add(glm::normalize(v));
    }
    CAPTURE(worst.angle);
    CHECK(worst.angle <= kPackedNormalMaxAngle);
    // The bound is not loose by orders of magnitude either: half a grid step.
    CHECK(worst.angle > 0.3 * kPackedNormalMaxAngle);
    CHECK(worst.lengthError < 3e-7);
}

TEST_CASE("packed normals keep the axes, and both sides of every fold, exactly or nearly") {
    for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1),
                             Vec3(0, 0, -1)})
        CHECK(unpackNormal(packNormal(axis)) == axis);
    // The equator (z = 0) is where the lower half folds over: signs of x and y survive.
    Worst worst;
    for (int j = 0; j < 4096; ++j) {
        const double phi = 2.0 * 3.14159265358979323846 * (j + 0.5) / 4096;
        for (const double z : {-1e-7, 0.0, 1e-7}) {
            const Vec3 v(glm::normalize(glm::dvec3(std::cos(phi), std::sin(phi), z)));
            const Vec3 back = unpackNormal(packNormal(v));
            CHECK((back.x >= 0.0f) == (v.x >= 0.0f));
            CHECK((back.y >= 0.0f) == (v.y >= 0.0f));
            worst.add(v);
        }
    }
    CHECK(worst.angle <= kPackedNormalMaxAngle);
}
