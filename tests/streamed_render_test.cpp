// A streamed render's bands and a render stopped within a pass, then resumed: the
// film bits of one uninterrupted render(), and film files that say which pass was cut.
#include <doctest/doctest.h>

#include <csignal>
#include <memory>
#include <vector>

#include "perf/checksum.h"
#include "platform/signals.h"
#include "platform/threads.h"
#include "render/film_file.h"
#include "render/streamed_render.h"
#include "render_harness.h"
#include "scene/input_error.h"
#include "scratch_dir.h"

namespace rt::test {
namespace {

// 37 x 29 pixels in tiles of 4: 10 x 8 tiles, the last row and column cut short.
constexpr int kWidth = 37, kHeight = 29, kTile = 4;

// cornell at width x height; maxDepth 1 (emitters seen directly, one ray a sample)
// makes an image of millions of pixels cheap.
struct Setup {
    Scene scene;
    std::unique_ptr<Accel> accel;
    LightSet lights;
    SceneView view;
    std::unique_ptr<Integrator> integrator;
    int tile;

    Setup(int width = kWidth, int height = kHeight, int tileSize = kTile, int maxDepth = 0)
        : scene(sized(width, height)), accel(buildAccel(scene)), lights(scene), view{scene, *accel, lights},
          integrator(makeIntegrator("pt-mis", view, depthLimit(maxDepth))), tile(tileSize) {}

    static Scene sized(int width, int height) {
        Scene s = builtinScene("cornell", width);
        s.camera.height = height;
        return s;
    }
    static IntegratorSettings depthLimit(int maxDepth) {
        IntegratorSettings s;
        if (maxDepth) s.maxDepth = maxDepth;
        return s;
    }
    RenderSettings settings(int spp) const {
        RenderSettings s;
        s.spp = spp;
        s.tileSize = tile;
        s.seed = 3;
        return s;
    }
};

bool sameFilm(const Film& a, const Film& b) { return a.rawSums() == b.rawSums() && a.rawCounts() == b.rawCounts(); }

// The rows [y0, y0 + band.height()) of film, as a film of their own.
Film rowsOf(const Film& film, int y0, int rows) {
    Film band(film.width(), rows);
    const size_t at = size_t(y0) * film.width();
    std::copy(film.rawSums().begin() + 3 * at, film.rawSums().begin() + 3 * (at + band.rawCounts().size()),
              band.rawSums().begin());
    std::copy(film.rawCounts().begin() + at, film.rawCounts().begin() + at + band.rawCounts().size(),
              band.rawCounts().begin());
    return band;
}

// Raises SIGTERM (with the stop handlers installed: a stop request) at its n-th sample,
// a stop at a known point of a render on one thread.
class StopAtSample : public Integrator {
public:
    StopAtSample(const Integrator& inner, uint64_t n) : inner_(inner), n_(n) { platform::installStopHandlers(); }
    ~StopAtSample() override { platform::clearStopRequest(); }
    Spectrum Li(const Ray& ray, Sampler& sampler, PathCounters& counters) const override {
        tick();
        return inner_.Li(ray, sampler, counters);
    }
    Spectrum LiTraced(const Ray& ray, const TracedHit& first, Sampler& sampler, PathCounters& counters) const override {
        tick();
        return inner_.LiTraced(ray, first, sampler, counters);
    }
    bool usesTracedHits() const override { return inner_.usesTracedHits(); }
    bool takesEdgeSamples() const override { return inner_.takesEdgeSamples(); }

private:
    void tick() const {
        if (++calls_ == n_) std::raise(SIGTERM);
    }
    const Integrator& inner_;
    uint64_t n_;
    mutable uint64_t calls_ = 0;
};

// Renders setup's image whole and streamed: every band, in order, holds the rows of
// the whole film, and their checksum is the film's. Returns the groups of bands.
int checkBandsOfWholeFilm(const Setup& setup, int spp) {
    const int width = setup.scene.camera.width, height = setup.scene.camera.height;
    Film whole(width, height);
    render(setup.view, *setup.integrator, setup.settings(spp), whole, nullptr);
    int nextRow = 0, progressCalls = 0;
    bool same = true;
    perf::FilmChecksum checksum(width, height);
    const RenderStats stats = renderStreamed(
        setup.view, *setup.integrator, setup.settings(spp), width, height,
        [&](int firstRow, const Film& band) {
            same = same && firstRow == nextRow && band.width() == width &&
                   band.height() == std::min(setup.tile, height - firstRow) &&
                   sameFilm(band, rowsOf(whole, firstRow, band.height()));
            nextRow += band.height();
            checksum.addRows(band);
            return true;
        },
        [&](int rows, int total, double) { same = same && rows == nextRow && total == height && ++progressCalls; });
    CHECK(same);
    CHECK(nextRow == height);
    CHECK(checksum.value() == perf::filmChecksum(whole));
    CHECK(stats.spp == spp);
    CHECK(stats.paths == uint64_t(spp) * width * height);
    CHECK(stats.streamed);
    CHECK_FALSE(stats.stopped);
    return progressCalls;
}

TEST_CASE("streamed render: every band, in order, holds the rows of the whole film") {
    const Setup setup;
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        platform::setThreadCount(threads);
        for (int spp : {1, 21}) {  // 21: more than one piece of samples per tile
            CAPTURE(spp);
            checkBandsOfWholeFilm(setup, spp);
        }
    }
    // 1100 x 1999 in tiles of 16: 125 bands, the last one and the last column cut short,
    // in groups of at least 2^20 pixels (60 bands).
    const Setup big(1100, 1999, 16, 1);
    platform::setThreadCount(2);
    CHECK(checkBandsOfWholeFilm(big, 1) > 1);
}

TEST_CASE("streamed render: a failing sink stops it; so does a stop signal, within the group of bands") {
    const Setup setup;
    platform::setThreadCount(1);
    int bands = 0;
    renderStreamed(setup.view, *setup.integrator, setup.settings(2), kWidth, kHeight,
                   [&](int, const Film&) { return ++bands < 2; }, nullptr);
    CHECK(bands == 2);

    // The stop comes in the fourth band (of 1100 pixels by 16, one sample each) of the
    // first group of bands; the other groups are not rendered.
    const Setup big(1100, 1999, 16, 1);
    Film whole(1100, 1999);
    render(big.view, *big.integrator, big.settings(1), whole, nullptr);
    const StopAtSample stopping(*big.integrator, 3 * 1100 * 16 + 5);
    std::vector<Film> got;
    const RenderStats stats = renderStreamed(big.view, stopping, big.settings(1), 1100, 1999,
                                             [&](int, const Film& band) {
                                                 got.push_back(band);
                                                 return true;
                                             },
                                             nullptr);
    CHECK(stats.stopped);
    CHECK(stats.spp == 0);
    CHECK(stats.partialSpp == 1);
    REQUIRE(got.size() >= 5);
    CHECK(got.size() < 125);
    for (int b = 0; b < 3; ++b) CHECK(sameFilm(got[b], rowsOf(whole, 16 * b, 16)));  // done before the stop
    for (size_t b = 4; b < got.size(); ++b) {
        CAPTURE(b);
        CHECK(got[b].rawCounts() == std::vector<uint32_t>(got[b].rawCounts().size(), 0));
    }
}

TEST_CASE("a stop within a pass keeps the tiles done; --resume continues each pixel to the uninterrupted film") {
    const Setup setup;
    platform::setThreadCount(1);
    Film whole(kWidth, kHeight);
    render(setup.view, *setup.integrator, setup.settings(7), whole, nullptr);

    // Passes [0, 1), [1, 3), [3, 7): the stop comes in the 4th tile of the second pass
    // (tiles of 16 pixels, 2 samples each), which is finished; the other 76 tiles are not.
    const uint64_t pass1 = uint64_t(kWidth) * kHeight;
    Film film(kWidth, kHeight);
    RenderStats stats;
    {
        const StopAtSample stopping(*setup.integrator, pass1 + 3 * 32 + 5);
        stats = render(setup.view, stopping, setup.settings(7), film, nullptr);
    }
    CHECK(stats.stopped);
    CHECK(stats.endSample == 1);
    CHECK(stats.partialEnd == 3);
    CHECK(stats.spp == 1);
    CHECK(stats.partialSpp == 3);
    CHECK(stats.paths == pass1 + 4 * 16 * 2);
    CHECK(film.sampleCount(0, 0) == 3);
    CHECK(film.sampleCount(kWidth - 1, kHeight - 1) == 1);

    // Its checkpoint says which pass was cut; read back, it is resumed exactly.
    ScratchDir dir;
    const std::string path = dir.file("cut.film");
    FilmInfo info{42, {{0, 1}}, {1, 3}};
    REQUIRE(writeFilmFile(path, film, info) == "");
    FilmInfo back;
    Film resumed = readFilmFile(path, back);
    CHECK(back.samples == info.samples);
    CHECK(back.partial == info.partial);
    CHECK(back.startsAtZero());
    CHECK(sameFilm(resumed, film));

    RenderSettings rest = setup.settings(7);
    rest.firstSample = 1;
    const RenderStats restStats = render(setup.view, *setup.integrator, rest, resumed, nullptr);
    CHECK(sameFilm(resumed, whole));
    CHECK(restStats.spp == 7);
    CHECK(restStats.partialEnd == 0);
    CHECK(restStats.paths == uint64_t(7) * kWidth * kHeight - stats.paths);

    // The same film claiming no cut pass: its counts give it away.
    REQUIRE(writeFilmFile(path, film, FilmInfo{42, {{0, 1}}, {0, 0}}) == "");
    CHECK_THROWS_WITH_AS(readFilmFile(path, back), doctest::Contains("sample counts disagree"), InputError);
}

}  // namespace
}  // namespace rt::test
