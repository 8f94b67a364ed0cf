#include "perf/bench_compare.h"

#include <algorithm>
#include <cstdio>

namespace rt::perf {

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Half the relative spread of one run's passes plus its contention.
double runNoise(const BenchFigure& f) {
    const auto [lo, hi] = std::minmax_element(f.passes.begin(), f.passes.end());
    return (*hi - *lo) / (2.0 * median(f.passes)) + std::max(1.0 - f.cpuUse, f.otherCpuShare);
}

std::string printed(const char* format, double a, double b = 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, a, b);
    return buf;
}

// "1 row", "2 rows".
std::string counted(size_t n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

std::string threadsText(int threads) { return std::to_string(threads) + (threads == 1 ? " thread" : " threads"); }

const char* judgementText(Judgement j) {
    switch (j) {
        case Judgement::Within: return "within noise";
        case Judgement::Faster: return "faster";
        case Judgement::Slower: return "**SLOWER**";
        case Judgement::NotJudged: break;
    }
    return "not judged (too few passes)";
}

// Each figure of one judgement: "ROW, N threads: RATIO (noise BAND)".
std::vector<std::string> figuresJudged(const std::vector<FigureComparison>& figures, Judgement j) {
    std::vector<std::string> out;
    for (const FigureComparison& f : figures)
        if (f.judgement == j)
            out.push_back(f.row + ", " + threadsText(f.threads) + ": " +
                          printed("%.3f (noise %.2f)", f.ratio, f.noise));
    return out;
}

std::string joined(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : "; ") + s;
    return out;
}

}  // namespace

double noiseBand(const BenchFigure& old, const BenchFigure& now) {
    return std::max(kMinNoise, runNoise(old) + runNoise(now));
}

FigureComparison compareFigure(const std::string& row, const BenchFigure& old, const BenchFigure& now) {
    FigureComparison c;
    c.row = row;
    c.threads = now.threads;
    c.old = old.value;
    c.now = now.value;
    c.ratio = now.value / old.value;
    if (old.passes.size() < kMinPasses || now.passes.size() < kMinPasses) return c;
    c.noise = noiseBand(old, now);
    c.judgement = c.ratio < 1.0 - c.noise ? Judgement::Slower
                  : c.ratio > 1.0 + c.noise ? Judgement::Faster
                                            : Judgement::Within;
    return c;
}

BaselineComparison compareWithBaseline(const BenchRecord& baseline, const BenchRecord& now) {
    BaselineComparison c;
    c.timingsCompared = baseline.cpu == now.cpu;
    if (!c.timingsCompared)
        c.notes.push_back("timings not compared: the baseline ran on '" + baseline.cpu + "', this run on '" + now.cpu +
                          "'; checksums compared");
    std::vector<std::string> onlyHere;
    for (const BenchRow& row : now.rows) {
        const auto old = std::find_if(baseline.rows.begin(), baseline.rows.end(),
                                      [&](const BenchRow& r) { return r.name == row.name; });
        if (old == baseline.rows.end()) {
            onlyHere.push_back(row.name);
            continue;
        }
        if (old->checksum != row.checksum) {
            c.changedChecksums.push_back(row.name + ": " + old->checksum + " -> " + row.checksum);
            continue;
        }
        ++c.equalChecksums;
        for (const BenchFigure& f : row.figures) {
            const auto same = std::find_if(old->figures.begin(), old->figures.end(),
                                           [&](const BenchFigure& o) { return o.threads == f.threads; });
            if (c.timingsCompared && same != old->figures.end()) c.figures.push_back(compareFigure(row.name, *same, f));
        }
    }
    std::vector<std::string> onlyThere;
    for (const BenchRow& row : baseline.rows)
        if (std::none_of(now.rows.begin(), now.rows.end(), [&](const BenchRow& r) { return r.name == row.name; }))
            onlyThere.push_back(row.name);
    if (!onlyHere.empty()) c.notes.push_back("not in the baseline, not compared: " + joined(onlyHere));
    if (!onlyThere.empty()) c.notes.push_back("in the baseline, not run here: " + joined(onlyThere));
    const auto has = [](const std::vector<int>& threads, int t) {
        return std::find(threads.begin(), threads.end(), t) != threads.end();
    };
    for (int t : now.threads)
        if (!has(baseline.threads, t)) c.notes.push_back("the baseline has no " + threadsText(t) + " figures");
    for (int t : baseline.threads)
        if (!has(now.threads, t)) c.notes.push_back("this run has no " + threadsText(t) + " figures");
    return c;
}

int BaselineComparison::exitStatus() const {
    if (!changedChecksums.empty()) return kExitChecksumChanged;
    if (equalChecksums == 0) return 2;
    for (const FigureComparison& f : figures)
        if (f.judgement == Judgement::Slower) return kExitSlower;
    return 0;
}

std::string BaselineComparison::verdict() const {
    if (!changedChecksums.empty())
        return "baseline: CHECKSUM CHANGED in " + counted(changedChecksums.size(), "row") +
               " (wrong answers, unless the image was meant to change: then record a new baseline): " +
               joined(changedChecksums);
    if (equalChecksums == 0) return "baseline: NOT COMPARED: none of its rows ran here";
    const std::vector<std::string> slower = figuresJudged(figures, Judgement::Slower);
    const std::string counts = counted(size_t(equalChecksums), "checksum") + " equal";
    if (!slower.empty())
        return "baseline: SLOWER: " + std::to_string(slower.size()) + " of " + counted(figures.size(), "figure") +
               " beyond noise: " + joined(slower);
    if (!timingsCompared) return "baseline: PASS, " + counts + "; timings not compared (another CPU)";
    const auto count = [&](Judgement j) {
        return size_t(std::count_if(figures.begin(), figures.end(), [j](const FigureComparison& f) {
            return f.judgement == j;
        }));
    };
    const size_t faster = count(Judgement::Faster), unjudged = count(Judgement::NotJudged);
    const size_t within = figures.size() - faster - unjudged;
    // The bands say how small a slowdown this pair of runs could have shown.
    double narrowest = 0.0, widest = 0.0;
    for (const FigureComparison& f : figures) {
        if (f.judgement == Judgement::NotJudged) continue;
        narrowest = narrowest == 0.0 ? f.noise : std::min(narrowest, f.noise);
        widest = std::max(widest, f.noise);
    }
    return "baseline: PASS, " + counted(within, "figure") + " within noise" +
           (widest > 0.0 ? printed(" (bands %.2f to %.2f)", narrowest, widest) : "") +
           (faster ? ", " + std::to_string(faster) + " faster" : "") +
           (unjudged ? ", " + std::to_string(unjudged) + " not judged (fewer than " + std::to_string(kMinPasses) +
                           " timed passes)"
                     : "") +
           ", " + counts;
}

std::string BaselineComparison::table() const {
    std::string out = "| row | threads | baseline | now | ratio | noise | verdict |\n"
                      "|---|---:|---:|---:|---:|---:|---|\n";
    for (const FigureComparison& f : figures)
        out += "| " + f.row + " | " + std::to_string(f.threads) + printed(" | %.4g | %.4g", f.old, f.now) +
               printed(" | %.3f | ", f.ratio) + (f.judgement == Judgement::NotJudged ? "" : printed("%.2f", f.noise)) +
               " | " + judgementText(f.judgement) + " |\n";
    for (const std::string& n : notes) out += "\n" + n;
    return out + (notes.empty() ? "" : "\n");
}

}  // namespace rt::perf
