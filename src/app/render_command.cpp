// render [SCENE] [options]: load, build, render (resuming or as one shard if asked),
// write the outputs, report.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "app/commands.h"
#include "app/film_plan.h"
#include "app/options.h"
#include "app/outputs.h"
#include "app/progress.h"
#include "app/summary.h"
#include "core/fingerprint.h"
#include "integrator/integrator.h"
#include "integrator/kernel.h"
#include "integrator/path.h"
#include "light/light_set.h"
#include "perf/checksum.h"
#include "platform/cpu.h"
#include "platform/image.h"
#include "platform/memory.h"
#include "platform/signals.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/renderer.h"
#include "render/streamed_render.h"
#include "scene/builtin.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scene/recenter.h"
#include "scene/scene_fingerprint.h"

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

std::string stemOf(const std::string& path) { return std::filesystem::path(path).replace_extension().string(); }

// --bounces K: <first output without extension>.bounce<k>.pfm for k = 0..K.
std::vector<std::string> bounceOutputs(const Options& o, const std::string& firstOutput) {
    std::vector<std::string> paths;
    if (o.bounces < 0) return paths;
    bool supported = false;
    for (const IntegratorInfo& m : integrators())
        if (m.name == o.integrator) supported = m.splitsBounces;
    if (!supported) throw InputError("--bounces: integrator '" + o.integrator + "' does not split its light by bounce");
    for (int k = 0; k <= o.bounces; ++k) paths.push_back(stemOf(firstOutput) + ".bounce" + std::to_string(k) + ".pfm");
    checkOutputs(paths);
    return paths;
}

// Everything the film depends on besides the sample range: a checkpoint or shard
// made from anything else is refused.
uint64_t renderFingerprint(const Scene& scene, const Options& o) {
    Fingerprint fp;
    addToFingerprint(fp, scene);
    fp.add(o.integrator);
    addToFingerprint(fp, o.integratorSettings);
    fp.add(int(o.lightSelection));
    fp.add(int(o.triangleSampling));
    if (!scene.environment.empty()) fp.add(int(o.environmentSampling));  // other scenes keep their fingerprints
    fp.add(o.seed);
    fp.add(int(o.sampler));
    if (o.edgeSamples != 1) fp.add(o.edgeSamples);  // renders without them keep their fingerprints
    return fp.value();
}

// The film to continue from (--resume), checked against this render's input.
Film resumeFilm(const Options& o, const Scene& scene, uint64_t fingerprint, FilmInfo& info) {
    Film film = readFilmFile(o.resumePath, info);
    if (info.fingerprint != fingerprint)
        throw InputError(o.resumePath, 0, "checkpoint of another scene or other settings; refusing to resume");
    if (film.width() != scene.camera.width || film.height() != scene.camera.height)
        throw InputError(o.resumePath, 0, "checkpoint has another resolution");
    if (!info.startsAtZero())
        throw InputError(o.resumePath, 0, "checkpoint does not hold samples 0..N (a shard? use render merge)");
    return film;
}

// What a render hands the report.
struct Rendered {
    RenderStats stats;
    uint64_t filmChecksum = 0;
    size_t filmBytes = 0;
    std::string problem;  // the first output that could not be written
};

// What both ways of rendering take.
struct RenderJob {
    const Options& o;
    const SampleRendering& rendering;
    const SceneView& view;
    const Integrator& integrator;
    const RenderSettings& settings;
    const std::vector<std::string>& outputs;
};

// The whole film in memory, in passes, with checkpoints (on a stop, and every
// --checkpoint-every seconds); the outputs are written from it at the end.
struct WholeFilm {
    Film film;
    FilmInfo previous;  // a resumed checkpoint's samples
    uint64_t fingerprint;
    std::string checkpointPath;
    std::vector<std::string> bouncePaths;
};

Rendered renderWholeFilm(const RenderJob& job, WholeFilm& whole) {
    const Options& o = job.o;
    Film& film = whole.film;
    RenderSettings settings = job.settings;
    std::vector<Film> bounceFilms;
    if (!whole.bouncePaths.empty()) {
        bounceFilms.assign(whole.bouncePaths.size(), Film(film.width(), film.height()));
        settings.bounceFilms = &bounceFilms;
    }
    // The film's sample ranges after samples [first, end) have been added to every pixel
    // and, to some, those up to partialEnd (a stop within a pass; a resumed one's).
    auto infoAfter = [&](int first, int end, int partialEnd) {
        FilmInfo info{whole.fingerprint, whole.previous.samples};
        if (end > first) mergeSampleRanges(info.samples, {{first, end}}, "film");
        partialEnd = std::max(partialEnd, whole.previous.partial.second);
        if (partialEnd > end) info.partial = {end, partialEnd};
        return info;
    };
    ProgressBar bar(!o.quiet, "spp");
    platform::Timer sinceCheckpoint;
    Rendered r;
    r.stats = job.rendering.render(job.view, job.integrator, settings, film, [&](int done, int total, double s) {
        bar.update(done, total, s, o.timeSeconds);
        if (o.checkpointEvery > 0.0 && sinceCheckpoint.seconds() >= o.checkpointEvery) {
            const std::string problem =
                writeFilmFile(whole.checkpointPath, film, infoAfter(settings.firstSample, done, 0));
            if (!problem.empty()) std::fprintf(stderr, "\nrender: warning: %s\n", problem.c_str());
            sinceCheckpoint.reset();
        }
    });
    bar.finish();
    if (!job.rendering.reports) return r;

    const RenderStats& stats = r.stats;
    const FilmInfo info = infoAfter(stats.firstSample, stats.endSample, stats.partialEnd);
    r.problem = writeOutputs(job.outputs, film, info, o.exposure);
    for (size_t k = 0; k < whole.bouncePaths.size() && r.problem.empty(); ++k)
        r.problem = writeOutputs({whole.bouncePaths[k]}, bounceFilms[k], info, 1.0f);
    if (r.problem.empty() && stats.stopped) r.problem = writeFilmFile(whole.checkpointPath, film, info);
    r.filmChecksum = perf::filmChecksum(film);
    r.filmBytes = film.bytes();
    for (const Film& f : bounceFilms) r.filmBytes += f.bytes();
    return r;
}

// Bands of tile rows rendered one after the other and written into the image files
// as they finish (render/streamed_render.h): the film is never held whole.
Rendered renderStreamedToFiles(const RenderJob& job) {
    const Camera& camera = job.view.scene.camera;
    StreamedOutputs files(job.outputs, camera.width, camera.height, job.o.exposure);
    if (!files.error().empty()) throw InputError(files.error());
    ProgressBar bar(!job.o.quiet, "rows");
    Rendered r;
    r.stats = renderStreamed(
        job.view, job.integrator, job.settings, camera.width, camera.height,
        [&](int, const Film& band) { return files.addBand(band); },
        [&](int rows, int height, double s) { bar.update(rows, height, s, 0.0); });
    bar.finish();
    r.problem = files.finish();
    r.filmChecksum = files.checksum();
    r.filmBytes = r.stats.bandBytes;
    return r;
}

}  // namespace

int renderCommand(int argc, char** argv, const SampleRendering& rendering) {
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
    const platform::Timer startup;
    RunFacts::Startup phases;
    std::vector<std::string> warnings;
    Scene scene = loadScene(o.scene, warnings);
    scene.indexNormalsByVertex();
    scene.indexUvsByVertex();
    scene.shrinkToFit();
    applyCameraOverrides(o, scene.camera);
    moveToRenderOrigin(scene);  // after the overrides, which are in the scene's own coordinates
    phases.load = startup.seconds();

    std::vector<std::string> outputs = o.outputs;
    if (outputs.empty()) {
        std::filesystem::create_directories("out");
        outputs.push_back("out/" + scene.name + ".png");
    }
    checkOutputs(outputs);
    const std::vector<std::string> bouncePaths = bounceOutputs(o, outputs.front());
    if (!bouncePaths.empty() && !o.resumePath.empty())
        throw InputError("--bounces cannot be resumed: the bounce images are not in the checkpoint");
    const FilmPlan plan =
        planFilm(o, outputs, !bouncePaths.empty(), !rendering.streams, scene.camera.width, scene.camera.height);
    const std::string checkpointPath =
        o.checkpointPath.empty() ? stemOf(outputs.front()) + ".checkpoint.film" : o.checkpointPath;
    if (!plan.streamed) checkOutputs({checkpointPath});
    if (!o.statsPath.empty()) {
        const std::string problem = platform::checkWritable(o.statsPath);
        if (!problem.empty()) throw InputError(problem);
    }

    // A checkpoint is read before the BVH is built: a wrong one is refused at once.
    const uint64_t fingerprint = renderFingerprint(scene, o);
    FilmInfo previous;
    std::optional<Film> resumed;
    if (!o.resumePath.empty()) resumed = resumeFilm(o, scene, fingerprint, previous);
    if (scene.degenerateSkipped)
        warnings.push_back(std::to_string(scene.degenerateSkipped) + " degenerate triangles skipped");
    const double accelStart = startup.seconds();
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    phases.accel = startup.seconds() - accelStart;
    // A method that never samples lights needs no selection table: uniform keeps none, and
    // its densities, which such a method never weighs, are all the choice changes.
    const IntegratorInfo* method = findIntegrator(o.integrator);
    const bool samplesLights = !method || method->samplesLights;
    const double lightsStart = startup.seconds();
    const LightSet lights(scene, samplesLights ? o.lightSelection : LightSelection::Uniform, o.triangleSampling,
                          o.environmentSampling);
    phases.lights = startup.seconds() - lightsStart;
    if (lights.empty()) warnings.push_back("the scene has no light and no background: the image will be black");
    if (rendering.reports)
        for (const std::string& w : warnings) std::fprintf(stderr, "render: warning: %s\n", w.c_str());

    const SceneView view{scene, *accel, lights};
    platform::setThreadCount(o.threads);  // before the integrator: radiosity solves in its constructor
    const std::unique_ptr<Integrator> integrator = makeIntegrator(o.integrator, view, o.integratorSettings);
    if (!integrator && method)
        throw InputError(o.integrator + ": this build's kernels leave out what the scene needs: " +
                         missingKernelFeatures(kernelNeeds(detectFeatures(scene, lights))) + " (make KERNEL_FEATURES)");
    if (!integrator) throw InputError("unknown integrator '" + o.integrator + "' (see render --help)");
    const Features features = detectFeatures(scene, lights);
    std::vector<Omission> omitted = storageOmissions(features);
    if (!samplesLights)
        for (const Omission& l : lightSamplingOmissions(o.integrator, features)) omitted.push_back(l);
    if (!integrator->kernel().empty())
        for (const Omission& k : kernelOmissions(pathKernel(features, o.integratorSettings))) omitted.push_back(k);
    else {
        if (features.microfacet) {
            omitted.push_back(microfacetFallback(o.integrator));
            if (rendering.reports && !o.explain)
                std::fprintf(stderr, "render: warning: %s: %s\n", omitted.back().what.c_str(), omitted.back().why.c_str());
        }
        if (features.textures) {
            // Only the path-tracing kernels read texture maps (integrator/path.cpp).
            omitted.push_back({"texture maps", o.integrator + " shades with the materials' constant colours "
                                                              "(pt-mis, pt-nee and pt-bsdf read the maps)"});
            if (rendering.reports && !o.explain)
                std::fprintf(stderr, "render: warning: %s: texture maps are ignored: %s\n", o.integrator.c_str(),
                             omitted.back().why.c_str());
        }
    }
    if (o.explain) {
        if (rendering.reports)
            std::fputs((explainText(features, o.integrator, integrator->kernel(), omitted) + "film: " +
                        (plan.streamed ? "streamed in rows of tiles" : "whole") + " (" + plan.why + ")\n")
                           .c_str(),
                       stdout);
        return 0;
    }

    RenderSettings settings;
    settings.spp = o.spp;
    settings.timeSeconds = o.timeSeconds;
    settings.tileSize = o.tile;
    settings.seed = o.seed;
    settings.sampler = o.sampler;
    settings.edgeSamples = o.edgeSamples;
    if (o.shardCount) {
        settings.firstSample = int(int64_t(o.shardIndex - 1) * o.spp / o.shardCount);
        settings.spp = int(int64_t(o.shardIndex) * o.spp / o.shardCount);
    } else if (!previous.samples.empty()) {
        settings.firstSample = previous.samples[0].second;
        if (!o.timeSeconds) settings.spp = std::max(o.spp, settings.firstSample);
    }

    platform::installStopHandlers();
    phases.total = startup.seconds();
    const RenderJob job{o, rendering, view, *integrator, settings, outputs};
    Rendered rendered;
    if (plan.streamed) {
        rendered = renderStreamedToFiles(job);
    } else {
        WholeFilm whole{resumed ? std::move(*resumed) : Film(scene.camera.width, scene.camera.height), previous,
                        fingerprint, checkpointPath, bouncePaths};
        rendered = renderWholeFilm(job, whole);
    }
    if (!rendering.reports) return 0;
    const RenderStats& stats = rendered.stats;
    std::string problem = rendered.problem;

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
    facts.sampler = samplerName(o.sampler);
    facts.edgeSamples = o.edgeSamples;
    facts.filmChecksum = rendered.filmChecksum;
    facts.filmPlan = plan;
    facts.features = features;
    facts.kernel = integrator->kernel();
    facts.omitted = omitted;
    facts.sceneBytes = sceneBytes(scene);
    facts.lightTableBytes = lights.bytes();
    facts.filmBytes = rendered.filmBytes;
    facts.peakResidentBytes = platform::peakResidentBytes();
    facts.startup = phases;
    if (problem.empty() && !o.statsPath.empty()) problem = platform::replaceFileContents(o.statsPath, summaryJson(facts));
    if (!problem.empty()) {
        std::fprintf(stderr, "render: %s\n", problem.c_str());
        return 1;
    }
    std::fprintf(stderr, "%s\n", summaryLine(facts).c_str());
    if (stats.stopped) {
        // The image so far (and for a whole film a checkpoint) is written; the status says
        // it was cut short.
        if (stats.streamed)
            std::fprintf(stderr,
                         "render: stopped by signal %d; the rows of tiles not rendered are black (a streamed "
                         "render keeps no checkpoint: --checkpoint FILE keeps the whole film)\n",
                         platform::stopSignal());
        else
            std::fprintf(stderr, "render: stopped by signal %d after %s; resume with --resume %s\n",
                         platform::stopSignal(), sppText(stats).c_str(), checkpointPath.c_str());
        return 128 + platform::stopSignal();
    }
    return 0;
}

}  // namespace rt
