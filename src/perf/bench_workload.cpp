#include "perf/bench_workload.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "accel/accel.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "perf/checksum.h"
#include "perf/triangle_soup.h"
#include "platform/signals.h"
#include "platform/threads.h"
#include "scene/builtin.h"
#include "scene/load.h"

namespace rt::perf {

Scene rayCaseScene(const std::string& name) {
    Scene scene;
    if (name == "soup") {
        scene = triangleSoup(kSoupTriangles, kSoupSeed);
        frameCamera(scene);
    } else {
        makeBuiltinScene(name, scene);
    }
    return scene;
}

RayCaseResult runRayCase(const RayCase& spec, const std::vector<int>& threadCounts, int passes) {
    RayCaseResult result;
    result.spec = spec;
    const Scene scene = rayCaseScene(spec.scene);
    result.triangles = scene.triangles.size();
    result.spheres = scene.spheres.size();
    platform::setThreadCount(threadCounts.back());
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const AccelStats accelStats = accel->stats();
    result.layout = accelStats.layout;
    result.buildSeconds = accelStats.buildSeconds;
    const RayWorkload w = makeRayWorkload(scene, *accel, spec.size);

    // The single-ray kernels' answers on the first thread count: what every later
    // pass, thread count and packet kernel must reproduce bit for bit.
    RayAnswers reference[kRayKindCount];
    RayAnswers answers;
    for (int kind = 0; kind < kRayKindCount; ++kind) result.kinds[kind].rays = raysOf(w, RayKind(kind)).count;
    for (size_t t = 0; t < threadCounts.size(); ++t) {
        platform::setThreadCount(threadCounts[t]);
        // A warm-up pass (-1), then the timed passes, each through every kind in turn: a slow
        // moment of the machine then falls on one pass of several kinds, which their spread
        // shows (render --bench --baseline), not on every pass of one kind.
        PassTimes times[kRayKindCount];
        for (int pass = -1; pass < passes; ++pass) {
            for (int kind = 0; kind < kRayKindCount; ++kind) {
                const RayKind k = RayKind(kind);
                const RaySet& set = raysOf(w, k);
                const RayKind single = k == kCameraPacket ? kCameraSingle : k == kShadowPacket ? kShadowSingle : k;
                RayKindResult& r = result.kinds[kind];
                PassTimes warmUp;
                tracePass(*accel, w, k, answers, pass < 0 ? warmUp : times[kind]);
                if (t == 0 && pass < 0) {
                    r.checksum = answersChecksum(set, answers);
                    if (k == single) reference[k] = answers;  // the singles come before their packets
                }
                r.mismatches += mismatches(set, answers, reference[single]);
            }
            if (platform::stopRequested()) {
                result.stopped = true;
                return result;
            }
        }
        for (int kind = 0; kind < kRayKindCount; ++kind) {
            RayKindResult& r = result.kinds[kind];
            r.seconds.push_back(times[kind].seconds());
            r.load.push_back(times[kind].wall / times[kind].seconds());
            r.passSeconds.push_back(times[kind].passes);
        }
    }
    return result;
}

RenderRun runRenderCase(const RenderCase& spec, int threads) {
    Scene scene;
    makeBuiltinScene(spec.scene, scene);
    scene.camera.width = scene.camera.height = spec.size;
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const LightSet lights(scene);
    const SceneView view{scene, *accel, lights};
    platform::setThreadCount(threads);  // before the integrator, as in render_command.cpp
    const std::unique_ptr<Integrator> integrator = makeIntegrator(spec.integrator, view, IntegratorSettings{});
    RenderSettings settings;
    settings.spp = spec.spp;
    settings.seed = spec.seed;
    settings.sampler = spec.sampler;
    Film film(spec.size, spec.size);
    RenderRun run;
    int passStart = 0;
    double passStartSeconds = 0.0;
    const ProgressFn timePass = [&](int done, int, double seconds) {
        const double paths = double(done - passStart) * spec.size * spec.size;
        run.passMpaths.push_back(paths / (seconds - passStartSeconds) * 1e-6);
        passStart = done;
        passStartSeconds = seconds;
    };
    const std::clock_t cpuStart = std::clock();  // all threads' processor time
    run.stats = render(view, *integrator, settings, film, timePass);
    const double cpuSeconds = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    run.cpuUse = cpuSeconds / (run.stats.seconds * threads);
    run.checksum = filmChecksum(film);
    return run;
}

Workload benchWorkload(double scale) {
    const auto raySize = [scale](int size) { return std::max(16, int(std::lround(size * std::sqrt(scale)))); };
    const auto spp = [scale](int n) { return std::max(1, int(std::lround(n * scale))); };
    Workload w;
    w.rayPasses = 5;
    w.rays = {{"cornell", raySize(512)}, {"soup", raySize(512)}};
    const SamplerKind independent = SamplerKind::Independent, sobol = SamplerKind::Sobol;
    // 3 to 4 s each on one Zen 4 core: cornell (area light, diffuse) with both
    // samplers; Phong, mirror and glass spheres; a mirror sphere's caustics; a sun.
    w.renders = {{"cornell", "pt-mis", independent, 1, 256, spp(64)},
                 {"cornell", "pt-mis", sobol, 1, 256, spp(64)},
                 {"cornell-area-spheres", "pt-mis", independent, 1, 256, spp(32)},
                 {"cornell-mirror-area", "pt-mis", independent, 1, 256, spp(32)},
                 {"cornell-sun", "pt-mis", independent, 1, 256, spp(32)}};
    return w;
}

}  // namespace rt::perf
