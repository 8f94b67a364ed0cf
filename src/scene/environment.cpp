#include "scene/environment.h"

#include <algorithm>
#include <cmath>

#include "core/trig.h"
#include "scene/hdr_image.h"
#include "scene/input_error.h"

namespace rt {

EnvironmentMap::EnvironmentMap(std::string path, int width, int height, std::vector<Spectrum> texels, float scale,
                               float rotationDegrees)
    : path_(std::move(path)), width_(width), height_(height), texels_(std::move(texels)), scale_(scale),
      rotationDegrees_(rotationDegrees) {
    if (scale != 1.0f)
        for (Spectrum& t : texels_) t *= scale;
    if (rotationDegrees != 0.0f) {
        const SinCos r = sinCosAngle(rotationDegrees * (kPi / 180.0f));
        cosRotation_ = r.cos;
        sinRotation_ = r.sin;
    }
}

size_t EnvironmentMap::texelIndex(const Vec3& d) const {
    // Into the map's frame: the rotation about +Y undone.
    const float x = cosRotation_ * d.x - sinRotation_ * d.z;
    const float z = sinRotation_ * d.x + cosRotation_ * d.z;
    // Own acos and atan2 (core/trig.h): the texel a direction sees is the same with any libm.
    const float theta = acosClamped(d.y);
    const float u = (z < 0.0f ? -atan2NonNegative(-z, x) : atan2NonNegative(z, x)) * (0.5f * kInvPi) + 0.5f;
    const int column = std::min(int(u * float(width_)), width_ - 1);
    const int row = std::min(int(theta * kInvPi * float(height_)), height_ - 1);
    return size_t(row) * width_ + size_t(std::max(column, 0));
}

Vec3 EnvironmentMap::direction(float u, float cosTheta) const {
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    const SinCos turn = sinCosTurns(u);  // of 2 pi u = phi + pi
    const float x = -sinTheta * turn.cos, z = -sinTheta * turn.sin;
    return Vec3(cosRotation_ * x + sinRotation_ * z, cosTheta, -sinRotation_ * x + cosRotation_ * z);
}

EnvironmentMap loadEnvironmentMap(const std::string& path, float scale, float rotationDegrees) {
    HdrImage image = readHdrImage(path);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const Spectrum t = image.pixels[i] * scale;
        if (!(t.x >= 0.0f && t.y >= 0.0f && t.z >= 0.0f) || !std::isfinite(t.x + t.y + t.z))
            throw InputError(path, 0,
                             "texel (" + std::to_string(i % image.width) + ", " + std::to_string(i / image.width) +
                                 ") is negative or not finite" +
                                 (scale != 1.0f ? " at scale " + std::to_string(scale) : std::string()) +
                                 " (row 0 the top)");
    }
    return EnvironmentMap(path, image.width, image.height, std::move(image.pixels), scale, rotationDegrees);
}

}  // namespace rt
