// Random points and directions for tests, from the renderer's own Rng.
#pragma once
#include "core/rng.h"
#include "core/warp.h"

namespace rt::test {

// Draws in separate statements: the order in which function arguments are
// evaluated differs between compilers, and the tests must not.
inline Vec2 random2(Rng& rng) {
    const float x = rng.next1D();
    return Vec2(x, rng.next1D());
}
inline Vec3 random3(Rng& rng) {
    const Vec2 xy = random2(rng);
    return Vec3(xy, rng.next1D());
}
inline Vec3 randomDirection(Rng& rng) { return sampleUniformSphere(random2(rng)); }

}  // namespace rt::test
