// Error against run time: every method and sampler renders each scene progressively
// for a time budget; at spp 1, 2, 4, ... the image is compared with the scene's
// reference (exact, or a cached long render: bench/converge_reference.h). Writes
// OUT/convergence.csv, OUT/convergence.md and, when gnuplot is installed, OUT/SCENE.png.
//
//   build/bench/converge [--scenes A,B,...] [--methods M,...] [--samplers S,...]
//                        [--budget SECONDS | --spp N] [--size N] [--reference-spp N] [--regenerate]
//                        [--target-relmse X] [--seed S] [--threads N[,N...]] [--out DIR] [--cache DIR]
//                        [--peer FILE.csv]
//
// Scenes: built-in names, .scene/.obj files, or `furnace` (analytic: exact reference).
// Methods: any name of `render --help`'s list, each run with every --samplers entry, or
// a name followed by render's options, a variant ("pt-mis --rr throughput --min-depth 3";
// one that names --sampler runs with that sampler only).
// Without --methods: every method (see workload). Without arguments: the default report.
// The errors are a function of the seed alone (whatever the thread count); with
// --spp so are the checkpoints, and only the seconds vary from run to run.
// --threads 1,2 renders every run once per thread count, back to back (0: all).
// --peer adds another renderer's curves (bench/converge_peer.h; make bench-cycles).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "bench/converge_peer.h"
#include "app/options.h"
#include "bench/converge_report.h"
#include "bench/converge_reference.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "platform/cpu.h"
#include "platform/image.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/renderer.h"
#include "scene/furnace.h"
#include "scene/input_error.h"
#include "scene/load.h"

namespace rt::bench {
namespace {

// The unbiased methods: the default workload runs them with every sampler.
const char* const kPathTracers[] = {"pt-mis", "pt-nee", "pt-bsdf", "pt-uniform"};
// The default workload gives the other (biased) methods this share of the budget.
constexpr double kBaselineBudgetShare = 0.5;

struct Config {
    std::vector<std::string> scenes = {"cornell", "cornell-mirror-area"};
    std::vector<std::string> methods;  // empty: the default workload (see workload)
    std::vector<SamplerKind> samplers = {SamplerKind::Independent, SamplerKind::Sobol};
    double budget = 4.0;  // rendering seconds per run, about (see measure)
    int spp = 0;          // > 0: checkpoints up to this spp instead of a budget
    int size = 128;       // image width and height
    ReferenceRequest reference;
    double targetRelMse = 0.0;  // 0: automaticTarget (bench/converge_report.h)
    uint64_t seed = 1;          // of the measured renders (the references use their own)
    std::vector<int> threads = {0};  // each run once per entry; 0: all
    std::string outDir = "out/report";
    std::string peerCsv;             // "": no peer curves
};

constexpr int kMaxSpp = 1 << 20;
// A budgeted run goes on at least to this spp, so the slope (fitted from
// kFitFromSpp on) rests on three checkpoints even on a slow machine.
constexpr int kMinSpp = 4 * kFitFromSpp;

struct Run {
    std::string method;  // a name, or a name and render options (a variant)
    SamplerKind sampler;
    double budget;  // seconds of rendering, setup not counted
};

// A --methods entry read as the render command line "--integrator ENTRY...": the
// method, its settings and, when the entry names one, its sampler.
struct Variant {
    Options options;
    bool samplerGiven = false;
};

Variant parseVariant(const std::string& entry) {
    std::vector<std::string> words = {"render", "--integrator"};
    for (size_t start = 0; start < entry.size();) {
        const size_t end = std::min(entry.find(' ', start), entry.size());
        if (end > start) words.push_back(entry.substr(start, end - start));
        start = end + 1;
    }
    std::vector<const char*> argv;
    for (const std::string& w : words) argv.push_back(w.c_str());
    Variant v;
    v.options = parseOptions(int(argv.size()), argv.data());
    v.samplerGiven = std::find(words.begin(), words.end(), "--sampler") != words.end();
    return v;
}

// With --methods, each of them with every sampler and the whole budget. Otherwise
// every method of render --help: the path tracers with every sampler, the biased
// baselines with the first one and a share of the budget, because their error is
// mostly bias, which neither another sampler nor more time removes, and the slope
// fit needs only a few checkpoints to see it level off.
std::vector<Run> workload(const Config& c) {
    std::vector<Run> runs;
    if (!c.methods.empty()) {
        for (const std::string& method : c.methods) {
            const Variant v = parseVariant(method);
            if (v.samplerGiven) runs.push_back({method, v.options.sampler, c.budget});
            else
                for (SamplerKind sampler : c.samplers) runs.push_back({method, sampler, c.budget});
        }
        return runs;
    }
    for (const char* method : kPathTracers)
        for (SamplerKind sampler : c.samplers) runs.push_back({method, sampler, c.budget});
    for (const IntegratorInfo& info : integrators())
        if (std::find(std::begin(kPathTracers), std::end(kPathTracers), std::string(info.name)) ==
            std::end(kPathTracers))
            runs.push_back({info.name, c.samplers.front(), kBaselineBudgetShare * c.budget});
    return runs;
}

// The white furnace (lecture sec. 4): the camera inside a closed sphere, diffuse of
// albedo rho and emitting Le on its inside, sees Le / (1 - rho) in every pixel.
constexpr float kFurnaceAlbedo = 0.8f, kFurnaceLe = 1.0f;

Scene furnaceScene(int size) {
    Material m;
    m.kd = Spectrum(kFurnaceAlbedo);
    m.ke = Spectrum(kFurnaceLe);
    return furnaceSphere(m, size);
}

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    size_t start = 0;
    while (start <= text.size()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        if (comma > start) items.push_back(text.substr(start, comma - start));
        start = comma + 1;
    }
    return items;
}

double parseNumber(const std::string& flag, const std::string& text, double lo, double hi) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(v >= lo && v <= hi))
        throw InputError(flag + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    return v;
}

Config parseArguments(int argc, char** argv) {
    Config c;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw InputError(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--scenes") c.scenes = splitList(value());
        else if (arg == "--methods") {
            c.methods = splitList(value());
            if (c.methods.empty()) throw InputError("--methods needs at least one name");
        }
        else if (arg == "--samplers") {
            c.samplers.clear();
            for (const std::string& name : splitList(value())) {
                SamplerKind kind;
                if (!parseSamplerKind(name, kind)) throw InputError("--samplers: '" + name + "' is not independent or sobol");
                c.samplers.push_back(kind);
            }
        }
        else if (arg == "--budget") c.budget = parseNumber(arg, value(), 1e-3, 1e6);
        else if (arg == "--spp") c.spp = int(parseNumber(arg, value(), 1, kMaxSpp));
        else if (arg == "--size") c.size = int(parseNumber(arg, value(), 1, 4096));
        else if (arg == "--reference-spp") c.reference.spp = 2 * int(parseNumber(arg, value(), 2, 1 << 24) / 2);
        else if (arg == "--regenerate") c.reference.regenerate = true;
        else if (arg == "--target-relmse") c.targetRelMse = parseNumber(arg, value(), 1e-12, 1e12);
        else if (arg == "--seed") c.seed = uint64_t(parseNumber(arg, value(), 0, 1e15));
        else if (arg == "--threads") {
            c.threads.clear();
            for (const std::string& n : splitList(value())) c.threads.push_back(int(parseNumber(arg, n, 0, 4096)));
            if (c.threads.empty()) throw InputError("--threads needs at least one number");
        }
        else if (arg == "--peer") c.peerCsv = value();
        else if (arg == "--out") c.outDir = value();
        else if (arg == "--cache") c.reference.cacheDir = value();
        else throw InputError("unknown argument '" + arg + "' (see the top of bench/converge.cpp)");
    }
    if (c.scenes.empty() || c.samplers.empty()) throw InputError("--scenes and --samplers need at least one name each");
    return c;
}

// One run, progressively: the method's setup (makeIntegrator: a radiosity solve),
// then a checkpoint at every power of two, up to --spp or, with a budget, until the
// next one (twice the rendering) would overrun it, but not before kMinSpp. Every
// checkpoint's seconds include the setup: a method's cost before its first pixel.
Curve measure(const SceneView& view, const Run& run, const Config& config, const Reference& reference) {
    const Options variant = parseVariant(run.method).options;
    platform::Timer setup;
    // A variant that names a light selection, triangle or environment sampling gets its own light set
    // (part of the setup); the scene's serves the defaults and the reference.
    const bool defaultLights = variant.lightSelection == LightSelection::Auto &&
                               variant.triangleSampling == TriangleSampling::Adaptive &&
                               variant.environmentSampling == EnvironmentSampling::Importance;
    const std::unique_ptr<LightSet> ownLights =
        defaultLights ? nullptr
                      : std::make_unique<LightSet>(view.scene, variant.lightSelection, variant.triangleSampling,
                                                   variant.environmentSampling);
    const SceneView runView{view.scene, view.accel, ownLights ? *ownLights : view.lights};
    const std::unique_ptr<Integrator> integrator =
        makeIntegrator(variant.integrator, runView, variant.integratorSettings);
    if (!integrator) throw InputError("unknown method '" + variant.integrator + "' (see render --help)");
    Curve curve{run.method, run.sampler, {}, setup.seconds()};
    curve.threads = platform::threadCount();
    Film film(view.scene.camera.width, view.scene.camera.height);
    RenderSettings settings;
    settings.seed = config.seed;
    settings.sampler = run.sampler;
    settings.edgeSamples = variant.edgeSamples;
    double rendering = 0.0;
    for (int spp = 1; spp <= kMaxSpp; spp *= 2) {
        settings.spp = spp;
        rendering += render(runView, *integrator, settings, film, nullptr).seconds;
        settings.firstSample = spp;
        curve.points.push_back(
            {spp, curve.setupSeconds + rendering, imageErrors(film.resolve(), reference.rgb, reference.variance)});
        if (config.spp > 0 ? 2 * spp > config.spp : spp >= kMinSpp && 2.0 * rendering > run.budget) break;
    }
    const Checkpoint& last = curve.points.back();
    std::fprintf(stderr, "converge: %s %s %s (lights %s), %d threads: setup %.2f s, %d spp in %.2f s, relMSE %.4g\n",
                 view.scene.name.c_str(), run.method.c_str(), samplerName(run.sampler),
                 lightSelectionName(runView.lights.selection()), curve.threads, curve.setupSeconds, last.spp,
                 last.seconds, last.errors.relMse);
    return curve;
}

SceneResult measureScene(const std::string& name, const Config& config) {
    std::vector<std::string> warnings;
    Scene scene = name == "furnace" ? furnaceScene(config.size) : loadScene(name, warnings);
    scene.camera.width = scene.camera.height = config.size;
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const LightSet lights(scene);  // the default selection; a variant may name another
    const SceneView view{scene, *accel, lights};
    const Reference reference =
        name == "furnace" ? exactReference(config.size, config.size, double(kFurnaceLe) / (1.0 - double(kFurnaceAlbedo)))
                          : renderedReference(scene, view, config.reference);
    SceneResult result{scene.name, config.size, config.size, reference.description, reference.spp,
                       meanOf(reference.rgb), {}};
    for (const Run& run : workload(config))
        for (int threads : config.threads) {
            platform::setThreadCount(threads);
            result.curves.push_back(measure(view, run, config, reference));
        }
    platform::setThreadCount(0);  // the next scene's reference: all threads
    if (!config.peerCsv.empty())
        for (Curve& c : peerCurves(config.peerCsv, scene.name, config.size, config.size, reference))
            result.curves.push_back(std::move(c));
    return result;
}

void write(const std::string& path, const std::string& contents) {
    const std::string problem = platform::replaceFileContents(path, contents);
    if (!problem.empty()) throw InputError(problem);
}

// "2", or "1, 2" for --threads 1,2 (0: every hardware thread).
std::string threadCounts(const Config& config) {
    std::string text;
    for (int n : config.threads) {
        platform::setThreadCount(n);
        text += (text.empty() ? "" : ", ") + std::to_string(platform::threadCount());
    }
    platform::setThreadCount(0);
    return text;
}

std::string header(int argc, char** argv, const Config& config) {
    std::string command = "build/bench/converge";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    char text[2048];
    std::snprintf(text, sizeof text,
                  "# Convergence report\n\n`%s` on %s, %s threads (%s), SIMD %s.\n\n"
                  "Checkpoints at spp 1, 2, 4, ...; seconds = the method's setup (in brackets when it shows: a "
                  "radiosity solve) plus its rendering, wall clock. "
                  "relMSE = mean over pixels and channels of ((x - r)^2 - var r) / (r^2 + eps), eps = %g, "
                  "where var r, the reference's own variance (estimated from its two independent halves), is "
                  "subtracted so a finite reference does not put a floor under the curves (exact references: "
                  "var r = 0). Bias of the mean: mean of x - r. Efficiency: 1 / (relMSE x seconds) at the last "
                  "checkpoint. Slope: least-squares fit of log relMSE against log rendering seconds (setup left out) "
                  "over the last %zu checkpoints from spp %d on; unbiased Monte Carlo gives -1, a slope above %.1f "
                  "flags a biased method.\n\n",
                  command.c_str(), platform::cpuName().c_str(), threadCounts(config).c_str(),
                  platform::threadBackendName(), platform::simdLevel().c_str(), kRelMseEpsilon, kFitPoints, kFitFromSpp,
                  kBiasedSlope);
    return text;
}

int run(int argc, char** argv) {
    const Config config = parseArguments(argc, argv);
    std::filesystem::create_directories(config.outDir);
    const bool gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
    std::string csv = csvHeader(), markdown = header(argc, argv, config);
    for (const std::string& name : config.scenes) {
        const SceneResult result = measureScene(name, config);
        csv += csvRows(result);
        std::string plot;
        if (gnuplot) {
            const std::string script = config.outDir + "/" + result.scene + ".gp";
            write(script, gnuplotScript(result, config.outDir + "/" + result.scene + ".png"));
            if (std::system(("gnuplot '" + script + "'").c_str()) == 0) plot = result.scene + ".png";
            else std::fprintf(stderr, "converge: warning: gnuplot failed on %s\n", script.c_str());
        }
        markdown += markdownSection(result, config.targetRelMse, plot) + peerSection(result);
    }
    if (!gnuplot) markdown += "(No plot: gnuplot is not installed.)\n";
    write(config.outDir + "/convergence.csv", csv);
    write(config.outDir + "/convergence.md", markdown);
    std::fputs(markdown.c_str(), stdout);
    std::fprintf(stderr, "converge: wrote %s/convergence.csv and convergence.md\n", config.outDir.c_str());
    return 0;
}

}  // namespace
}  // namespace rt::bench

int main(int argc, char** argv) {
    try {
        return rt::bench::run(argc, argv);
    } catch (const rt::InputError& e) {
        std::fprintf(stderr, "converge: %s\n", e.what());
        return 2;
    }
}
