// Writes the sun-and-sky scene of the environment sampling measurement (bench/README.md,
// "Environment light"): DIR/sun-sky.pfm, a 512 x 256 map (bench/sun_sky.h) with a sun of
// 1.5 degrees radius and radiance 10000 at 40 degrees elevation, and DIR/sun-sky.scene, a
// diffuse ground plane and a sphere under it.
//
//     build/bench/sun_sky DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench/sun_sky.h"
#include "platform/image.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: sun_sky DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const float elevation = 40.0f * (rt::kPi / 180.0f), azimuth = 0.6f;
    const rt::Vec3 sun(std::cos(elevation) * std::cos(azimuth), std::sin(elevation),
                       std::cos(elevation) * std::sin(azimuth));
    const int w = 512, h = 256;
    const std::vector<rt::Spectrum> texels = rt::bench::sunAndSky(w, h, sun, 1.5f, 10000.0f);
    std::string error = platform::writePfm(dir + "/sun-sky.pfm", w, h, &texels[0].x);
    if (error.empty())
        error = platform::replaceFileContents(dir + "/sun-sky.scene",
                                              "# bench/sun_sky.cpp: a diffuse ground and sphere under a sun and sky\n"
                                              "camera eye 0 1.6 -6 target 0 0.6 0 fov 40\n"
                                              "film 128 128\n"
                                              "environment sun-sky.pfm\n"
                                              "material ground kd 0.5 0.5 0.5\n"
                                              "material red kd 0.6 0.15 0.1\n"
                                              "quad -8 0 -8  -8 0 8  8 0 8  8 0 -8 ground\n"
                                              "sphere 0 1 0 1 red\n");
    if (!error.empty()) {
        std::fprintf(stderr, "sun_sky: %s\n", error.c_str());
        return 1;
    }
    std::printf("%s/sun-sky.scene\n", dir.c_str());
    return 0;
}
