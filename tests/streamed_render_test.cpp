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

// 37 x 29 pixels in tiles of 4: 10 x 8 tiles, the last row and column cut short, and
// with one thread more bands than one group of a streamed render holds (64 tiles).
constexpr int kWidth = 37, kHeight = 29, kTile = 4;

struct Setup {
    Scene scene;
    std::unique_ptr<Accel> accel;
    LightSet lights;
    SceneView view;
    std::unique_ptr<Integrator> integrator;

    Setup()
        : scene(sized(builtinScene("cornell", kWidth))), accel(buildAccel(scene)), lights(scene),
          view{scene, *accel, lights}, integrator(makeIntegrator("pt-mis", view, {})) {}

    static Scene sized(Scene s) {
        s.camera.height = kHeight;
        return s;
    }
    RenderSettings settings(int spp) const {
        RenderSettings s;
        s.spp = spp;
        s.tileSize = kTile;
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

private:
    void tick() const {
        if (++calls_ == n_) std::raise(SIGTERM);
    }
    const Integrator& inner_;
    uint64_t n_;
    mutable uint64_t calls_ = 0;
};

TEST_CASE("streamed render: every band, in order, holds the rows of the whole film") {
    const Setup setup;
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        platform::setThreadCount(threads);
        for (int spp : {1, 21}) {  // 21: more than one piece of samples per tile
            CAPTURE(spp);
            Film whole(kWidth, kHeight);
            render(setup.view, *setup.integrator, setup.settings(spp), whole, nullptr);
            int nextRow = 0;
            bool same = true;
            perf::FilmChecksum checksum(kWidth, kHeight);
            const RenderStats stats = renderStreamed(
                setup.view, *setup.integrator, setup.settings(spp), kWidth, kHeight,
                [&](int firstRow, const Film& band) {
                    same = same && firstRow == nextRow && band.width() == kWidth &&
                           band.height() == std::min(kTile, kHeight - firstRow) &&
                           sameFilm(band, rowsOf(whole, firstRow, band.height()));
                    nextRow += band.height();
                    checksum.addRows(band);
                    return true;
                },
                nullptr);
            CHECK(same);
            CHECK(nextRow == kHeight);
            CHECK(checksum.value() == perf::filmChecksum(whole));
            CHECK(stats.spp == spp);
            CHECK(stats.paths == uint64_t(spp) * kWidth * kHeight);
            CHECK(stats.streamed);
            CHECK_FALSE(stats.stopped);
        }
    }
}

TEST_CASE("streamed render: a failing sink stops it; so does a stop signal, within the group of bands") {
    const Setup setup;
    platform::setThreadCount(1);
    int bands = 0;
    renderStreamed(setup.view, *setup.integrator, setup.settings(2), kWidth, kHeight,
                   [&](int, const Film&) { return ++bands < 2; }, nullptr);
    CHECK(bands == 2);

    Film whole(kWidth, kHeight);
    render(setup.view, *setup.integrator, setup.settings(2), whole, nullptr);
    // The stop comes in the second band: the first is 9 tiles of 16 pixels and one of
    // 4 (the last column is 1 pixel wide), at 2 samples each.
    const StopAtSample stopping(*setup.integrator, (9 * 16 + 4) * 2 + 5);
    std::vector<Film> got;
    const RenderStats stats = renderStreamed(setup.view, stopping, setup.settings(2), kWidth, kHeight,
                                             [&](int, const Film& band) {
                                                 got.push_back(band);
                                                 return true;
                                             },
                                             nullptr);
    CHECK(stats.stopped);
    CHECK(stats.spp == 0);
    REQUIRE(got.size() >= 2);
    CHECK(got.size() < 8);  // the bands after the group under way are not rendered
    CHECK(sameFilm(got[0], rowsOf(whole, 0, kTile)));  // the first band, done before the stop
    for (size_t b = 2; b < got.size(); ++b) {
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
