// Per-scene kernels against the generic one (bench/README.md, "Per-scene kernels"): for
// every built-in scene and path tracer, the kernel render picks for the scene and the
// generic kernel (IntegratorSettings::forceGeneric) render the same SIZE x SIZE image on
// one thread, one sample per pixel at a time, in turns, ROUNDS times each. Each kernel's
// time is the sum over the samples of its fastest round: a round that another job on the
// machine slowed is measured again, so the ratio holds on a shared machine. Prints a
// Markdown table of paths/s and their ratio, and checks that the two kernels' films are
// equal bit for bit (exit 1 if not).
//
// usage: kernels [SIZE [SPP [ROUNDS]]]   (defaults 96 16 5)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/renderer.h"
#include "scene/builtin.h"

namespace {

int argOr(int argc, char** argv, int i, int fallback) { return argc > i ? std::atoi(argv[i]) : fallback; }

}  // namespace

int main(int argc, char** argv) {
    using namespace rt;
    const int size = argOr(argc, argv, 1, 96);
    const int spp = argOr(argc, argv, 2, 16);
    const int rounds = argOr(argc, argv, 3, 5);
    platform::setThreadCount(1);
    std::printf("| scene | method | kernel | generic Mpaths/s | specialised Mpaths/s | ratio | identical |\n"
                "|---|---|---|---|---|---|---|\n");
    bool allIdentical = true;
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        Scene scene;
        makeBuiltinScene(info.name, scene);
        scene.camera.width = scene.camera.height = size;
        const std::unique_ptr<Accel> accel = buildAccel(scene);
        const LightSet lights(scene);
        const SceneView view{scene, *accel, lights};
        for (const char* method : {"pt-mis", "pt-nee", "pt-bsdf"}) {
            IntegratorSettings generic;
            generic.forceGeneric = true;
            // [0] the kernel chosen for the scene, [1] the generic one.
            const std::unique_ptr<Integrator> kernels[2] = {makeIntegrator(method, view, IntegratorSettings{}),
                                                            makeIntegrator(method, view, generic)};
            double total[2] = {0.0, 0.0};
            bool identical = true;
            for (int sample = 0; sample < spp; ++sample) {
                RenderSettings settings;
                settings.firstSample = sample;
                settings.spp = sample + 1;
                double best[2] = {1e30, 1e30};
                std::vector<Film> films(2, Film(size, size));
                for (int r = 0; r < rounds; ++r) {
                    for (int k = 0; k < 2; ++k) {
                        films[k] = Film(size, size);
                        const platform::Timer timer;
                        render(view, *kernels[k], settings, films[k], nullptr);
                        best[k] = std::min(best[k], timer.seconds());
                    }
                }
                identical = identical && films[0].rawSums() == films[1].rawSums();
                for (int k = 0; k < 2; ++k) total[k] += best[k];
            }
            allIdentical = allIdentical && identical;
            const double paths = double(size) * size * spp * 1e-6;
            std::printf("| %s | %s | %s | %.3f | %.3f | %.3f | %s |\n", info.name, method, kernels[0]->kernel().c_str(),
                        paths / total[1], paths / total[0], total[1] / total[0], identical ? "yes" : "NO");
            std::fflush(stdout);
        }
    }
    return allIdentical ? 0 : 1;
}
