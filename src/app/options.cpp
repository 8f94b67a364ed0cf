#include "app/options.h"

#include <cerrno>
#include <cstdlib>

#include "render/renderer.h"
#include "scene/input_error.h"

namespace rt {

namespace {

constexpr int kMaxResolution = 16384;
constexpr int kMaxSpp = 1 << 24;

[[noreturn]] void usageError(const std::string& problem) {
    throw InputError(problem + " (see render --help)");
}

long long parseInteger(const std::string& flag, const std::string& text, long long lo, long long hi) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE)
        usageError(flag + ": '" + text + "' is not an integer");
    if (v < lo || v > hi)
        usageError(flag + ": " + text + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

double parseReal(const std::string& flag, const std::string& text, double lo, double hi) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        usageError(flag + ": '" + text + "' is not a finite number");
    if (v < lo || v > hi)
        usageError(flag + ": " + text + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

Vec3 parseVec3(const std::string& flag, const std::string& text) {
    Vec3 v;
    size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos)) usageError(flag + ": expected x,y,z, got '" + text + "'");
        const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
        v[i] = float(parseReal(flag, part, -1e30, 1e30));
        start = comma + 1;
    }
    return v;
}

}  // namespace

const char* usageText() {
    return "usage: render [SCENE] [-o FILE]... [--spp N | --time S] [--threads N]\n"
           "              [--integrator NAME] [--max-depth N] [--min-depth N] [--mis balance|power]\n"
           "              [--rr reflectance|throughput|sampled] [--lights auto|tree|power|uniform|all] [--bounces K]\n"
           "              [--triangle-lights adaptive|solid-angle|area] [--environment-sampling importance|uniform]\n"
           "              [--edge-samples K] [--width W] [--height H] [--seed S] [--tile N] [--stats FILE.json]\n"
           "              [--exposure E] [--eye x,y,z] [--target x,y,z] [--up x,y,z] [--fov DEG]\n"
           "              [--checkpoint FILE] [--checkpoint-every S] [--resume FILE] [--shard K/N]\n"
           "              [--stream auto|on|off] [--kernel auto|generic] [--explain] [--quiet]\n"
           "              [--list-scenes] [--help]\n"
           "       render merge FILE.film... -o OUT...\n"
           "       render --bench [--bench-scale F] [--threads N] [--results DIR] [--baseline OLD.json]\n"
           "\n"
           "  SCENE            a .scene, .obj, .gltf or .glb file, or a built-in name (default: cornell)\n"
           "  -o FILE          output; repeatable; .png (sRGB 8-bit), .ppm (P6), .pfm (linear\n"
           "                   float), .film (exact fixed-point film, for --resume and merge);\n"
           "                   default out/<scene>.png\n"
           "  --spp N          samples per pixel (default 64)\n"
           "  --time S         render progressive passes until S seconds are spent\n"
           "  --threads N      worker threads (default: all logical cores)\n"
           "  --integrator M   rendering method (default pt-mis); see the list below\n"
           "  --max-depth N    longest path in segments from the camera (1: emitters seen\n"
           "                   directly, 2: plus direct light); default: no limit, roulette ends paths\n"
           "  --min-depth N    segments before Russian roulette may end a path (default 3; 0: the\n"
           "                   lecture's roulette from the first hit)\n"
           "  --mis H          MIS heuristic: balance (default) or power\n"
           "  --rr R           roulette survival: reflectance (default, the lecture's), throughput,\n"
           "                   or sampled (sample first, survive with min(1, fr cos / p))\n"
           "  --lights L       light selection for NEE: auto (default: tree from 8 finite lights,\n"
           "                   else power), tree (a light BVH: power, distance and orientation\n"
           "                   seen from the point), power, uniform, or all (a shadow ray to\n"
           "                   every light)\n"
           "  --triangle-lights T  points on triangle emitters for NEE: adaptive (default: uniform\n"
           "                   in solid angle where the triangle spans at least 0.1 sr, else by\n"
           "                   area), solid-angle (wherever stable, 3e-4 to 6.22 sr), or area\n"
           "  --environment-sampling E  directions toward an environment map for NEE: importance\n"
           "                   (default: by luminance, texel by texel) or uniform (over the sphere)\n"
           "  --bounces K      also write <out>.bounce<k>.pfm for k = 0..K (K: K and more bounces);\n"
           "                   they sum to the image (successive approximations)\n"
           "  --width, --height  image size (default: the scene's)\n"
           "  --seed S         random seed (default 0); same seed, same image, any thread count\n"
           "  --sampler S      random numbers: sobol (default, Owen-scrambled Sobol) or independent\n"
           "  --edge-samples K camera rays per sample for the emission seen at the pixels on an\n"
           "                   emitter's edge (default 16; 1: the path's own ray, the lecture's)\n"
           "  --shadows        local: trace shadow rays\n"
           "  --light-samples N  distributed: light samples per hit (default 1)\n"
           "  --patch-size L   radiosity: longest patch edge (default 1/16 of the scene diagonal)\n"
           "  --solver S       radiosity: jacobi, gauss-seidel (default) or shooting\n"
           "  --form-factors F radiosity: montecarlo (default) or hemicube; --form-factor-rays N\n"
           "  --interpolate    radiosity: show vertex radiosity interpolated over each patch\n"
           "  --kernel K       pt-*: auto (default: the kernel specialised to the scene's features)\n"
           "                   or generic (every feature compiled in; the same image)\n"
           "  --explain        print what is left out for this scene and why, and the kernel\n"
           "  --tile N         tile edge in pixels (default 16)\n"
           "  --stats FILE     write the summary as JSON\n"
           "  --exposure E     scale before PNG/PPM encoding (PFM stays linear)\n"
           "  --eye, --target, --up, --fov   camera override (vertical fov in degrees)\n"
           "  --checkpoint F   where checkpoints go (default <first output>.checkpoint.film); one is\n"
           "                   written when SIGINT/SIGTERM stops the render (exit 130/143)\n"
           "  --checkpoint-every S  also write the checkpoint every S seconds\n"
           "  --resume F       continue a checkpointed render (same scene and settings) up to --spp;\n"
           "                   the result equals an uninterrupted render bit for bit\n"
           "  --shard K/N      render only shard K of N of the samples (write -o NAME.film, then\n"
           "                   `render merge` the N films: the same image as one render)\n"
           "  --stream M       auto (default): stream the rows of tiles into the image files as\n"
           "                   they finish when the whole film would take more than 256 MiB;\n"
           "                   on: always (not with --time, checkpoints, --resume, --shard,\n"
           "                   --bounces or .film outputs, which need the whole film); off: never\n"
           "  --quiet          no progress bar\n"
           "  --list-scenes    print the built-in scenes\n"
           "  --bench          the benchmark: a fixed workload (about 25 s on 2 cores), a table on\n"
           "                   stdout, JSON in DIR (default bench/results); --bench-scale F scales\n"
           "                   its work, --threads N the \"all threads\" runs (bench/README.md);\n"
           "                   --baseline OLD.json: each figure's ratio to that run's, a verdict,\n"
           "                   exit 3 if slower beyond the noise, 4 if a checksum changed\n";
}

Options parseOptions(int argc, const char* const* argv) {
    Options o;
    bool sceneGiven = false, sppGiven = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usageError(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "-o" || arg == "--output") o.outputs.push_back(value());
        else if (arg == "--spp") { o.spp = int(parseInteger(arg, value(), 1, kMaxSpp)); sppGiven = true; }
        else if (arg == "--time") o.timeSeconds = parseReal(arg, value(), 1e-3, 1e7);
        else if (arg == "--threads") o.threads = int(parseInteger(arg, value(), 1, 4096));
        else if (arg == "--integrator") o.integrator = value();
        else if (arg == "--max-depth") o.integratorSettings.maxDepth = int(parseInteger(arg, value(), 1, 1 << 16));
        else if (arg == "--min-depth") o.integratorSettings.minDepth = int(parseInteger(arg, value(), 0, 1 << 16));
        else if (arg == "--bounces") o.bounces = int(parseInteger(arg, value(), 0, kMaxBounceImages - 1));
        else if (arg == "--rr") {
            const std::string r = value();
            if (r == "reflectance") o.integratorSettings.roulette = RouletteMode::Reflectance;
            else if (r == "throughput") o.integratorSettings.roulette = RouletteMode::Throughput;
            else if (r == "sampled") o.integratorSettings.roulette = RouletteMode::Sampled;
            else usageError("--rr: '" + r + "' is not reflectance, throughput or sampled");
        }
        else if (arg == "--lights") {
            const std::string l = value();
            if (l == "power") o.lightSelection = LightSelection::Power;
            else if (l == "uniform") o.lightSelection = LightSelection::Uniform;
            else if (l == "all") o.lightSelection = LightSelection::All;
            else if (l == "tree") o.lightSelection = LightSelection::Tree;
            else if (l == "auto") o.lightSelection = LightSelection::Auto;
            else usageError("--lights: '" + l + "' is not auto, tree, power, uniform or all");
        }
        else if (arg == "--triangle-lights") {
            const std::string t = value();
            if (t == "adaptive") o.triangleSampling = TriangleSampling::Adaptive;
            else if (t == "solid-angle") o.triangleSampling = TriangleSampling::SolidAngle;
            else if (t == "area") o.triangleSampling = TriangleSampling::Area;
            else usageError("--triangle-lights: '" + t + "' is not adaptive, solid-angle or area");
        }
        else if (arg == "--environment-sampling") {
            const std::string e = value();
            if (e == "importance") o.environmentSampling = EnvironmentSampling::Importance;
            else if (e == "uniform") o.environmentSampling = EnvironmentSampling::Uniform;
            else usageError("--environment-sampling: '" + e + "' is not importance or uniform");
        }
        else if (arg == "--mis") {
            const std::string h = value();
            if (h == "balance") o.integratorSettings.mis = MisHeuristic::Balance;
            else if (h == "power") o.integratorSettings.mis = MisHeuristic::Power;
            else usageError("--mis: '" + h + "' is not balance or power");
        }
        else if (arg == "--width") o.width = int(parseInteger(arg, value(), 1, kMaxResolution));
        else if (arg == "--height") o.height = int(parseInteger(arg, value(), 1, kMaxResolution));
        else if (arg == "--seed") o.seed = uint64_t(parseInteger(arg, value(), 0, (1ll << 62)));
        else if (arg == "--shadows") o.integratorSettings.shadows = true;
        else if (arg == "--light-samples") o.integratorSettings.lightSamples = int(parseInteger(arg, value(), 1, 1 << 16));
        else if (arg == "--patch-size") o.integratorSettings.patchSize = float(parseReal(arg, value(), 1e-30, 1e30));
        else if (arg == "--form-factor-rays") o.integratorSettings.formFactorRays = int(parseInteger(arg, value(), 1, 1 << 20));
        else if (arg == "--interpolate") o.integratorSettings.interpolate = true;
        else if (arg == "--solver") {
            const std::string v = value();
            if (v == "jacobi") o.integratorSettings.solver = RadiositySolver::Jacobi;
            else if (v == "gauss-seidel") o.integratorSettings.solver = RadiositySolver::GaussSeidel;
            else if (v == "shooting") o.integratorSettings.solver = RadiositySolver::Shooting;
            else usageError("--solver: '" + v + "' is not jacobi, gauss-seidel or shooting");
        }
        else if (arg == "--form-factors") {
            const std::string v = value();
            if (v == "montecarlo") o.integratorSettings.formFactors = FormFactorMethod::MonteCarlo;
            else if (v == "hemicube") o.integratorSettings.formFactors = FormFactorMethod::Hemicube;
            else usageError("--form-factors: '" + v + "' is not montecarlo or hemicube");
        }
        else if (arg == "--sampler") {
            const std::string s = value();
            if (!parseSamplerKind(s, o.sampler)) usageError("--sampler: '" + s + "' is not independent or sobol");
        }
        else if (arg == "--kernel") {
            const std::string k = value();
            if (k == "auto") o.integratorSettings.forceGeneric = false;
            else if (k == "generic") o.integratorSettings.forceGeneric = true;
            else usageError("--kernel: '" + k + "' is not auto or generic");
        }
        else if (arg == "--stream") {
            const std::string m = value();
            if (m == "auto") o.stream = StreamChoice::Auto;
            else if (m == "on") o.stream = StreamChoice::On;
            else if (m == "off") o.stream = StreamChoice::Off;
            else usageError("--stream: '" + m + "' is not auto, on or off");
        }
        else if (arg == "--explain") o.explain = true;
        else if (arg == "--edge-samples") o.edgeSamples = int(parseInteger(arg, value(), 1, 1024));
        else if (arg == "--tile") o.tile = int(parseInteger(arg, value(), 1, 4096));
        else if (arg == "--stats") o.statsPath = value();
        else if (arg == "--checkpoint") o.checkpointPath = value();
        else if (arg == "--checkpoint-every") o.checkpointEvery = parseReal(arg, value(), 1e-3, 1e9);
        else if (arg == "--resume") o.resumePath = value();
        else if (arg == "--shard") {
            const std::string v = value();
            const size_t slash = v.find('/');
            if (slash == std::string::npos) usageError("--shard: expected K/N, got '" + v + "'");
            o.shardCount = int(parseInteger(arg, v.substr(slash + 1), 1, 1 << 20));
            o.shardIndex = int(parseInteger(arg, v.substr(0, slash), 1, o.shardCount));
        }
        else if (arg == "--exposure") o.exposure = float(parseReal(arg, value(), 0.0, 1e30));
        else if (arg == "--eye") o.eye = parseVec3(arg, value());
        else if (arg == "--target") o.target = parseVec3(arg, value());
        else if (arg == "--up") o.up = parseVec3(arg, value());
        else if (arg == "--fov") o.fov = float(parseReal(arg, value(), 1e-3, 179.0));
        else if (arg == "--quiet" || arg == "-q") o.quiet = true;
        else if (arg == "--list-scenes") o.listScenes = true;
        else if (arg == "--help" || arg == "-h") o.help = true;
        else if (!arg.empty() && arg[0] == '-') usageError("unknown option '" + arg + "'");
        else if (sceneGiven) usageError("more than one scene given ('" + o.scene + "' and '" + arg + "')");
        else { o.scene = arg; sceneGiven = true; }
    }
    if (sppGiven && o.timeSeconds > 0.0) usageError("--spp and --time exclude each other");
    if (o.shardCount && o.timeSeconds > 0.0) usageError("--shard needs --spp, not --time");
    if (o.shardCount && !o.resumePath.empty()) usageError("--shard and --resume exclude each other");
    return o;
}

}  // namespace rt
