// Every Russian-roulette and light-selection choice of the path tracer is an
// unbiased estimator of the same image (lecture sec. 5-6): all must agree with the
// default in the mean, on a diffuse scene and on a glossy one.
#include <doctest/doctest.h>

#include "render_harness.h"
#include "scene/builtin.h"

namespace rt {
namespace {

Scene builtin(const char* name) {
    Scene s;
    REQUIRE(makeBuiltinScene(name, s));
    s.camera.width = s.camera.height = 32;
    return s;
}

void checkVariantAgrees(const Scene& scene, const test::Rendered& reference, test::RenderJob job,
                        const std::string& label) {
    std::string why;
    const bool agree = test::quadrantsAgree(reference.film, test::renderScene(scene, job).film, why);
    INFO(scene.name << ": " << label << ": " << why);
    CHECK(agree);
}

TEST_CASE("roulette and light-selection variants agree with the default") {
    for (const char* name : {"cornell", "cornell-area-spheres"}) {
        const Scene scene = builtin(name);
        test::RenderJob job;
        job.spp = 48;
        job.threads = 2;
        const test::Rendered reference = test::renderScene(scene, job);

        test::RenderJob v = job;
        v.integratorSettings.roulette = RouletteMode::Throughput;
        checkVariantAgrees(scene, reference, v, "--rr throughput");
        v.integratorSettings.roulette = RouletteMode::Sampled;
        checkVariantAgrees(scene, reference, v, "--rr sampled");
        v = job;
        v.integratorSettings.minDepth = 0;
        checkVariantAgrees(scene, reference, v, "--min-depth 0");
        v = job;
        v.integratorSettings.mis = MisHeuristic::Power;
        checkVariantAgrees(scene, reference, v, "--mis power");
        for (LightSelection selection : {LightSelection::Uniform, LightSelection::All}) {
            v = job;
            v.lightSelection = selection;
            checkVariantAgrees(scene, reference, v, selection == LightSelection::All ? "--lights all" : "--lights uniform");
        }
    }
}

TEST_CASE("light selection on a scene of unequal lights") {
    // cornell-area-spheres has two emitter triangles of equal power; add a dim point
    // light so power and uniform selection really differ.
    Scene scene = builtin("cornell-area-spheres");
    scene.pointLights.push_back({Vec3(0.5f, -0.5f, 0.8f), Spectrum(0.3f)});
    test::RenderJob job;
    job.spp = 48;
    job.threads = 2;
    const test::Rendered reference = test::renderScene(scene, job);
    for (LightSelection selection : {LightSelection::Uniform, LightSelection::All}) {
        test::RenderJob v = job;
        v.lightSelection = selection;
        checkVariantAgrees(scene, reference, v, selection == LightSelection::All ? "all" : "uniform");
    }
    test::RenderJob neeOnly = job;
    neeOnly.integrator = "pt-nee";
    checkVariantAgrees(scene, reference, neeOnly, "pt-nee");
}

}  // namespace
}  // namespace rt
