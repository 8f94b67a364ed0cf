// Whole-renderer throughput on the built-in scenes, 1 thread and all threads side by
// side in one process (the machine is shared and noisy: compare ratios, not seconds).
//   build/bench/render_speed [SPP] [SIZE]
#include <cstdio>
#include <cstdlib>

#include "accel/accel.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "platform/threads.h"
#include "render/renderer.h"
#include "scene/builtin.h"

namespace {

rt::RenderStats renderOnce(const rt::Scene& scene, int spp, int threads) {
    const std::unique_ptr<rt::Accel> accel = rt::buildAccel(scene);
    const rt::LightSet lights(scene);
    const rt::SceneView view{scene, *accel, lights};
    const auto integrator = rt::makeIntegrator("pt-mis", view, rt::IntegratorSettings{});
    platform::setThreadCount(threads);
    rt::RenderSettings settings;
    settings.spp = spp;
    rt::Film film(scene.camera.width, scene.camera.height);
    return rt::render(view, *integrator, settings, film, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
    const int spp = argc > 1 ? std::atoi(argv[1]) : 8;
    const int size = argc > 2 ? std::atoi(argv[2]) : 256;
    const int all = platform::hardwareThreads();
    std::printf("%-22s %8s %12s %12s %12s %8s\n", "scene", "threads", "Mpaths/s", "Mrays/s", "rays/path", "scaling");
    for (const rt::BuiltinSceneInfo& info : rt::builtinScenes()) {
        rt::Scene scene;
        rt::makeBuiltinScene(info.name, scene);
        scene.camera.width = scene.camera.height = size;
        double single = 0.0;
        for (int threads : {1, all}) {
            const rt::RenderStats s = renderOnce(scene, spp, threads);
            const double pathsPerSecond = double(s.paths) / s.seconds;
            if (threads == 1) single = pathsPerSecond;
            std::printf("%-22s %8d %12.3f %12.3f %12.2f %8.2f\n", info.name, threads, pathsPerSecond * 1e-6,
                        double(s.rays) / s.seconds * 1e-6, double(s.rays) / double(s.paths), pathsPerSecond / single);
            if (all == 1) break;
        }
    }
    return 0;
}
