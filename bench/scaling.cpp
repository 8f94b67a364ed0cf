// Cost against scene size: BVH build time, bytes per triangle, ray throughput and time
// to the first pixel for one procedural surface from 10^3 to 10^7 triangles (no files
// needed), on one thread, in the default layout. The normalised columns say how the
// curve departs from its ideal shape: a build of N log N (build ns / (N log2 N) flat)
// and traversal of log N (diffuse ns a ray / log2 N flat).
//   build/bench/scaling [MAX_TRIANGLES]   (default 10000000; make bench-scaling)
// Build times are wall and CPU seconds (on one thread the CPU seconds are the build's own
// on a busy machine); ray figures are the fastest passes (tracePass), so they hold too.
// The surface is a height field (two octaves of waves) of n x n quads on [0, 1]^2, two
// triangles each, seen obliquely from above under a sun: every size is the same picture.
// Rays: 256 x 256 camera rays and from every camera hit one diffuse bounce
// (src/perf/ray_workload.h), the fastest of 5 passes after a warm-up. First pixel: from
// the scene in memory to the first 16x16 tile rendered at 1 spp (BVH build, light set,
// integrator, the tile), the part of a render's start-up that depends on the geometry
// (loading a file is the loader's, measured apart).
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <string>

#include "accel/accel.h"
#include "core/trig.h"
#include "perf/ray_workload.h"
#include "platform/memory.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/renderer.h"

namespace {

using namespace rt;

constexpr int kRaySide = 256;
constexpr int kPasses = 5;

// About `triangles` triangles (2 n^2 for n = ceil(sqrt(triangles / 2))).
Scene heightField(long triangles) {
    const int n = std::max(1, int(std::ceil(std::sqrt(double(triangles) / 2.0))));
    Scene scene;
    scene.name = "height field";
    Material ground;
    ground.name = "ground";
    ground.kd = Spectrum(0.7f);
    scene.addMaterial(ground);
    scene.positions.reserve(size_t(n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const float x = float(i) / float(n), z = float(j) / float(n);
            const float y = 0.04f * sinCosAngle(40.0f * x).sin * sinCosAngle(30.0f * z).cos +
                            0.1f * sinCosAngle(3.0f * x + 2.0f * z).sin;
            scene.positions.emplace_back(x, y, z);
        }
    }
    scene.triangles.reserve(size_t(2) * n * n);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
            scene.addTriangle({{a, c, b}, 0});
            scene.addTriangle({{b, c, d}, 0});
        }
    }
    scene.directionalLights.push_back({glm::normalize(Vec3(0.3f, -1.0f, 0.5f)), Spectrum(3.0f)});
    scene.camera.eye = Vec3(0.5f, 0.9f, -0.5f);
    scene.camera.forward = Vec3(0.5f, 0.0f, 0.45f) - scene.camera.eye;
    scene.camera.vfovDegrees = 40.0f;
    scene.camera.width = scene.camera.height = kRaySide;
    scene.cameraSet = true;
    return scene;
}

double megaRaysPerSecond(const Accel& accel, const perf::RayWorkload& w, perf::RayKind kind) {
    perf::RayAnswers answers;
    perf::PassTimes warmUp, best;
    perf::tracePass(accel, w, kind, answers, warmUp);
    for (int pass = 0; pass < kPasses; ++pass) perf::tracePass(accel, w, kind, answers, best);
    return double(raysOf(w, kind).count) / best.seconds() * 1e-6;
}

// The accelerator, built on the way from the scene in memory to its first 16x16 tile at
// 1 spp, and the seconds that took (wall and CPU).
struct FirstPixel {
    std::unique_ptr<Accel> accel;
    double buildCpuSeconds = 0.0;
    double seconds = 0.0;
};

FirstPixel firstPixel(const Scene& scene) {
    FirstPixel f;
    platform::Timer timer;
    // CPU seconds as well: on one thread they are the build's own, however busy the machine.
    const std::clock_t start = std::clock();
    f.accel = buildAccel(scene);
    f.buildCpuSeconds = double(std::clock() - start) / CLOCKS_PER_SEC;
    const LightSet lights(scene, LightSelection::Auto, TriangleSampling::Adaptive, EnvironmentSampling::Importance);
    const SceneView view{scene, *f.accel, lights};
    const std::unique_ptr<Integrator> integrator = makeIntegrator("pt-mis", view, {});
    Film film(16, 16);  // the image's top-left tile: the camera keeps the scene's raster
    RenderSettings settings;
    settings.spp = 1;
    render(view, *integrator, settings, film, nullptr);
    f.seconds = timer.seconds();
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    const long most = argc > 1 ? std::atol(argv[1]) : 10000000L;
    platform::setThreadCount(1);
    std::printf("| triangles | build s (CPU s) | build CPU ns / (N log2 N) | scene + BVH bytes / triangle | camera packets Mrays/s "
                "| diffuse Mrays/s | diffuse ns / log2 N | first pixel s | peak RSS MiB |\n"
                "|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (long target = 1000; target <= most; target *= 10) {
        const Scene scene = heightField(target);
        const double n = double(scene.triangles.size()), log2n = std::log2(n);
        const FirstPixel first = firstPixel(scene);
        const Accel& accel = *first.accel;
        const AccelStats stats = accel.stats();
        const SceneBytes bytes = sceneBytes(scene);
        const perf::RayWorkload w = perf::makeRayWorkload(scene, accel, kRaySide);
        const double camera = megaRaysPerSecond(accel, w, perf::kCameraPacket);
        const double diffuse = megaRaysPerSecond(accel, w, perf::kDiffuse);
        std::printf("| %.0f | %.3f (%.3f) | %.1f | %.1f | %.2f | %.2f | %.1f | %.3f | %.0f |\n", n, stats.buildSeconds,
                    first.buildCpuSeconds, first.buildCpuSeconds * 1e9 / (n * log2n), double(stats.bytes + bytes.geometry) / n, camera,
                    diffuse, 1e3 / diffuse / log2n, first.seconds, double(platform::peakResidentBytes()) / (1 << 20));
        std::fflush(stdout);
    }
    return 0;
}
