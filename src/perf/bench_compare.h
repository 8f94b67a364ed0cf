// render --bench --baseline OLD.json: this run's figures against an earlier run's, row
// by row and thread count by thread count, each ratio judged against a noise band made
// from both runs' timed passes, and one verdict line with an exit status for CI.
#pragma once
#include <string>
#include <vector>

#include "perf/bench_record.h"

namespace rt::perf {

// Exit statuses of render --bench --baseline beside 0 (pass), 1 (this run's own
// checksums disagree) and 2 (bad input, a baseline that cannot be compared included).
constexpr int kExitSlower = 3;           // a figure slower beyond its noise band
constexpr int kExitChecksumChanged = 4;  // a row's checksum differs from the baseline's

// Runs of one build on one quiet machine differ by less than this (bench/README.md),
// so no smaller change is called slower or faster however tight the passes are.
constexpr double kMinNoise = 0.10;
// A figure with fewer timed passes on either side gives no spread to judge it by.
constexpr size_t kMinPasses = 3;

// The relative change that old and now may show by noise alone: for each run half the
// spread of its passes ((max - min) / 2 / median) plus its contention, the larger of
// 1 - cpuUse and otherCpuShare (what the passes cannot show: another program sharing the
// cores or their caches slows every pass alike), summed over both runs; at least
// kMinNoise. A machine busy with other work thus judges nothing: it cannot.
double noiseBand(const BenchFigure& old, const BenchFigure& now);

enum class Judgement { Within, Faster, Slower, NotJudged };

struct FigureComparison {
    std::string row;
    int threads = 0;
    double old = 0.0, now = 0.0;
    double ratio = 0.0;  // now / old: below 1 is slower
    double noise = 0.0;  // noiseBand; 0 when not judged
    Judgement judgement = Judgement::NotJudged;
};

// Slower when ratio < 1 - noise, faster when ratio > 1 + noise; not judged with fewer
// than kMinPasses passes on a side.
FigureComparison compareFigure(const std::string& row, const BenchFigure& old, const BenchFigure& now);

struct BaselineComparison {
    std::vector<FigureComparison> figures;       // of the rows whose checksums are equal
    std::vector<std::string> changedChecksums;   // "ROW: OLD -> NEW"
    int equalChecksums = 0;
    bool timingsCompared = true;                 // false: the baseline ran on another CPU
    std::vector<std::string> notes;              // what only one side has, and why timings are not compared

    int exitStatus() const;       // 0, kExitSlower, kExitChecksumChanged, or 2 when no row is in both
    std::string verdict() const;  // one line: "baseline: PASS, ...", "baseline: SLOWER: ...", ...
    std::string table() const;    // the figures as a Markdown table
};

// Rows are matched by name, figures by thread count. A changed checksum is a wrong
// answer (or an intended change of the image), so that row's timings are not judged.
BaselineComparison compareWithBaseline(const BenchRecord& baseline, const BenchRecord& now);

}  // namespace rt::perf
