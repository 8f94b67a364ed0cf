// The environment light (scene/environment.h, light/environment_light.h): image files
// read in the right orientation, bad ones refused; the mapping and rotation convention
// on an asymmetric map; the sampling density against a chi-square test; a constant map
// against the constant background; the white furnace; importance against uniform
// sampling, per pixel, under a small bright sun.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "bench/sun_sky.h"
#include "chi_square.h"
#include "core/rng.h"
#include "image_ztest.h"
#include "platform/image.h"
#include "render_harness.h"
#include "scene/features.h"
#include "scene/hdr_image.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scratch_dir.h"

namespace rt {
namespace {

using Texels = std::vector<Spectrum>;  // row 0 the top

// A PFM of the texels, through the renderer's own writer (which stores rows bottom first).
std::string writeMap(const test::ScratchDir& dir, const std::string& name, int w, int h, const Texels& texels) {
    const std::string path = dir.write(name, "");
    REQUIRE(platform::writePfm(path, w, h, &texels[0].x) == "");
    return path;
}

// Texel (x, y) of a w x h map: a distinct colour for every texel.
Spectrum distinctTexel(int x, int y, int w) { return Spectrum(float(x + 1), float(y + 1), float(y * w + x + 1)); }

Texels distinctMap(int w, int h) {
    Texels t;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) t.push_back(distinctTexel(x, y, w));
    return t;
}

using bench::sunAndSky;
using bench::texelCentre;  // by the documented convention, no rotation

TEST_CASE("environment images: PFM rows bottom first, both byte orders and grey; Radiance .hdr through stb") {
    test::ScratchDir dir;
    const int w = 5, h = 3;
    const Texels texels = distinctMap(w, h);
    const HdrImage pfm = readHdrImage(writeMap(dir, "map.pfm", w, h, texels));
    REQUIRE(pfm.width == w);
    REQUIRE(pfm.height == h);
    CHECK(std::memcmp(pfm.pixels.data(), texels.data(), texels.size() * sizeof(Spectrum)) == 0);

    // Big-endian grey: 2 x 2, bottom row (1, 2), top row (3, 4).
    std::string grey = "Pf\n2 2\n1.0\n";
    for (const float v : {1.0f, 2.0f, 3.0f, 4.0f}) {
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        grey.append({char(b[3]), char(b[2]), char(b[1]), char(b[0])});
    }
    const HdrImage g = readHdrImage(dir.write("grey.PFM", grey));
    REQUIRE(g.pixels.size() == 4);
    CHECK(g.pixels[0] == Spectrum(3.0f));
    CHECK(g.pixels[1] == Spectrum(4.0f));
    CHECK(g.pixels[2] == Spectrum(1.0f));

    // Flat RGBE, 2 x 1: (m + 0) 2^(e - 136) per channel, stb's decoding.
    std::string rgbe = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n";
    rgbe.append({char(128), char(64), char(0), char(129)});  // (1, 0.5, 0)
    rgbe.append({char(128), char(128), char(128), char(133)});  // (16, 16, 16)
    const HdrImage hdr = readHdrImage(dir.write("map.hdr", rgbe));
    REQUIRE(hdr.width == 2);
    REQUIRE(hdr.height == 1);
    CHECK(hdr.pixels[0] == Spectrum(1.0f, 0.5f, 0.0f));
    CHECK(hdr.pixels[1] == Spectrum(16.0f));
}

// The message of the InputError that loading `path` as an environment throws ("" if none).
std::string environmentError(const std::string& path) {
    try {
        loadEnvironmentMap(path, 1.0f, 0.0f);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST_CASE("environment images: bad files give one line naming the file and the problem") {
    test::ScratchDir dir;
    const struct {
        const char* name;
        std::string bytes;
        const char* problem;
    } cases[] = {
        {"short.pfm", "PF\n4 4\n-1.0\n" + std::string(40, '\0'), "PFM data is shorter than its header says"},
        {"magic.pfm", "P6\n4 4\n255\n", "not a PFM file"},
        {"header.pfm", "PF\nfour 4\n-1.0\n", "bad PFM header"},
        {"huge.pfm", "PF\n100000 4\n-1.0\n", "image size 100000x4 is not 1 to 65536 a side"},
        {"text.hdr", "hello\n", "not a Radiance .hdr file"},
        {"cut.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 8\n\x80\x80", "the .hdr data ends early"},
        {"layout.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+Y 8 +X 8\n", "bad .hdr file ("},
        {"map.png", "\x89PNG", "unsupported image format (want .hdr or .pfm)"},
    };
    for (const auto& c : cases) {
        const std::string path = dir.write(c.name, c.bytes);
        const std::string message = environmentError(path);
        INFO(std::string(c.name) << ": " << message);
        CHECK(message.rfind(path + ": ", 0) == 0);
        CHECK(message.find(c.problem) != std::string::npos);
        CHECK(message.find('\n') == std::string::npos);
    }
    CHECK(environmentError(dir.file("missing.hdr")) == dir.file("missing.hdr") + ": cannot open the image");
    const std::string negative = writeMap(dir, "negative.pfm", 2, 1, {Spectrum(1.0f), Spectrum(1.0f, -1.0f, 0.0f)});
    CHECK(environmentError(negative) ==
          negative + ": texel (1, 0) is negative or not finite (row 0 the top)");

    // In a .scene file: the scene's line for what the scene gets wrong.
    const std::string map = writeMap(dir, "ok.pfm", 2, 1, {Spectrum(1.0f), Spectrum(1.0f)});
    const std::string geometry = "material m kd 0.5 0.5 0.5\nsphere 0 0 0 1 m\n";
    const struct {
        std::string text;
        const char* message;
    } scenes[] = {
        {"environment ok.pfm\nbackground 1 1 1\n", "b.scene:2: background and environment exclude each other"},
        {"environment nothere.hdr\n", "b.scene:1: cannot read environment 'nothere.hdr': no such file"},
        {"environment ok.pfm scale 0\n", "b.scene:1: scale must be > 0"},
        {"environment ok.pfm spin 3\n", "b.scene:1: unknown environment option 'spin'"},
        {"environment ok.pfm\nenvironment ok.pfm\n", "b.scene:2: environment redefined (first on line 1)"},
        {"environment negative.pfm\n", "negative.pfm: texel (1, 0) is negative"},
    };
    for (const auto& s : scenes) {
        const std::string path = dir.write("b.scene", s.text + geometry);
        std::string message;
        try {
            std::vector<std::string> warnings;
            loadScene(path, warnings);
        } catch (const InputError& e) {
            message = e.what();
        }
        INFO(s.text);
        CHECK(message.find(s.message) != std::string::npos);
    }
}

TEST_CASE("environment mapping: Blender's equirectangular convention, +Y up, and rotation about +Y") {
    const int w = 8, h = 4;
    const EnvironmentMap map("asymmetric", w, h, distinctMap(w, h), 2.0f, 0.0f);
    const auto texelOf = [&](const EnvironmentMap& m, const Vec3& d) {
        const size_t i = m.texelIndex(glm::normalize(d));
        return std::pair<int, int>(int(i % w), int(i / w));
    };
    // Every texel's centre looks up that texel, and the radiance is scaled.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            CHECK(texelOf(map, texelCentre(x, y, w, h)) == std::pair<int, int>(x, y));
            CHECK(map.radiance(texelCentre(x, y, w, h)) == 2.0f * distinctTexel(x, y, w));
        }
    // The named directions: +Y the top row, the image centre +X, its right half toward +Z.
    using XY = std::pair<int, int>;
    CHECK(texelOf(map, Vec3(0, 1, 0)).second == 0);
    CHECK(texelOf(map, Vec3(0, -1, 0)).second == h - 1);
    CHECK(texelOf(map, Vec3(1, 0.1f, 0.01f)) == XY(w / 2, h / 2 - 1));    // just right of the centre, above the horizon
    CHECK(texelOf(map, Vec3(1, 0.1f, -0.01f)) == XY(w / 2 - 1, h / 2 - 1));
    CHECK(texelOf(map, Vec3(-0.01f, -0.1f, 1)) == XY(3 * w / 4, h / 2));  // +Z: three quarters across
    CHECK(texelOf(map, Vec3(-0.01f, -0.1f, -1)) == XY(w / 4 - 1, h / 2));  // -Z: one quarter across
    CHECK(texelOf(map, Vec3(-1, 0.1f, -0.01f)) == XY(0, h / 2 - 1));      // -X: the left and right edges
    CHECK(texelOf(map, Vec3(-1, 0.1f, 0.01f)) == XY(w - 1, h / 2 - 1));
    // rotate 90: the centre faces (cos 90, 0, -sin 90) = -Z, and +X what was at +Z.
    const EnvironmentMap turned("asymmetric", w, h, distinctMap(w, h), 1.0f, 90.0f);
    CHECK(texelOf(turned, Vec3(0.01f, 0.1f, -1)) == XY(w / 2, h / 2 - 1));
    CHECK(texelOf(turned, Vec3(1, -0.1f, 0.01f)) == XY(3 * w / 4, h / 2));
    for (const float degrees : {90.0f, -30.0f, 400.0f})
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const EnvironmentMap r("r", w, h, distinctMap(w, h), 1.0f, degrees);
                const Vec3 d = texelCentre(x, y, w, h);
                const float a = glm::radians(degrees);
                const Vec3 rotated(std::cos(a) * d.x + std::sin(a) * d.z, d.y, -std::sin(a) * d.x + std::cos(a) * d.z);
                CHECK(texelOf(r, rotated) == XY(x, y));
            }

    // End to end: a camera at the origin looking +X, up +Y, sees the centre texels; the
    // right of its image (right = forward x up = +Z) shows the map's right of centre.
    test::ScratchDir dir;
    const std::string path = writeMap(dir, "asym.pfm", w, h, distinctMap(w, h));
    const std::string scene = dir.write("look.scene", "camera eye 0 0 0 forward 1 0.1 0 fov 2\nfilm 2 1\n"
                                                      "environment asym.pfm\nmaterial m kd 0.5 0.5 0.5\n"
                                                      "sphere 0 0 -100 1 m\n");
    std::vector<std::string> warnings;
    Scene s = loadScene(scene, warnings);
    s.camera.vfovDegrees = 1.0f;
    s.camera.width = 64;
    s.camera.height = 1;
    s.camera.forward = Vec3(1.0f, 0.1f, 0.0f);
    test::RenderJob job;
    job.spp = 1;
    const std::vector<float> rgb = test::renderScene(s, job).film.resolve();
    CHECK(Vec3(rgb[0], rgb[1], rgb[2]) == distinctTexel(w / 2 - 1, h / 2 - 1, w));   // left: toward -Z
    CHECK(Vec3(rgb[189], rgb[190], rgb[191]) == distinctTexel(w / 2, h / 2 - 1, w));  // right: toward +Z
}

TEST_CASE("environment sampling: the density matches the samples (chi-square) and integrates to one") {
    const int w = 16, h = 8;
    // Smooth and sharp parts, a black band (density zero), a bright texel at the pole.
    Texels texels;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Spectrum L(0.2f + 0.1f * float((x * 7 + y * 3) % 5), 0.5f, 0.1f * float(x));
            if (y == 5) L = Spectrum(0.0f);
            if (y == 0 && x == 3) L = Spectrum(40.0f);
            if (y == 3 && x == 9) L = Spectrum(0.0f, 0.0f, 25.0f);
            texels.push_back(L);
        }
    for (const float degrees : {0.0f, 30.0f}) {
        const EnvironmentMap map("test", w, h, texels, 1.0f, degrees);
        const EnvironmentLight light(map, EnvironmentSampling::Importance);
        INFO("rotate " << degrees);
        // About +Y the histogram's rows follow the map's; about a tilted axis they cut across.
        for (const Vec3 axis : {Vec3(0, 1, 0), glm::normalize(Vec3(0.3f, 0.8f, -0.5f))}) {
            test::SphericalHistogram histogram(Frame(axis), 24, 48);
            Rng rng(7, uint64_t(degrees), 0);
            int mismatched = 0, failed = 0;
            double estimate = 0.0;  // E[L / pdf] = integral of L over the sphere
            constexpr int kSamples = 400000;
            for (int i = 0; i < kSamples; ++i) {
                Vec3 wi;
                Spectrum L;
                float pdf;
                if (!light.sample(Vec2(rng.next1D(), rng.next1D()), wi, L, pdf)) {
                    ++failed;
                    histogram.addOther();
                    continue;
                }
                histogram.add(wi);
                if (pdf != light.pdfW(wi) || L != map.radiance(wi) || !(std::fabs(glm::length(wi) - 1.0f) < 1e-6f))
                    ++mismatched;
                estimate += average(L) / pdf;
            }
            CHECK(mismatched == 0);
            CHECK(failed < 5);  // only where rounding puts a direction over the edge of the black band
            double integral;
            const auto pdfW = [&](const Vec3& d) { return light.pdfW(glm::normalize(d)); };
            const test::ChiSquareResult result = histogram.test(pdfW, &integral);
            CHECK_MESSAGE(result.passes(test::sidakAlpha(1e-4, 4)), result.describe());
            CHECK(integral == doctest::Approx(1.0).epsilon(2e-3));
            const double exact = 4.0 * 3.14159265358979323846 * light.meanRadiance();
            // Luminance sampling of average(L): not zero variance, but close.
            CHECK(estimate / kSamples == doctest::Approx(exact).epsilon(0.01));
        }
    }
    // Uniform sampling: 1 / 4 pi everywhere.
    const EnvironmentMap map("test", w, h, texels, 1.0f, 0.0f);
    const EnvironmentLight uniform(map, EnvironmentSampling::Uniform);
    CHECK(uniform.pdfW(Vec3(0, 1, 0)) == doctest::Approx(0.25 / 3.14159265358979323846));
    CHECK(uniform.bytes() == 0);
}

// A diffuse ground plane and a sphere on it, seen from above the ground.
Scene groundAndSphere(float rho, int size) {
    Scene s;
    Material m;
    m.kd = Spectrum(rho);
    const uint32_t mat = s.addMaterial(m);
    s.positions = {Vec3(-6, 0, -6), Vec3(-6, 0, 6), Vec3(6, 0, 6), Vec3(6, 0, -6)};
    for (const auto& t : {std::array<uint32_t, 3>{0, 1, 2}, {0, 2, 3}}) {
        Triangle tri{{t[0], t[1], t[2]}};
        tri.material = mat;
        REQUIRE(s.addTriangle(tri));
    }
    s.spheres.push_back({Vec3(0, 0.8f, 0), 0.8f, mat});
    s.camera.eye = Vec3(0, 2.0f, -5.0f);
    s.camera.forward = Vec3(0, -0.25f, 1.0f);
    s.camera.vfovDegrees = 45.0f;
    s.camera.width = s.camera.height = size;
    return s;
}

bool sameSums(const Film& a, const Film& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (std::memcmp(a.sums(x, y), b.sums(x, y), 3 * sizeof(uint64_t)) != 0) return false;
    return true;
}

TEST_CASE("a constant environment map: the image of the constant background") {
    Scene background = groundAndSphere(0.6f, 24);
    background.background = Spectrum(0.7f, 0.5f, 0.3f);
    Scene environment = background;
    environment.background = Spectrum(0.0f);
    environment.environment = EnvironmentMap("constant", 8, 4, Texels(32, Spectrum(0.7f, 0.5f, 0.3f)), 1.0f, 20.0f);
    // Sampled uniformly, the map's one light draws the background's directions with the
    // background's density and radiance: bit for bit the same film, for every method.
    for (const char* integrator : {"pt-mis", "pt-nee", "pt-bsdf", "pt-uniform", "distributed", "whitted", "local"}) {
        test::RenderJob job;
        job.integrator = integrator;
        job.spp = 4;
        job.environmentSampling = EnvironmentSampling::Uniform;
        const Film a = test::renderScene(background, job).film, b = test::renderScene(environment, job).film;
        INFO(integrator);
        CHECK(sameSums(a, b));
    }
    // By importance, its density is 1 / 4 pi only up to rounding and the directions differ:
    // the same image within the noise, per pixel.
    test::RenderJob job;
    job.spp = 4;
    job.threads = 2;
    test::checkScenesAgree(background, environment, job, 500, "constant map against background");
}

TEST_CASE("white furnace: a white convex object under a constant white map vanishes") {
    // Every point of a convex object sees the whole environment over its hemisphere:
    // L = rho x 1 off the object, so with rho = 1 every pixel is 1.
    Scene s;
    Material white;
    white.kd = Spectrum(1.0f);
    s.addMaterial(white);
    s.spheres.push_back({Vec3(0, 0, 3), 1.5f, 0});
    s.camera.width = s.camera.height = 16;
    s.environment = EnvironmentMap("white", 16, 8, Texels(128, Spectrum(1.0f)), 1.0f, 0.0f);
    for (const char* integrator : {"pt-mis", "pt-nee", "pt-bsdf"}) test::checkFurnaceMean(s, integrator, 1.0, 16);
}

TEST_CASE("environment importance sampling: the image of uniform sampling under a small bright sun, per pixel") {
    Scene s = groundAndSphere(0.7f, 32);
    const int w = 64, h = 32;
    const Vec3 sun = glm::normalize(Vec3(0.4f, 0.6f, -0.3f));
    s.environment = EnvironmentMap("sun and sky", w, h, sunAndSky(w, h, sun, 10.0f, 30.0f), 1.0f, 35.0f);
    for (const char* integrator : {"pt-mis", "pt-nee"}) {
        test::RenderJob job;
        job.integrator = integrator;
        job.spp = 8;
        job.threads = 2;
        job.seed = 3000;
        const std::vector<Film> importance = test::renderBatches(s, job, 16);
        job.environmentSampling = EnvironmentSampling::Uniform;
        job.integrator = "pt-mis";  // uniform light sampling alone would be far too noisy here
        job.spp = 128;
        job.seed = 4000;
        const std::vector<Film> uniform = test::renderBatches(s, job, 16);
        const std::string what = std::string(integrator) + " by importance against pt-mis uniformly";
        test::checkRegionsAgree(test::mergedFilm(uniform), test::mergedFilm(importance), what, 4);
        test::checkImagesAgree(test::meanOfBatches(importance), test::meanOfBatches(uniform), what + ", per pixel");
    }
}

TEST_CASE("environment: what the light set keeps and --explain says") {
    Scene s = groundAndSphere(0.5f, 8);
    s.background = Spectrum(0.5f);
    const auto omissions = [](const Scene& scene, EnvironmentSampling sampling) {
        const LightSet lights(scene, LightSelection::Auto, TriangleSampling::Adaptive, sampling);
        std::string text;
        for (const Omission& o : storageOmissions(detectFeatures(scene, lights))) text += o.what + ": " + o.why + "\n";
        return std::pair<std::string, size_t>(text, lights.bytes());
    };
    const auto [none, noneBytes] = omissions(s, EnvironmentSampling::Importance);
    CHECK(none.find("environment map and its sampling distribution: the scene has no environment map") !=
          std::string::npos);
    s.background = Spectrum(0.0f);
    s.environment = EnvironmentMap("sky", 16, 8, Texels(128, Spectrum(1.0f)), 1.0f, 0.0f);
    const auto [importance, importanceBytes] = omissions(s, EnvironmentSampling::Importance);
    const auto [uniform, uniformBytes] = omissions(s, EnvironmentSampling::Uniform);
    CHECK(importance.find("environment") == std::string::npos);
    CHECK(uniform.find("environment sampling distribution: the environment is sampled uniformly") != std::string::npos);
    CHECK(uniformBytes == noneBytes);
    CHECK(importanceBytes >= noneBytes + 128 * (sizeof(float) + sizeof(float) + sizeof(double)));
    const LightSet lights(s);
    CHECK(lightKindsText(detectFeatures(s, lights)) == "environment");
}

}  // namespace
}  // namespace rt
