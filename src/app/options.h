// The `render` command line: parsed into Options, or an InputError whose message
// names the bad argument (the caller prints it and exits 2).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/math.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "render/renderer.h"

namespace rt {

// --stream: whether the film is held whole or streamed in bands of rows into the
// image files (app/film_plan.h decides for auto).
enum class StreamChoice { Auto, On, Off };

struct Options {
    std::string scene = "cornell";
    std::vector<std::string> outputs;
    int spp = 64;
    double timeSeconds = 0.0;
    int threads = 0;  // 0: all hardware threads
    std::string integrator = "pt-mis";
    IntegratorSettings integratorSettings;
    LightSelection lightSelection = LightSelection::Auto;
    TriangleSampling triangleSampling = TriangleSampling::Adaptive;
    EnvironmentSampling environmentSampling = EnvironmentSampling::Importance;
    int bounces = -1;  // >= 0: also write per-bounce images 0..bounces
    std::optional<int> width, height;
    uint64_t seed = 0;
    SamplerKind sampler = SamplerKind::Sobol;
    int edgeSamples = RenderSettings{}.edgeSamples;
    int tile = 16;
    std::string statsPath;
    std::string checkpointPath;     // default: <first output>.checkpoint.film
    double checkpointEvery = 0.0;   // > 0: write the checkpoint every so many seconds
    std::string resumePath;
    int shardIndex = 0, shardCount = 0;  // --shard K/N: K in 1..N; 0/0 = not sharded
    float exposure = 1.0f;
    StreamChoice stream = StreamChoice::Auto;
    bool explain = false;  // print what the scene leaves out and which kernel runs
    bool quiet = false;
    bool listScenes = false;
    bool help = false;
    // Camera overrides (mainly for an .obj given alone).
    std::optional<Vec3> eye, target, up;
    std::optional<float> fov;
};

Options parseOptions(int argc, const char* const* argv);
const char* usageText();

}  // namespace rt
