// References for the convergence report: an exact image for analytic scenes, or a
// long pt-mis render with independent samples, cached on disk and regenerated when
// missing, made from other input (its film fingerprint differs) or asked for.
//
// Cache layout, per scene and size, under the cache folder (git-ignored .cache/):
//   NAME-WxH.a.film, NAME-WxH.b.film  samples [0, N/2) and [N/2, N): two independent
//                                     halves, whose difference estimates the noise
//   NAME-WxH.pfm                      the reference, all N samples (linear float)
//   NAME-WxH.json                     sidecar: scene, size, method, sampler, seed, spp, seconds
#pragma once
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/outputs.h"
#include "bench/converge_metrics.h"
#include "core/fingerprint.h"
#include "integrator/integrator.h"
#include "platform/image.h"
#include "render/film_file.h"
#include "render/renderer.h"
#include "scene/input_error.h"
#include "scene/scene_fingerprint.h"

namespace rt::bench {

struct Reference {
    std::vector<float> rgb;
    std::vector<double> variance;  // per value; empty for an exact reference
    int spp = 0;                   // 0: exact
    std::string description;       // for the report
};

inline Reference exactReference(int width, int height, double value) {
    char text[64];
    std::snprintf(text, sizeof text, "exact: every pixel %.7g", value);
    return {std::vector<float>(size_t(3) * width * height, float(value)), {}, 0, text};
}

struct ReferenceRequest {
    std::string cacheDir = ".cache/references";
    int spp = 4096;           // split into two halves of spp / 2
    bool regenerate = false;  // render even when the cache is valid
};

namespace detail {

constexpr const char* kReferenceMethod = "pt-mis";
constexpr uint64_t kReferenceSeed = 0x7265666572656e63ull;  // unlike any seed the report renders with

inline uint64_t referenceFingerprint(const Scene& scene, int spp) {
    Fingerprint fp;
    addToFingerprint(fp, scene);
    fp.add(std::string(kReferenceMethod));
    addToFingerprint(fp, IntegratorSettings{});
    fp.add(int(SamplerKind::Independent));
    fp.add(kReferenceSeed);
    fp.add(spp);
    return fp.value();
}

// The cached half film, or false when absent, unreadable or of other input.
inline bool readHalf(const std::string& path, uint64_t fingerprint, Film& film) {
    if (!std::filesystem::exists(path)) return false;
    try {
        FilmInfo info;
        film = readFilmFile(path, info);
        return info.fingerprint == fingerprint;
    } catch (const InputError&) {
        return false;
    }
}

// The sidecar's "seconds" (0 if absent): the render time of the cached reference.
inline double sidecarSeconds(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    const size_t at = s.find("\"seconds\":");
    return at == std::string::npos ? 0.0 : std::strtod(s.c_str() + at + 10, nullptr);
}

inline void check(const std::string& problem) {
    if (!problem.empty()) throw InputError(problem);
}

}  // namespace detail

// The reference of scene (its camera sets the size), rendered through view if the
// cache has none valid (the fingerprint covers scene, size and spp). Throws
// InputError when the cache cannot be written.
inline Reference renderedReference(const Scene& scene, const SceneView& view, const ReferenceRequest& request) {
    const int w = scene.camera.width, h = scene.camera.height, half = request.spp / 2;
    const std::string stem = request.cacheDir + "/" + scene.name + "-" + std::to_string(w) + "x" + std::to_string(h);
    const uint64_t fingerprint = detail::referenceFingerprint(scene, request.spp);
    Film a(w, h), b(w, h);
    const bool cached = !request.regenerate && detail::readHalf(stem + ".a.film", fingerprint, a) &&
                        detail::readHalf(stem + ".b.film", fingerprint, b);
    double seconds = cached ? detail::sidecarSeconds(stem + ".json") : 0.0;
    if (!cached) {
        std::fprintf(stderr, "converge: rendering the reference of %s, %dx%d, %d spp (%s)...\n", scene.name.c_str(),
                     w, h, 2 * half, detail::kReferenceMethod);
        std::filesystem::create_directories(request.cacheDir);
        a = Film(w, h);
        b = Film(w, h);
        const auto integrator = makeIntegrator(detail::kReferenceMethod, view, IntegratorSettings{});
        RenderSettings settings;
        settings.seed = detail::kReferenceSeed;
        settings.spp = half;
        seconds += render(view, *integrator, settings, a, nullptr).seconds;
        settings.firstSample = half;
        settings.spp = 2 * half;
        seconds += render(view, *integrator, settings, b, nullptr).seconds;
        detail::check(writeFilmFile(stem + ".a.film", a, {fingerprint, {{0, half}}}));
        detail::check(writeFilmFile(stem + ".b.film", b, {fingerprint, {{half, 2 * half}}}));
    }
    Film all = a;
    all.merge(b);
    if (!cached) {
        detail::check(writeOutputs({stem + ".pfm"}, all, {fingerprint, {{0, 2 * half}}}, 1.0f));
        char json[512];
        std::snprintf(json, sizeof json,
                      "{\n  \"scene\": \"%s\",\n  \"width\": %d,\n  \"height\": %d,\n  \"integrator\": \"%s\",\n"
                      "  \"sampler\": \"%s\",\n  \"seed\": %" PRIu64 ",\n  \"spp\": %d,\n  \"seconds\": %.3f,\n"
                      "  \"fingerprint\": \"%016" PRIx64 "\"\n}\n",
                      scene.name.c_str(), w, h, detail::kReferenceMethod, samplerName(SamplerKind::Independent),
                      detail::kReferenceSeed, 2 * half, seconds, fingerprint);
        detail::check(platform::replaceFileContents(stem + ".json", json));
    }
    Reference ref;
    ref.rgb = all.resolve();
    ref.variance = referenceVariance(a.resolve(), b.resolve());
    ref.spp = 2 * half;
    char text[512];
    std::snprintf(text, sizeof text, "`%s.pfm`: %s, %s sampler, seed %" PRIu64 ", %d spp, rendered in %.1f s",
                  stem.c_str(), detail::kReferenceMethod, samplerName(SamplerKind::Independent),
                  detail::kReferenceSeed, 2 * half, seconds);
    ref.description = text;
    return ref;
}

}  // namespace rt::bench
