// End-to-end tests of the path tracer: analytic answers (white furnace), agreement
// of independent estimators, and bit-exact determinism.
#include <doctest/doctest.h>

#include <array>
#include <cstring>

#include "integrator/path.h"
#include "render/edge_samples.h"
#include "image_ztest.h"
#include "render_harness.h"
#include "scene/load.h"
#include "scratch_dir.h"

namespace rt {
namespace {

void checkFurnace(const Scene& scene, const std::string& integrator, float rho, float Le, int spp) {
    INFO("rho = " << rho);
    test::checkFurnaceMean(scene, integrator, Le / (1.0 - rho), spp);
}

TEST_CASE("white furnace: radiance Le / (1 - rho) for every estimator") {
    for (float rho : {0.5f, 0.9f}) {
        for (const char* integrator : {"pt-mis", "pt-nee", "pt-bsdf"}) {
            checkFurnace(test::furnaceSphere(rho, 1.0f), integrator, rho, 1.0f, 32);
            checkFurnace(test::furnaceBox(rho, 0.5f), integrator, rho, 0.5f, 32);
        }
    }
}

TEST_CASE("white furnace with the power heuristic") {
    test::RenderJob job;
    job.integratorSettings.mis = MisHeuristic::Power;
    job.spp = 32;
    const test::Rendered r = test::renderScene(test::furnaceBox(0.9f, 1.0f), job);
    const test::MeanEstimate e = test::imageMean(r.film, 1);
    CHECK(std::fabs(e.mean - 10.0) < 5.0 * e.standardError);
}

TEST_CASE("max depth N gives the partial Neumann sum L_N") {
    // In the furnace, paths of at most N segments see Le (1 + rho + ... + rho^(N-1)).
    const float rho = 0.5f;
    for (int depth : {1, 2, 3}) {
        test::RenderJob job;
        job.integratorSettings.maxDepth = depth;
        job.spp = 32;
        const test::Rendered r = test::renderScene(test::furnaceSphere(rho, 1.0f), job);
        const double expected = (1.0 - std::pow(rho, depth)) / (1.0 - rho);
        const test::MeanEstimate e = test::imageMean(r.film, 0);
        INFO("depth " << depth << ": " << e.mean << " +- " << e.standardError << ", expected " << expected);
        CHECK(std::fabs(e.mean - expected) < 5.0 * e.standardError + 1e-6);
    }
}

// BSDF sampling only, light sampling only and their MIS combination are three
// unbiased estimators of the same image: their means must agree, per quadrant. Each
// image is 16 batches of spp / 16 samples with seeds of its own, so that pt-nee and
// pt-mis are also compared pixel by pixel (image_ztest.h). Not pt-bsdf: at this spp
// most of a pixel's BSDF samples miss the small light, its batch means are far from
// normal, and a pixel whose samples all missed looks like an outlier.
void checkEstimatorsAgree(const char* sceneName, int spp) {
    const Scene scene = test::builtinScene(sceneName, 32);
    std::vector<std::vector<Film>> batches;
    for (const char* integrator : {"pt-mis", "pt-nee", "pt-bsdf"}) {
        test::RenderJob job;
        job.integrator = integrator;
        job.spp = spp / 16;
        job.seed = 1 + 100 * batches.size();
        job.threads = 2;
        batches.push_back(test::renderBatches(scene, job, 16));
    }
    const Film mis = test::mergedFilm(batches[0]);
    test::checkQuadrantsAgree(mis, test::mergedFilm(batches[1]), std::string(sceneName) + ": pt-nee vs pt-mis");
    test::checkQuadrantsAgree(mis, test::mergedFilm(batches[2]), std::string(sceneName) + ": pt-bsdf vs pt-mis");
    test::checkImagesAgree(test::meanOfBatches(batches[1]), test::meanOfBatches(batches[0]),
                           std::string(sceneName) + ": pt-nee vs pt-mis, per pixel");
}

TEST_CASE("estimator consistency: BSDF-only, light-only and MIS agree") {
    checkEstimatorsAgree("cornell", 64);
    checkEstimatorsAgree("cornell-area-spheres", 64);
}

// The defaults chosen by measurement (Owen-scrambled Sobol samples, roulette from the
// third hit on, edge samples: IntegratorSettings and RenderSettings) change the noise,
// not the image: per pixel and per quadrant they agree with the lecture's estimator
// exactly as it stands (independent samples, roulette with the reflectance from the
// first hit, the camera ray's own emission). 16
// batches of 4 spp each with seeds of their own; a scrambled Sobol batch is unbiased, so
// batch means are independent estimates like any other.
TEST_CASE("the default render converges to the lecture's estimator's image, per pixel") {
    for (const char* sceneName : {"cornell", "cornell-area-spheres"}) {
        const Scene scene = test::builtinScene(sceneName, 32);
        test::RenderJob defaults;
        defaults.sampler = RenderSettings{}.sampler;
        defaults.spp = 4;
        defaults.threads = 2;
        test::RenderJob lecture = defaults;
        lecture.sampler = SamplerKind::Independent;
        lecture.integratorSettings.minDepth = 0;
        lecture.edgeSamples = 1;
        lecture.seed = 1000;
        REQUIRE(defaults.sampler == SamplerKind::Sobol);
        REQUIRE(defaults.integratorSettings.minDepth == 3);
        REQUIRE(defaults.edgeSamples == 16);
        const std::vector<Film> a = test::renderBatches(scene, defaults, 16), b = test::renderBatches(scene, lecture, 16);
        const std::string what = std::string(sceneName) + ": defaults against the lecture's estimator";
        test::checkQuadrantsAgree(test::mergedFilm(a), test::mergedFilm(b), what);
        test::checkImagesAgree(test::meanOfBatches(a), test::meanOfBatches(b), what + ", per pixel");
    }
}

// Sampling triangle lights by solid angle (light/spherical_triangle.h) changes the noise,
// not the image: pt-mis and pt-nee with it converge to the images of area sampling, per
// pixel (image_ztest.h) and per quadrant. 16 batches of 4 spp each, independent seeds.
void checkSameImageAsArea(const Scene& scene, const std::string& label, TriangleSampling sampling, uint64_t seed) {
    for (const char* integrator : {"pt-mis", "pt-nee"}) {
        std::vector<Film> byMode[2];
        for (int mode = 0; mode < 2; ++mode) {
            test::RenderJob job;
            job.integrator = integrator;
            job.spp = 4;
            job.seed = seed + 100 * uint64_t(mode);
            job.threads = 2;
            job.triangleSampling = mode == 0 ? sampling : TriangleSampling::Area;
            byMode[mode] = test::renderBatches(scene, job, 16);
        }
        const std::string what = label + ", " + integrator + " against area sampling";
        test::checkQuadrantsAgree(test::mergedFilm(byMode[0]), test::mergedFilm(byMode[1]), what);
        test::checkImagesAgree(test::meanOfBatches(byMode[0]), test::meanOfBatches(byMode[1]), what + ", per pixel");
    }
}

TEST_CASE("solid-angle light sampling: the image of area sampling, per pixel") {
    for (const char* sceneName : {"cornell", "cornell-area-diffuse"})
        checkSameImageAsArea(test::builtinScene(sceneName, 32), std::string(sceneName) + " by solid angle",
                             TriangleSampling::SolidAngle, 1000);
}

// A floor under a large two-sided panel (lens.scene without the lens and the spheres): from
// every floor point the panel's triangles span well over 0.1 sr, so adaptive sampling
// takes its solid-angle branch almost everywhere; it must give area sampling's image.
Scene floorUnderPanel() {
    Scene s;
    Material floor, panel;
    floor.kd = Spectrum(0.5f);
    panel.ke = Spectrum(3.0f);
    panel.twoSidedEmission = true;
    const uint32_t mf = s.addMaterial(floor), mp = s.addMaterial(panel);
    s.positions = {Vec3(-10, 0, -10), Vec3(-10, 0, 10), Vec3(10, 0, 10), Vec3(10, 0, -10),
                   Vec3(-3, 4, -3),   Vec3(3, 4, -3),   Vec3(3, 4, 3),   Vec3(-3, 4, 3)};
    for (const auto& t : {std::array<uint32_t, 4>{0, 1, 2, mf}, {0, 2, 3, mf}, {4, 5, 6, mp}, {4, 6, 7, mp}}) {
        Triangle tri{{t[0], t[1], t[2]}};
        tri.material = t[3];
        REQUIRE(s.addTriangle(tri));
    }
    s.camera.eye = Vec3(0, 1.2f, 9);
    s.camera.forward = Vec3(0, -0.7f, -9);
    s.camera.vfovDegrees = 40.0f;
    s.camera.width = s.camera.height = 32;
    return s;
}

TEST_CASE("adaptive triangle-light sampling near a large light: the image of area sampling, per pixel") {
    const Scene scene = floorUnderPanel();
    {
        const LightSet lights(scene);
        CHECK(lights.sphericalSolidAngle(2, Vec3(0, 0, 0)) > 0.0f);   // under the panel
        CHECK(lights.sphericalSolidAngle(2, Vec3(0, 0, 60)) == 0.0f);  // far away: by area
    }
    checkSameImageAsArea(scene, "floor under a panel, adaptive", TriangleSampling::Adaptive, 2000);
}

bool sameFilm(const Film& a, const Film& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (std::memcmp(a.sums(x, y), b.sums(x, y), 3 * sizeof(uint64_t)) != 0 ||
                a.sampleCount(x, y) != b.sampleCount(x, y))
                return false;
    return true;
}

TEST_CASE("determinism: the same image for any thread count and tile size") {
    const Scene scene = test::builtinScene("cornell-area-spheres", 40);
    test::RenderJob job;
    job.spp = 4;
    const test::Rendered one = test::renderScene(scene, job);
    job.threads = 2;
    const test::Rendered two = test::renderScene(scene, job);
    job.tile = 7;
    job.threads = 3;
    const test::Rendered odd = test::renderScene(scene, job);
    CHECK(sameFilm(one.film, two.film));
    CHECK(sameFilm(one.film, odd.film));
    job.seed = 2;
    const test::Rendered otherSeed = test::renderScene(scene, job);
    CHECK_FALSE(sameFilm(one.film, otherSeed.film));
}

// The renderer traces camera rays in 4x4 packets by default (RenderSettings::
// cameraPackets); the packet kernels return the single-ray hits bit for bit, so the
// films must be identical. 22 pixels: blocks cut by the tile (16) and image edges.
TEST_CASE("camera packets: the same film as one camera ray at a time") {
    const auto checkSame = [](const Scene& scene, test::RenderJob job, const std::string& what) {
        INFO(what);
        job.cameraPackets = false;
        const test::Rendered single = test::renderScene(scene, job);
        job.cameraPackets = true;
        const test::Rendered packets = test::renderScene(scene, job);
        CHECK(sameFilm(single.film, packets.film));
        CHECK(single.stats.rays == packets.stats.rays);
    };
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        const Scene scene = test::builtinScene(info.name, 22);
        for (AccelLayout layout : kAccelLayouts) {
            test::RenderJob job;
            job.spp = 2;
            job.layout = layout;
            checkSame(scene, job, std::string(info.name) + ", " + accelLayoutName(layout));
        }
    }
    // Every method that takes the traced hits, a thin lens (origins differ per
    // lane), the Sobol sampler and the per-bounce films.
    Scene lens = test::builtinScene("cornell-area-spheres", 22);
    lens.camera.lensRadius = 0.05f;
    lens.camera.focusDistance = 3.0f;
    std::vector<Film> bounces(3, Film(22, 22));
    for (const IntegratorInfo& method : integrators()) {
        test::RenderJob job;
        job.integrator = method.name;
        job.spp = 2;
        job.sampler = SamplerKind::Sobol;
        job.bounceFilms = method.splitsBounces ? &bounces : nullptr;
        checkSame(lens, job, std::string("thin lens, ") + method.name);
    }
}

// Edge samples (render/edge_samples.h) change the noise, not the image: with and without
// them the Cornell box agrees per pixel and per quadrant, and on the pixels they mark as
// the light's outline the variance of a pixel's mean falls to a fraction. There each
// sample's 16 rays stratify with the others' (4 x 16 Sobol points a batch against 4), and
// the coverage of an edge converges about as 1/N^2: a 16th of the variance or less, where
// the path's other light adds nothing comparable; the bound asserted is a half.
TEST_CASE("edge samples: the same image, a fraction of the noise on the light's outline") {
    const Scene scene = test::builtinScene("cornell", 48);
    test::RenderJob job;
    job.sampler = SamplerKind::Sobol;
    job.spp = 4;
    job.threads = 2;
    job.edgeSamples = 16;
    const test::MeanImage edged = test::meanOfBatches(test::renderBatches(scene, job, 16));
    job.edgeSamples = 1;
    job.seed = 1000;
    const test::MeanImage plain = test::meanOfBatches(test::renderBatches(scene, job, 16));
    test::checkImagesAgree(edged, plain, "16 edge samples against the camera rays' own emission, per pixel");

    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const LightSet lights(scene, LightSelection::Power, TriangleSampling::Adaptive, EnvironmentSampling::Importance);
    const SceneView view{scene, *accel, lights};
    const std::unique_ptr<Integrator> integrator = makeIntegrator("pt-mis", view, {});
    RenderSettings settings;
    settings.edgeSamples = 16;
    const CameraRays camera(scene.camera);
    const EdgeSampler edges(camera, view, settings, *integrator);
    REQUIRE(edges.active());
    int count = 0;
    double edgedVariance = 0.0, plainVariance = 0.0;
    for (int y0 = 0; y0 < 48; y0 += 4) {
        for (int x0 = 0; x0 < 48; x0 += 4) {
            const PacketMask mask = edges.edgePixels(x0, y0, x0 + 4, y0 + 4);
            for (int lane = 0; lane < 16; ++lane) {
                if (!(mask >> lane & 1u)) continue;
                ++count;
                const size_t i = 3 * (size_t(y0 + lane / 4) * 48 + size_t(x0 + lane % 4));
                for (int c = 0; c < 3; ++c) {
                    edgedVariance += edged.varianceOfMean[i + c];
                    plainVariance += plain.varianceOfMean[i + c];
                }
            }
        }
    }
    MESSAGE(count << " edge pixels; variance of their means " << edgedVariance << " against " << plainVariance);
    CHECK(count > 0);
    CHECK(count < 48 * 48 / 10);  // the outline, not the light or the room
    CHECK(edgedVariance < 0.5 * plainVariance);

    // Where nothing the camera sees emits (a point light), nothing changes, bit for bit.
    const Scene point = test::builtinScene("cornell-point", 16);
    job.edgeSamples = 16;
    const test::Rendered a = test::renderScene(point, job);
    job.edgeSamples = 1;
    CHECK(sameFilm(a.film, test::renderScene(point, job).film));
}

TEST_CASE("film: fixed point rounds, saturates and drops non-finite samples") {
    Film film(2, 1);
    FilmCounters counters;
    film.addSample(0, 0, Spectrum(0.25f, 1.0f, 3.0f), 1, counters);
    film.addSample(0, 0, Spectrum(0.25f, 1.0f, 3.0f), 2, counters);
    film.addSample(1, 0, Spectrum(std::nanf(""), 1.0f, 1.0f), 3, counters);
    film.addSample(1, 0, Spectrum(1e30f, 1.0f, 1.0f), 4, counters);
    film.addSample(1, 0, Spectrum(1e30f, 1.0f, 1.0f), 5, counters);
    const std::vector<float> rgb = film.resolve();
    CHECK(rgb[0] == 0.25f);
    CHECK(rgb[1] == 1.0f);
    CHECK(rgb[2] == 3.0f);
    CHECK(counters.dropped == 1);
    CHECK(counters.saturated == 2);
    CHECK(film.sampleCount(1, 0) == 3);
    CHECK(film.sums(1, 0)[0] == (uint64_t(1) << 63));  // clamped, never wrapped
    CHECK(rgb[4] == doctest::Approx(2.0 / 3.0));
}

// Rough materials (material/microfacet_bsdf.h) on spheres over a diffuse floor: a rough
// gold metal, rough glass, a glTF plastic, a half-metal and diffuse under a rough mirror,
// lit by a constant sky or a spherical lamp. Rough enough (alpha >= 0.1) that light
// sampling alone finds their lobes: sharper ones are tests/microfacet_test.cpp's.
enum class Lighting { Sky, Lamp };
Scene roughMaterialsScene(int size, Lighting lighting) {
    const std::string text =
        "camera eye 0 2.2 6.5 target 0 0.9 0 fov 40\n"
        "film " + std::to_string(size) + " " + std::to_string(size) + "\n" +
        (lighting == Lighting::Sky ? "background 0.6 0.7 0.8\n" : "material lamp ke 6\nsphere 1 4 3 0.8 lamp\n") +
        "material floor kd 0.5\n"
        "material gold kd 1 0.78 0.34 metallic 1 roughness 0.35\n"
        "material frosted ior 1.5 roughness 0.5\n"
        "material plastic kd 0.1 0.3 0.8 metallic 0 roughness 0.5\n"
        "material half kd 0.8 metallic 0.5 roughness 0.6\n"
        "material coated kd 0.3 0.1 0.1 km 0.6 roughness 0.4\n"
        "sphere 0 -1000 0 1000 floor\n"
        "sphere -1.3 1 0 1 gold\n"
        "sphere 1.3 1 0.2 1 frosted\n"
        "sphere 0 0.5 1.6 0.5 plastic\n"
        "sphere -2.2 0.4 1.8 0.4 half\n"
        "sphere 2 0.4 2 0.4 coated\n";
    const test::ScratchDir dir;
    std::vector<std::string> warnings;
    return loadScene(dir.write("rough.scene", text), warnings);
}

// pt-bsdf, pt-nee and pt-mis agree on rough materials per pixel and per quadrant: the GGX
// lobes' eval (light sampling's) and sample (BSDF sampling's) describe one BSDF. pt-bsdf
// under the sky, which it finds often enough; pt-nee under the lamp. (pt-nee under the sky
// meets a glossy lobe only by rare uniform shadow rays, whose outliers the per-pixel test
// flags; and the lamp beside the sky makes pt-nee dark under power-based light selection
// whatever the materials, already without any GGX lobe: reported.) Where MIS weights
// favour BSDF sampling, as for these lobes, a wrong pdf shows in pt-mis as much as in
// pt-bsdf: tests/microfacet_test.cpp's chi-square tests are the ones that catch it.
void checkRoughAgree(const Scene& scene, const char* other, const std::string& what) {
    std::vector<std::vector<Film>> batches;
    for (const char* integrator : {"pt-mis", other}) {
        test::RenderJob job;
        job.integrator = integrator;
        job.spp = 16;
        job.seed = 7 + 100 * batches.size();
        job.threads = 2;
        batches.push_back(test::renderBatches(scene, job, 16));
    }
    const std::string label = what + ": " + other + " vs pt-mis";
    test::checkImagesAgree(test::meanOfBatches(batches[1]), test::meanOfBatches(batches[0]), label + ", per pixel");
    test::checkQuadrantsAgree(test::mergedFilm(batches[0]), test::mergedFilm(batches[1]), label);
}

TEST_CASE("rough materials: BSDF-only, light-only and MIS agree per pixel") {
    checkRoughAgree(roughMaterialsScene(24, Lighting::Sky), "pt-bsdf", "rough materials under a sky");
    checkRoughAgree(roughMaterialsScene(24, Lighting::Lamp), "pt-nee", "rough materials under a lamp");
}

// The microfacet kernel chosen for the scene and the generic one give the same film.
TEST_CASE("rough materials: the specialised kernel is the generic one bit for bit") {
    const Scene scene = roughMaterialsScene(16, Lighting::Lamp);  // one light: no light choice
    test::RenderJob job;
    job.spp = 4;
    const Film specialised = test::renderScene(scene, job).film;
    job.integratorSettings.forceGeneric = true;
    const Film generic = test::renderScene(scene, job).film;
    CHECK(specialised.rawSums() == generic.rawSums());
    CHECK(specialised.rawCounts() == generic.rawCounts());
}

}  // namespace
}  // namespace rt
