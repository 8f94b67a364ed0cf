// An environment map: the radiance of rays that escape the scene, by direction, from an
// equirectangular (latitude-longitude) image, as Blender's world texture maps one.
//
// Convention (+Y up, right = forward x up): the top image row is +Y, the bottom -Y; the
// image centre faces +X, and going right in the image turns from +X toward +Z (column
// u in [0, 1): phi = 2 pi (u - 1/2), direction (sin theta cos phi, cos theta, sin theta
// sin phi), theta = pi v from the top). Seen from inside, the image is not mirrored:
// standing at the centre looking +X with +Y up, the image's right half is on the right.
// This is Blender's equirectangular world mapping (u = 1/2 - atan2(y, x) / 2 pi, the
// centre toward Blender's +X, its +Z up) after the usual Z-up to Y-up export, where
// Blender's (x, y, z) is our (x, z, -y).
//
// `rotate D` turns the whole environment by D degrees about +Y, right-handed (counter-
// clockwise seen from above): the image centre then faces (cos D, 0, -sin D).
// Lookups are nearest-texel (box filtered), so the light's sampling density, which is
// constant per texel, matches the radiance exactly.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/math.h"

namespace rt {

class EnvironmentMap {
public:
    EnvironmentMap() = default;
    // texels: width x height, row 0 the top; radiance = texel x scale.
    EnvironmentMap(std::string path, int width, int height, std::vector<Spectrum> texels, float scale,
                   float rotationDegrees);

    bool empty() const { return texels_.empty(); }
    const std::string& path() const { return path_; }
    int width() const { return width_; }
    int height() const { return height_; }
    float scale() const { return scale_; }
    float rotationDegrees() const { return rotationDegrees_; }
    // Radiance of texel (x, y), scale applied; row 0 the top.
    const Spectrum& texel(int x, int y) const { return texels_[size_t(y) * width_ + x]; }
    const Spectrum& texel(size_t index) const { return texels_[index]; }
    size_t bytes() const { return texels_.capacity() * sizeof(Spectrum); }

    // The texel (row-major index) that direction dirWorld (unit) looks up.
    size_t texelIndex(const Vec3& dirWorld) const;
    Spectrum radiance(const Vec3& dirWorld) const { return texels_[texelIndex(dirWorld)]; }

    // The unit world direction at map coordinates: u in [0, 1] from the left edge
    // (phi = 2 pi (u - 1/2) from the image centre), cos theta in [-1, 1] (+1 the top row).
    Vec3 direction(float u, float cosTheta) const;

private:
    std::string path_;
    int width_ = 0, height_ = 0;
    std::vector<Spectrum> texels_;
    float scale_ = 1.0f, rotationDegrees_ = 0.0f;
    float cosRotation_ = 1.0f, sinRotation_ = 0.0f;
};

// Reads PATH (.hdr or .pfm, scene/hdr_image.h) as an environment map. Throws InputError
// "PATH: problem" for a bad file or a negative or non-finite texel.
EnvironmentMap loadEnvironmentMap(const std::string& path, float scale, float rotationDegrees);

}  // namespace rt
