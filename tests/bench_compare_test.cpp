// render --bench --baseline's judgement (perf/bench_compare.h) on synthetic pass lists,
// no timing: equal runs pass, a slowdown beyond the passes' spread is flagged and one
// within it is not, faster passes, a changed checksum fails; and the reader of the bench
// JSON (perf/bench_record.h) refuses what is not one.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "perf/bench_compare.h"
#include "scene/input_error.h"

namespace rt {
namespace {

using perf::BenchFigure;
using perf::Judgement;

// A figure of value whose 5 passes spread by +-spread around it.
BenchFigure figure(double value, double spread, int threads = 1) {
    BenchFigure f;
    f.threads = threads;
    f.value = value;
    f.passes = {value * (1 - spread), value, value * (1 + spread), value * (1 - spread / 2), value};
    return f;
}

perf::BenchRecord record(const std::vector<perf::BenchRow>& rows) {
    perf::BenchRecord r;
    r.cpu = "AMD EPYC";
    r.scale = 1;
    r.threads = {1, 2};
    r.rows = rows;
    return r;
}

perf::BenchRow row(const std::string& name, const std::string& checksum, double value, double spread,
                   const char* section = perf::kRaySection) {
    return {section, name, checksum, {figure(value, spread, 1), figure(2 * value, spread, 2)}};
}

TEST_CASE("bench baseline: the noise band is both runs' pass spreads, at least kMinNoise") {
    // Passes of +-5% and +-10%: half-ranges 0.05 and 0.10.
    CHECK(perf::noiseBand(figure(10, 0.05), figure(10, 0.10)) == doctest::Approx(0.15));
    CHECK(perf::noiseBand(figure(10, 0.0), figure(10, 0.01)) == perf::kMinNoise);
    // A render whose threads ran 80% of the time, whatever its passes say: 0.2 more; other
    // programs' share of the processors the same way, the larger of the two per run.
    BenchFigure busy = figure(10, 0.05), idle = figure(10, 0.05);
    busy.cpuUse = 0.8;
    CHECK(perf::noiseBand(idle, busy) == doctest::Approx(0.3));
    busy.otherCpuShare = 0.3;
    CHECK(perf::noiseBand(idle, busy) == doctest::Approx(0.4));
    idle.otherCpuShare = 0.1;
    CHECK(perf::noiseBand(idle, busy) == doctest::Approx(0.5));
}

TEST_CASE("bench baseline: one figure: equal; 20% slower with small noise, with wide noise; halved; faster") {
    const perf::FigureComparison equal = perf::compareFigure("r", figure(10, 0.02), figure(10, 0.02));
    CHECK(equal.judgement == Judgement::Within);
    CHECK(equal.ratio == 1.0);
    CHECK_FALSE(equal.fails);

    // Beyond its band, but one figure alone fails the verdict only beyond kFigureFailure.
    const perf::FigureComparison slower = perf::compareFigure("r", figure(10, 0.02), figure(8, 0.02));
    CHECK(slower.judgement == Judgement::Slower);
    CHECK(slower.ratio == doctest::Approx(0.8));
    CHECK(slower.noise == perf::kMinNoise);
    CHECK_FALSE(slower.fails);
    CHECK(perf::compareFigure("r", figure(10, 0.02), figure(4, 0.02)).fails);

    // Passes of +-12% on both sides: a band of 0.24, wider than the 20%.
    const perf::FigureComparison noisy = perf::compareFigure("r", figure(10, 0.12), figure(8, 0.12));
    CHECK(noisy.judgement == Judgement::Within);
    CHECK(noisy.noise == doctest::Approx(0.24));
    // Passes of +-30%: even a figure at 40% is within them.
    CHECK_FALSE(perf::compareFigure("r", figure(10, 0.3), figure(4, 0.3)).fails);

    CHECK(perf::compareFigure("r", figure(10, 0.02), figure(13, 0.02)).judgement == Judgement::Faster);
    CHECK(perf::compareFigure("r", figure(10, 0.02), figure(10.5, 0.02)).judgement == Judgement::Within);

    BenchFigure short2 = figure(8, 0.0);
    short2.passes.resize(perf::kMinPasses - 1);
    CHECK(perf::compareFigure("r", figure(10, 0.0), short2).judgement == Judgement::NotJudged);
}

// The mean of the comparisons of figures of value 10 (passes +-spread) against ratio * 10,
// one per ratio, in one section.
perf::FigureComparison meanAt(const std::vector<double>& ratios, double spread) {
    std::vector<perf::FigureComparison> figures;
    for (double r : ratios) {
        figures.push_back(perf::compareFigure("r", figure(10, spread), figure(10 * r, spread)));
        figures.back().section = "s";
    }
    figures.push_back(perf::compareFigure("r", figure(10, spread), figure(1, spread)));  // another section's
    figures.back().section = "t";
    return perf::compareMean(figures, "s");
}

TEST_CASE("bench baseline: the geometric mean: its band is the median band and how much the figures disagree") {
    const perf::FigureComparison alike = meanAt({0.8, 0.8, 0.8, 0.8, 0.8, 0.8}, 0.02);
    CHECK(alike.ratio == doctest::Approx(0.8));
    CHECK(alike.noise == doctest::Approx(perf::kMinNoise));
    CHECK(alike.judgement == Judgement::Slower);
    CHECK(alike.fails);
    // The same mean from figures that disagree by +-40%: three standard errors of 0.19.
    const perf::FigureComparison scattered = meanAt({0.5, 1.2, 0.6, 1.1, 0.7, 1.0}, 0.02);
    CHECK(scattered.ratio == doctest::Approx(0.815).epsilon(0.01));
    CHECK(scattered.noise > 0.25);
    CHECK(scattered.judgement == Judgement::Within);
    // Alike, but each with passes of +-12%.
    CHECK(meanAt({0.8, 0.8, 0.8, 0.8, 0.8, 0.8}, 0.12).judgement == Judgement::Within);
    CHECK(meanAt({1.3, 1.3, 1.3, 1.3, 1.3, 1.3}, 0.02).judgement == Judgement::Faster);
    const perf::FigureComparison few = meanAt({0.5, 0.5, 0.5, 0.5}, 0.02);
    CHECK(few.judgement == Judgement::NotJudged);
    CHECK_FALSE(few.fails);
}

TEST_CASE("bench baseline: the verdict and exit status of whole runs") {
    const perf::BenchRecord base =
        record({row("a", "11", 10, 0.02), row("b", "22", 5, 0.02), row("c", "33", 2, 0.02)});
    const auto run = [](double a, double b, double c, double spread) {
        return record({row("a", "11", 10 * a, spread), row("b", "22", 5 * b, spread), row("c", "33", 2 * c, spread)});
    };

    const perf::BaselineComparison same = perf::compareWithBaseline(base, base);
    CHECK(same.exitStatus() == 0);
    CHECK(same.verdict() == "baseline: PASS, the geometric means: ray kernels 1.000 (noise 0.10, 6 figures); 6 "
                            "within their noise (bands 0.10 to 0.10); 3 checksums equal");
    CHECK(same.figures.size() == 6);

    // A build 20% slower in everything: the mean, with nothing to widen its band.
    const perf::BaselineComparison slower = perf::compareWithBaseline(base, run(0.8, 0.8, 0.8, 0.02));
    CHECK(slower.exitStatus() == perf::kExitSlower);
    CHECK(slower.verdict() == "baseline: SLOWER: the geometric means: ray kernels 0.800 (noise 0.10, 6 figures); 6 "
                              "slower beyond their noise, the slowest a, 1 thread: 0.800 (noise 0.10)");

    // 20% slower, but passes of +-12% on both sides: nothing to tell.
    const perf::BaselineComparison noisy = perf::compareWithBaseline(run(1, 1, 1, 0.12), run(0.8, 0.8, 0.8, 0.12));
    CHECK(noisy.exitStatus() == 0);
    CHECK(noisy.verdict() == "baseline: PASS, the geometric means: ray kernels 0.800 (noise 0.24, 6 figures); 6 "
                             "within their noise (bands 0.24 to 0.24); 3 checksums equal");

    // One row 20% slower: shown, but within what the figures disagree by; one row at 30%
    // of the baseline: fails alone.
    const perf::BaselineComparison oneRow = perf::compareWithBaseline(base, run(1, 0.8, 1, 0.02));
    CHECK(oneRow.exitStatus() == 0);
    CHECK(oneRow.verdict().find("; 4 within their noise (bands 0.10 to 0.10), 2 slower; 3 checksums equal") !=
          std::string::npos);
    const perf::BaselineComparison halved = perf::compareWithBaseline(base, run(1, 0.3, 1, 0.02));
    CHECK(halved.exitStatus() == perf::kExitSlower);
    CHECK(halved.verdict() == "baseline: SLOWER: the geometric means: ray kernels 0.669 (noise 0.86, 6 figures); 2 "
                              "slower beyond their noise, the slowest b, 1 thread: 0.300 (noise 0.10); under half the "
                              "baseline's: b, 1 thread: 0.300 (noise 0.10); b, 2 threads: 0.300 (noise 0.10)");

    const perf::BaselineComparison faster = perf::compareWithBaseline(base, run(1.3, 1, 1, 0.02));
    CHECK(faster.exitStatus() == 0);
    CHECK(faster.verdict().find("; 4 within their noise (bands 0.10 to 0.10), 2 faster; 3 checksums equal") !=
          std::string::npos);

    // The ray kernels scattered by +-40%, the renderer 20% slower in every figure: the
    // renderer's mean fails alone, as the mean of all twelve would not.
    const auto sections = [](double a, double b, double c, double render) {
        return record({row("a", "11", 10 * a, 0.02), row("b", "22", 5 * b, 0.02), row("c", "33", 2 * c, 0.02),
                       row("d", "44", render, 0.02, perf::kRenderSection),
                       row("e", "55", render, 0.02, perf::kRenderSection),
                       row("f", "66", render, 0.02, perf::kRenderSection)});
    };
    const perf::BaselineComparison renderer =
        perf::compareWithBaseline(sections(1, 1, 1, 1), sections(0.6, 1.4, 1, 0.8));
    CHECK(renderer.exitStatus() == perf::kExitSlower);
    REQUIRE(renderer.means.size() == 2);
    CHECK(renderer.means[0].judgement == Judgement::Within);
    CHECK(renderer.means[1].row == "geometric mean, renderer");
    CHECK(renderer.means[1].fails);
    CHECK(renderer.verdict().rfind("baseline: SLOWER: the geometric means: ray kernels 0.944 (noise ", 0) == 0);
    CHECK(renderer.verdict().find(", 6 figures), renderer 0.800 (noise 0.10, 6 figures); ") != std::string::npos);

    // A changed checksum fails however fast the row is, and names the row; its timings
    // are not judged (it no longer does the same work).
    perf::BenchRecord changed = run(1, 10, 1, 0.02);
    changed.rows[1].checksum = "23";
    const perf::BaselineComparison wrong = perf::compareWithBaseline(base, changed);
    CHECK(wrong.exitStatus() == perf::kExitChecksumChanged);
    CHECK(wrong.verdict().rfind("baseline: CHECKSUM CHANGED in 1 row (", 0) == 0);
    CHECK(wrong.verdict().find("): b: 22 -> 23") != std::string::npos);
    CHECK(wrong.figures.size() == 4);
}

TEST_CASE("bench baseline: another CPU, other thread counts, other rows") {
    const perf::BenchRecord base = record({row("a", "11", 10, 0.02), row("b", "22", 5, 0.02)});
    perf::BenchRecord elsewhere = record({row("a", "11", 5, 0.02), row("b", "22", 2, 0.02)});
    elsewhere.cpu = "ARM Cortex-A76";
    const perf::BaselineComparison cpu = perf::compareWithBaseline(base, elsewhere);
    CHECK(cpu.exitStatus() == 0);
    CHECK(cpu.figures.empty());
    CHECK(cpu.verdict() == "baseline: PASS, 2 checksums equal; timings not compared (another CPU)");
    elsewhere.rows[1].checksum = "99";
    CHECK(perf::compareWithBaseline(base, elsewhere).exitStatus() == perf::kExitChecksumChanged);

    // This run on 1 and 4 threads, with a row the baseline lacks: the 1-thread figures of
    // the rows both have are compared, and the rest is named.
    perf::BenchRecord wider = record({row("a", "11", 10, 0.02), row("c", "33", 5, 0.02)});
    wider.threads = {1, 4};
    wider.rows[0].figures[1].threads = 4;
    const perf::BaselineComparison threads = perf::compareWithBaseline(base, wider);
    CHECK(threads.exitStatus() == 0);
    REQUIRE(threads.figures.size() == 1);
    CHECK(threads.figures[0].threads == 1);
    REQUIRE(threads.notes.size() == 4);
    CHECK(threads.notes[0] == "not in the baseline, not compared: c");
    CHECK(threads.notes[1] == "in the baseline, not run here: b");
    CHECK(threads.notes[2] == "the baseline has no 4 threads figures");
    CHECK(threads.notes[3] == "this run has no 2 threads figures");

    const perf::BaselineComparison none = perf::compareWithBaseline(base, record({row("c", "33", 5, 0.02)}));
    CHECK(none.exitStatus() == 2);
    CHECK(none.verdict() == "baseline: NOT COMPARED: none of its rows ran here");
}

// A bench JSON of one ray row and one render row, as render --bench writes it, with its
// first `from` replaced by `to`.
std::string benchJson(const std::string& from = "", const std::string& to = "") {
    std::string text =
        "{\n  \"benchmark\": \"render --bench\",\n  \"utc\": \"20261219T000000Z\",\n  \"scale\": 0.001,\n"
        "  \"cpu\": \"AMD EPYC\",\n  \"simd\": \"avx512\",\n  \"simd_lanes\": 16,\n  \"hardware_threads\": 2,\n"
        "  \"thread_backend\": \"openmp\",\n  \"compiler\": \"g++ 12.2.0\",\n  \"threads\": [1, 2],\n"
        "  \"rays\": [\n    {\"scene\": \"cornell\", \"triangles\": 32, \"layout\": \"float\", \"camera_size\": 16, "
        "\"kind\": \"camera, single\", \"rays\": 256, \"mrays_per_second\": [11.0, 22.0], "
        "\"pass_mrays_per_second\": [[10.5, 11.0, 10.8], [21.0, 22.0, 21.5]], \"scaling\": 2.0, "
        "\"load\": [1.0, 2.0], \"checksum\": \"8b0b24a135b81efa\", \"mismatches\": 0}\n  ],\n"
        "  \"renders\": [\n    {\"scene\": \"cornell\", \"integrator\": \"pt-mis\", \"sampler\": \"sobol\", \"seed\": 1, "
        "\"width\": 256, \"height\": 256, \"spp\": 1, \"mpaths_per_second\": [0.6, 1.1], "
        "\"pass_mpaths_per_second\": [[0.6], [1.1]], \"mrays_per_second\": [3.0, 5.5], \"scaling\": 1.8, "
        "\"cpu_use\": [1.02, 0.9], \"checksum\": \"5fc27769d687804c\", \"checksums_agree\": true}\n  ],\n"
        "  \"summary\": {\"mpaths_per_second\": [0.6, 1.1], \"path_scaling\": 1.8, \"mrays_per_second\": [11.0, 22.0], "
        "\"ray_scaling\": 2.0, \"peak_memory_bytes\": 45000000, \"seconds\": 1.5, \"other_cpu_share\": 0.25, "
        "\"checksums_agree\": true}\n}\n";
    if (!from.empty()) text.replace(text.find(from), from.size(), to);
    return text;
}

std::string refusal(const std::string& text) {
    try {
        perf::parseBenchRecord(text, "old.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST_CASE("bench baseline: the bench JSON reads back to its rows; a file of another shape is refused") {
    const perf::BenchRecord r = perf::parseBenchRecord(benchJson(), "old.json");
    CHECK(r.scale == 0.001);
    CHECK(r.cpu == "AMD EPYC");
    CHECK(r.threads == std::vector<int>{1, 2});
    CHECK(r.otherCpuShare == 0.25);
    REQUIRE(r.rows.size() == 2);
    CHECK(r.rows[0].name == "cornell rays: camera, single (float, 16x16)");
    CHECK(r.rows[0].checksum == "8b0b24a135b81efa");
    REQUIRE(r.rows[0].figures.size() == 2);
    CHECK(r.rows[0].figures[1].threads == 2);
    CHECK(r.rows[0].figures[1].value == 22.0);
    CHECK(r.rows[0].figures[1].passes == std::vector<double>{21.0, 22.0, 21.5});
    CHECK(r.rows[0].figures[1].cpuUse == 1.0);
    CHECK(r.rows[0].figures[1].otherCpuShare == 0.25);
    CHECK(r.rows[1].name == "cornell pt-mis sobol (256x256, 1 spp, seed 1)");
    CHECK(r.rows[1].figures[0].cpuUse == 1.0);  // at most 1: the clock's granularity
    CHECK(r.rows[1].figures[1].cpuUse == 0.9);

    const std::string old = " (not a render --bench result of this version)";
    CHECK(refusal("[1, 2]") == "old.json:1: the file is not a JSON object" + old);
    CHECK(refusal(benchJson("render --bench\"", "render --stats\"")) ==
          "old.json:2: \"benchmark\" is \"render --stats\", not \"render --bench\"" + old);
    CHECK(refusal(benchJson("\"pass_mrays_per_second\"", "\"passes\"")) ==
          "old.json:13: rays[0] has no \"pass_mrays_per_second\"" + old);
    CHECK(refusal(benchJson("\"scale\": 0.001", "\"scale\": \"0.001\"")) ==
          "old.json:4: \"scale\" is not a number" + old);
    CHECK(refusal(benchJson("[11.0, 22.0]", "[11.0]")) ==
          "old.json:13: rays[0] mrays_per_second is not a list of 2 numbers" + old);
    CHECK(refusal(benchJson("[[0.6], [1.1]]", "[[0.6]]")) ==
          "old.json:16: renders[0] pass_mpaths_per_second has not one list per thread count" + old);
    CHECK(refusal(benchJson("[[0.6], [1.1]]", "[[0.6], []]")) ==
          "old.json:16: renders[0] pass_mpaths_per_second is not a list of some numbers" + old);
    CHECK(refusal(benchJson("[10.5, 11.0, 10.8]", "[10.5, 0, 10.8]")) ==
          "old.json:13: rays[0] pass_mrays_per_second holds something not a number above 0" + old);
    CHECK(refusal(benchJson("\"spp\": 1", "\"spp\": 1.5")) ==
          "old.json:16: renders[0] \"spp\" is not an integer" + old);
    CHECK(refusal(benchJson("\"other_cpu_share\": 0.25", "\"other_cpu_share\": 2")) ==
          "old.json:18: \"summary\" \"other_cpu_share\" is not in [0, 1]" + old);
    CHECK(refusal(benchJson("\"threads\": [1, 2]", "\"threads\": []")) ==
          "old.json:11: \"threads\" is empty" + old);
    CHECK(refusal(benchJson("}\n}\n", "}\n}\n,")) == "old.json:20: unexpected text after the JSON value");
}

}  // namespace
}  // namespace rt
