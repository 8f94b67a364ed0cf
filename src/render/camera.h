// Primary rays of a pinhole or thin-lens camera. Raster coordinates are continuous,
// x to the right, y = 0 at the TOP row; pixel (px, py) covers [px, px+1) x [py, py+1).
// The vertical field of view spans the image height; pixels are square.
#pragma once
#include "core/ray.h"
#include "scene/scene.h"

namespace rt {

class CameraRays {
public:
    explicit CameraRays(const Camera& camera);

    // Ray through raster point (x, y); lensU picks the point on the lens (ignored
    // for a pinhole). The direction is unit length.
    Ray generate(float x, float y, Vec2 lensU) const;
    // Whether generate uses lensU (a thin lens, not a pinhole).
    bool hasLens() const { return lensRadius_ > 0.0f; }

    const Vec3& right() const { return right_; }
    const Vec3& up() const { return up_; }
    const Vec3& forward() const { return forward_; }

private:
    Vec3 eye_, forward_, right_, up_;
    float tanHalfY_, tanHalfX_;
    float invWidth_, invHeight_;
    float lensRadius_, focusDistance_;
};

}  // namespace rt
