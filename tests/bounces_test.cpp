// --bounces: the per-bounce images are the terms of the Neumann series (lecture
// sec. 4), so they sum to the image and bounce 0 is the emission alone.
#include <doctest/doctest.h>

#include <cstring>

#include "render_harness.h"
#include "scene/builtin.h"

namespace rt {
namespace {

TEST_CASE("bounce images sum to the image; bounce 0 is the emission alone") {
    Scene scene;
    REQUIRE(makeBuiltinScene("cornell-area-spheres", scene));
    scene.camera.width = scene.camera.height = 24;
    const int slots = 4;
    std::vector<Film> bounces(slots, Film(24, 24));
    test::RenderJob job;
    job.spp = 8;
    job.threads = 2;
    job.bounceFilms = &bounces;
    const test::Rendered full = test::renderScene(scene, job);

    // Each film rounds each sample to a multiple of 2^-24 on its own, dithered (film.h):
    // down or up, so by less than 2^-24 (round-to-nearest was half that). A pixel's mean
    // errs by less than that too, so the sum of `slots` films and the image may differ by
    // (slots + 1) 2^-24, never more.
    const double tolerance = (slots + 1) * 1.0 / Film::kScale;
    const std::vector<float> image = full.film.resolve();
    std::vector<std::vector<float>> split;
    for (const Film& f : bounces) split.push_back(f.resolve());
    double maxDiff = 0.0, total = 0.0;
    for (size_t i = 0; i < image.size(); ++i) {
        double sum = 0.0;
        for (const auto& s : split) sum += s[i];
        maxDiff = std::max(maxDiff, std::fabs(sum - image[i]) - 1e-6 * image[i]);
        total += image[i];
    }
    CHECK(maxDiff <= tolerance);
    CHECK(total > 0.0);

    // Bounce 0 holds exactly what a render limited to one segment sees.
    test::RenderJob direct = job;
    direct.bounceFilms = nullptr;
    direct.integratorSettings.maxDepth = 1;
    const test::Rendered emission = test::renderScene(scene, direct);
    bool same = true;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x)
            same = same && std::memcmp(emission.film.sums(x, y), bounces[0].sums(x, y), 3 * sizeof(uint64_t)) == 0;
    CHECK(same);
    // And light of the first bounce exists: the walls are lit.
    double first = 0.0;
    for (float v : split[1]) first += v;
    CHECK(first > 0.0);
}

}  // namespace
}  // namespace rt
