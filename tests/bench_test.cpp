// The benchmark mode's workload (perf/bench_workload.h) at a tiny scale: its film
// checksums equal those of ordinary renders with the same settings at any thread
// count, its ray kernels agree with each other, and the checksum itself is pinned.
#include <doctest/doctest.h>

#include "perf/bench_workload.h"
#include "perf/checksum.h"
#include "render_harness.h"

namespace rt {
namespace {

TEST_CASE("bench: the film checksum is FNV-1a of the film's integers, little-endian") {
    Film film(2, 1);
    film.rawSums()[0] = 12345;
    film.rawSums()[2] = uint64_t(1) << 40;
    film.rawCounts()[0] = 3;
    // The same bytes hashed by an independent FNV-1a (Python): pinned, so the value
    // stays comparable with older results and other machines.
    CHECK(perf::filmChecksum(film) == 0x11b1836a805bd4b7ull);
    film.rawCounts()[1] = 1;
    CHECK(perf::filmChecksum(film) == 0x71b6d7622a261826ull);
    CHECK(perf::filmChecksum(Film(1, 2)) != perf::filmChecksum(Film(2, 1)));
}

TEST_CASE("bench: the film checksum taken band by band, empty rows by the shortcut for zeros") {
    Film film(3, 7);
    for (size_t i = 0; i < film.rawSums().size(); ++i) film.rawSums()[i] = i * 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < 3 * 4; ++i) film.rawCounts()[i] = uint32_t(i + 1);  // rows 4..6 stay empty
    perf::FilmChecksum bands(3, 7);
    for (int y0 : {0, 2}) {
        Film band(3, 2);
        for (size_t i = 0; i < band.rawCounts().size(); ++i) {
            const size_t at = size_t(y0) * 3 + i;
            band.rawCounts()[i] = film.rawCounts()[at];
            for (int c = 0; c < 3; ++c) band.rawSums()[3 * i + c] = film.rawSums()[3 * at + c];
        }
        bands.addRows(band);
    }
    for (size_t i = 3 * 3 * 4; i < film.rawSums().size(); ++i) film.rawSums()[i] = 0;
    bands.addEmptyRows(3);
    CHECK(bands.value() == perf::filmChecksum(film));
    perf::Fnv1a64 zeros, oneByOne;
    zeros.addZeros(1000003);
    for (int i = 0; i < 1000003; ++i) oneByOne.add(0, 1);
    CHECK(zeros.value() == oneByOne.value());
}

TEST_CASE("bench: every render case's checksum equals a normal render's, on 1 and 2 threads") {
    const perf::Workload w = perf::benchWorkload(0.01);
    REQUIRE(w.renders.size() >= 4);
    for (const perf::RenderCase& c : w.renders) {
        INFO(c.scene << ", " << samplerName(c.sampler) << ", " << c.size << "x" << c.size << ", " << c.spp << " spp");
        const perf::RenderRun one = perf::runRenderCase(c, 1), two = perf::runRenderCase(c, 2);
        test::RenderJob job;
        job.integrator = c.integrator;
        job.sampler = c.sampler;
        job.seed = c.seed;
        job.spp = c.spp;
        job.threads = 2;
        job.tile = 5;  // another tiling too
        const test::Rendered normal = test::renderScene(test::builtinScene(c.scene.c_str(), c.size), job);
        CHECK(one.checksum == two.checksum);
        CHECK(one.checksum == perf::filmChecksum(normal.film));
        CHECK(one.stats.paths == uint64_t(c.size) * c.size * c.spp);
        CHECK(one.stats.dropped == 0);
        job.seed += 1;
        CHECK(perf::filmChecksum(test::renderScene(test::builtinScene(c.scene.c_str(), c.size), job).film) !=
              one.checksum);
    }
}

TEST_CASE("bench: a render case times each progressive pass (1, 2, 4, ... samples)") {
    const perf::RenderRun run = perf::runRenderCase({"cornell", "pt-mis", SamplerKind::Independent, 1, 32, 12}, 1);
    REQUIRE(run.passMpaths.size() == 4);  // 1 + 2 + 4 + 5 samples
    for (double mpaths : run.passMpaths) CHECK(mpaths > 0.0);
}

TEST_CASE("bench: ray kernels give the same answers on 1 and 2 threads, single rays and packets") {
    for (const perf::RayCase& c : perf::benchWorkload(0.001).rays) {
        INFO(c.scene);
        const perf::RayCaseResult r = perf::runRayCase(c, {1, 2}, 1);
        CHECK_FALSE(r.stopped);
        for (int kind = 0; kind < perf::kRayKindCount; ++kind) {
            INFO(perf::kRayKindNames[kind]);
            CHECK(r.kinds[kind].mismatches == 0);
            CHECK(r.kinds[kind].rays > 0);
            CHECK(r.kinds[kind].seconds.size() == 2);
            // One timed pass per thread count, each its own figure for --baseline's noise.
            REQUIRE(r.kinds[kind].passSeconds.size() == 2);
            CHECK(r.kinds[kind].passSeconds[1].size() == 1);
            CHECK(r.kinds[kind].passSeconds[1][0] > 0.0);
        }
        CHECK(r.kinds[perf::kCameraPacket].checksum == r.kinds[perf::kCameraSingle].checksum);
        CHECK(r.kinds[perf::kShadowPacket].checksum == r.kinds[perf::kShadowSingle].checksum);
        CHECK(r.kinds[perf::kDiffuse].checksum != r.kinds[perf::kCameraSingle].checksum);
    }
}

}  // namespace
}  // namespace rt
