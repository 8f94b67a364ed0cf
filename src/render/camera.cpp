#include "render/camera.h"

#include "core/trig.h"
#include "core/warp.h"

namespace rt {

CameraRays::CameraRays(const Camera& c)
    : eye_(c.eye), forward_(glm::normalize(c.forward)),
      tanHalfY_(tanUpToHalfPi(0.5f * c.vfovDegrees * kPi / 180.0f)),
      invWidth_(1.0f / c.width), invHeight_(1.0f / c.height),
      lensRadius_(c.lensRadius), focusDistance_(c.focusDistance) {
    // Right-handed: right = forward x up, so +x of the image is to the viewer's right.
    right_ = glm::normalize(glm::cross(forward_, c.up));
    up_ = glm::cross(right_, forward_);
    tanHalfX_ = tanHalfY_ * float(c.width) / float(c.height);
}

Ray CameraRays::generate(float x, float y, Vec2 lensU) const {
    const float sx = (2.0f * x * invWidth_ - 1.0f) * tanHalfX_;
    const float sy = (1.0f - 2.0f * y * invHeight_) * tanHalfY_;
    Vec3 dir = sx * right_ + sy * up_ + forward_;
    Ray ray;
    ray.org = eye_;
    if (lensRadius_ > 0.0f) {
        // Thin lens: every ray through the lens meets the pinhole ray on the plane
        // of focus, focusDistance along the view axis.
        const Vec3 focusPoint = eye_ + dir * focusDistance_;
        const Vec2 lens = lensRadius_ * sampleConcentricDisk(lensU);
        ray.org = eye_ + lens.x * right_ + lens.y * up_;
        dir = focusPoint - ray.org;
    }
    ray.dir = glm::normalize(dir);
    return ray;
}

}  // namespace rt
