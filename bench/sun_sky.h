// A generated sun-and-sky environment (scene/environment.h's convention): a dim sky, a
// gradient from the horizon up, a darker ground below it, and a sun, a small disc of
// very high radiance. The measurement of environment importance sampling
// (bench/sun_sky.cpp, bench/README.md) and tests/environment_test.cpp use it.
#pragma once
#include <cmath>
#include <vector>

#include "core/math.h"

namespace rt::bench {

// The unit direction at the centre of texel (x, y) of a w x h equirectangular map.
inline Vec3 texelCentre(int x, int y, int w, int h) {
    const double theta = 3.14159265358979323846 * (y + 0.5) / h;
    const double phi = 2.0 * 3.14159265358979323846 * ((x + 0.5) / w - 0.5);
    return Vec3(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)), float(std::sin(theta) * std::sin(phi)));
}

// w x h texels, row 0 the top; the sun a disc of angular radius sunDegrees about sunDir (unit).
inline std::vector<Spectrum> sunAndSky(int w, int h, const Vec3& sunDir, float sunDegrees, float sunRadiance) {
    std::vector<Spectrum> texels;
    const float cosSun = std::cos(sunDegrees * (kPi / 180.0f));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vec3 d = texelCentre(x, y, w, h);
            Spectrum L = d.y > 0.0f ? Spectrum(0.3f, 0.4f, 0.8f) * (0.5f + 0.5f * d.y) : Spectrum(0.2f, 0.18f, 0.15f);
            if (glm::dot(d, sunDir) > cosSun) L = sunRadiance * Spectrum(1.0f, 0.9f, 0.8f);
            texels.push_back(L);
        }
    return texels;
}

}  // namespace rt::bench
