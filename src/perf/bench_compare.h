// render --bench --baseline OLD.json: this run's figures against an earlier run's, row
// by row and thread count by thread count, each ratio judged against a noise band made
// from both runs' timed passes; each table as a whole by the geometric mean of its ratios;
// one verdict line with an exit status for CI.
#pragma once
#include <string>
#include <vector>

#include "perf/bench_record.h"

namespace rt::perf {

// Exit statuses of render --bench --baseline beside 0 (pass), 1 (this run's own
// checksums disagree) and 2 (bad input, a baseline that cannot be compared included).
constexpr int kExitSlower = 3;           // slower beyond the noise (compareWithBaseline)
constexpr int kExitChecksumChanged = 4;  // a row's checksum differs from the baseline's

// No band is narrower than this, however tight the passes: below it lies what moves
// between runs of one build on one quiet machine and no pass shows (bench/README.md).
constexpr double kMinNoise = 0.10;
// A figure with fewer timed passes on either side gives no spread to judge it by.
constexpr size_t kMinPasses = 3;
// One figure alone fails the verdict only when it lost more than this share (and more
// than its band): single figures of one build move by up to 45% between quiet runs on
// the development machine, while the mean of them all moves by about 10%.
constexpr double kFigureFailure = 0.5;
// The geometric mean is judged from this many judged figures on.
constexpr size_t kMinFiguresForMean = 5;

// The relative change that old and now may show by noise alone: for each run half the
// spread of its passes ((max - min) / 2 / median) plus its contention, the larger of
// 1 - cpuUse and otherCpuShare (what the passes cannot show: another program sharing the
// cores or their caches slows every pass alike), summed over both runs; at least
// kMinNoise. A machine busy with other work thus judges nothing: it cannot.
double noiseBand(const BenchFigure& old, const BenchFigure& now);

enum class Judgement { Within, Faster, Slower, NotJudged };

struct FigureComparison {
    std::string section; // the row's (BenchRow::section)
    std::string row;     // the row's name; "geometric mean, SECTION" for a mean
    int threads = 0;     // 0 for a mean
    double old = 0.0, now = 0.0;
    double ratio = 0.0;  // now / old: below 1 is slower
    double noise = 0.0;  // the band; 0 when not judged
    Judgement judgement = Judgement::NotJudged;
    bool fails = false;  // slower beyond the noise by enough to fail the verdict
};

// Slower when ratio < 1 - noise, faster when ratio > 1 + noise; not judged with fewer
// than kMinPasses passes on a side. It fails below 1 - max(noise, kFigureFailure).
FigureComparison compareFigure(const std::string& row, const BenchFigure& old, const BenchFigure& now);

// The geometric mean of the ratios of the judged figures of one section. Its band: the
// median of their bands (what their passes show) plus three standard errors of the mean
// of their log ratios (how much they disagree); judged, and failing when slower, from
// kMinFiguresForMean figures on. A section apart: a build may slow the ray kernels
// unevenly and the renderer evenly, and each then shows it more clearly alone.
FigureComparison compareMean(const std::vector<FigureComparison>& figures, const std::string& section);

struct BaselineComparison {
    std::vector<FigureComparison> figures;       // of the rows whose checksums are equal
    std::vector<FigureComparison> means;         // compareMean of each section that has figures
    std::vector<std::string> changedChecksums;   // "ROW: OLD -> NEW"
    int equalChecksums = 0;
    bool timingsCompared = true;                 // false: the baseline ran on another CPU
    std::vector<std::string> notes;              // what only one side has, and why timings are not compared

    int exitStatus() const;       // 0, kExitSlower, kExitChecksumChanged, or 2 when no row is in both
    std::string verdict() const;  // one line: "baseline: PASS, ...", "baseline: SLOWER: ...", ...
    std::string table() const;    // the figures and the means as a Markdown table
};

// Rows are matched by name, figures by thread count. A changed checksum is a wrong
// answer (or an intended change of the image), so that row's timings are not judged.
BaselineComparison compareWithBaseline(const BenchRecord& baseline, const BenchRecord& now);

}  // namespace rt::perf
