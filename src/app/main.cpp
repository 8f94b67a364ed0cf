// `render`: scene in, image out. Errors in the input exit 2 with one line on stderr.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "app/options.h"
#include "app/progress.h"
#include "app/summary.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "platform/cpu.h"
#include "platform/image.h"
#include "platform/signals.h"
#include "platform/threads.h"
#include "render/renderer.h"
#include "scene/builtin.h"
#include "scene/input_error.h"
#include "scene/load.h"

namespace rt {
namespace {

void printLists() {
    std::printf("built-in scenes:\n");
    for (const BuiltinSceneInfo& s : builtinScenes()) std::printf("  %-22s %s\n", s.name, s.description);
}

void printIntegrators() {
    std::printf("\nintegrators:\n");
    for (const IntegratorInfo& m : integrators()) std::printf("  %-22s %s\n", m.name, m.description);
}

void applyCameraOverrides(const Options& o, Camera& camera) {
    if (o.width) camera.width = *o.width;
    if (o.height) camera.height = *o.height;
    if (o.eye || o.target) {
        const Vec3 eye = o.eye.value_or(camera.eye);
        const Vec3 target = o.target.value_or(camera.eye + camera.forward);
        if (glm::length(target - eye) == 0.0f) throw InputError("--eye and --target are the same point");
        camera.eye = eye;
        camera.forward = target - eye;
    }
    if (o.up) camera.up = *o.up;
    if (o.fov) camera.vfovDegrees = *o.fov;
    if (glm::length(glm::cross(camera.forward, camera.up)) == 0.0f)
        throw InputError("camera up direction is parallel to the view direction");
}

// Output paths, checked before any work so that a long render never ends in an
// unwritable folder.
std::vector<std::string> resolveOutputs(const Options& o, const std::string& sceneName) {
    std::vector<std::string> outs = o.outputs;
    if (outs.empty()) {
        std::filesystem::create_directories("out");
        outs.push_back("out/" + sceneName + ".png");
    }
    for (const std::string& path : outs) {
        if (!platform::isSupportedImageExtension(path))
            throw InputError(path + ": unknown image format (use .png, .ppm or .pfm)");
        const std::string problem = platform::checkWritable(path);
        if (!problem.empty()) throw InputError(problem);
    }
    if (!o.statsPath.empty()) {
        const std::string problem = platform::checkWritable(o.statsPath);
        if (!problem.empty()) throw InputError(problem);
    }
    return outs;
}

// --bounces K: <first output without extension>.bounce<k>.pfm for k = 0..K.
std::vector<std::string> bounceOutputs(const Options& o, const std::string& firstOutput) {
    std::vector<std::string> paths;
    if (o.bounces < 0) return paths;
    bool supported = false;
    for (const IntegratorInfo& m : integrators())
        if (m.name == o.integrator) supported = m.splitsBounces;
    if (!supported) throw InputError("--bounces: integrator '" + o.integrator + "' does not split its light by bounce");
    const std::string stem = std::filesystem::path(firstOutput).replace_extension().string();
    for (int k = 0; k <= o.bounces; ++k) {
        paths.push_back(stem + ".bounce" + std::to_string(k) + ".pfm");
        const std::string problem = platform::checkWritable(paths.back());
        if (!problem.empty()) throw InputError(problem);
    }
    return paths;
}

int run(int argc, char** argv) {
    const Options o = parseOptions(argc, argv);
    if (o.help) {
        std::fputs(usageText(), stdout);
        std::printf("\n");
        printLists();
        printIntegrators();
        return 0;
    }
    if (o.listScenes) {
        printLists();
        return 0;
    }
    std::vector<std::string> warnings;
    Scene scene = loadScene(o.scene, warnings);
    applyCameraOverrides(o, scene.camera);
    const std::vector<std::string> outputs = resolveOutputs(o, scene.name);

    if (scene.degenerateSkipped)
        warnings.push_back(std::to_string(scene.degenerateSkipped) + " degenerate triangles skipped");
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const LightSet lights(scene, o.lightSelection);
    if (lights.empty()) warnings.push_back("the scene has no light and no background: the image will be black");
    for (const std::string& w : warnings) std::fprintf(stderr, "render: warning: %s\n", w.c_str());

    const SceneView view{scene, *accel, lights};
    const std::unique_ptr<Integrator> integrator = makeIntegrator(o.integrator, view, o.integratorSettings);
    if (!integrator) throw InputError("unknown integrator '" + o.integrator + "' (see render --help)");
    std::vector<Film> bounceFilms;
    const std::vector<std::string> bouncePaths = bounceOutputs(o, outputs.front());

    platform::setThreadCount(o.threads);
    RenderSettings settings;
    settings.spp = o.spp;
    settings.timeSeconds = o.timeSeconds;
    settings.tileSize = o.tile;
    settings.seed = o.seed;
    if (!bouncePaths.empty()) {
        bounceFilms.assign(bouncePaths.size(), Film(scene.camera.width, scene.camera.height));
        settings.bounceFilms = &bounceFilms;
    }
    Film film(scene.camera.width, scene.camera.height);
    platform::installStopHandlers();
    ProgressBar bar(!o.quiet);
    const RenderStats stats = render(view, *integrator, settings, film, [&](int done, int total, double s) {
        bar.update(done, total, s, o.timeSeconds);
    });
    bar.finish();

    const std::vector<float> rgb = film.resolve();
    for (const std::string& path : outputs) {
        const std::string problem = platform::writeImage(path, film.width(), film.height(), rgb.data(), o.exposure);
        if (!problem.empty()) {
            std::fprintf(stderr, "render: %s\n", problem.c_str());
            return 1;
        }
    }

    for (size_t k = 0; k < bouncePaths.size(); ++k) {
        const std::vector<float> split = bounceFilms[k].resolve();
        const std::string problem = platform::writeImage(bouncePaths[k], film.width(), film.height(), split.data());
        if (!problem.empty()) {
            std::fprintf(stderr, "render: %s\n", problem.c_str());
            return 1;
        }
    }

    RunFacts facts;
    facts.scene = scene.name;
    facts.integrator = o.integrator;
    facts.render = stats;
    facts.accel = accel->stats();
    facts.triangles = scene.triangles.size();
    facts.spheres = scene.spheres.size();
    facts.lights = lights.size();
    facts.degenerateSkipped = scene.degenerateSkipped;
    facts.simd = platform::simdLevel();
    facts.threadBackend = platform::threadBackendName();
    facts.seed = o.seed;
    if (!o.statsPath.empty()) {
        const std::string problem = platform::replaceFileContents(o.statsPath, summaryJson(facts));
        if (!problem.empty()) {
            std::fprintf(stderr, "render: %s\n", problem.c_str());
            return 1;
        }
    }
    std::fprintf(stderr, "%s\n", summaryLine(facts).c_str());
    if (stats.stopped) {
        // The image so far is written; the exit status tells the caller it was cut short.
        std::fprintf(stderr, "render: stopped by signal %d after %d spp\n", platform::stopSignal(), stats.spp);
        return 128 + platform::stopSignal();
    }
    return 0;
}

}  // namespace
}  // namespace rt

int main(int argc, char** argv) {
    try {
        return rt::run(argc, argv);
    } catch (const rt::InputError& e) {
        std::fprintf(stderr, "render: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render: %s\n", e.what());
        return 1;
    }
}
