#include "perf/bench_compare.h"

#include <algorithm>
#include <cmath>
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

// Within, slower or faster by the band; failing when slower by more than failAt too.
void judge(FigureComparison& c, double failAt) {
    c.judgement = c.ratio < 1.0 - c.noise ? Judgement::Slower
                  : c.ratio > 1.0 + c.noise ? Judgement::Faster
                                            : Judgement::Within;
    c.fails = c.ratio < 1.0 - std::max(c.noise, failAt);
}

std::string printed(const char* format, double a, double b = 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, a, b);
    return buf;
}

// "1 row", "2 rows".
std::string counted(size_t n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

std::string threadsText(int threads) { return std::to_string(threads) + (threads == 1 ? " thread" : " threads"); }

std::string judgementText(const FigureComparison& f) {
    switch (f.judgement) {
        case Judgement::Within: return "within noise";
        case Judgement::Faster: return "faster";
        case Judgement::Slower: return f.fails ? "**SLOWER**" : "slower";
        case Judgement::NotJudged: break;
    }
    return f.threads ? "not judged (too few passes)" : "not judged (too few figures)";
}

// "ROW, N threads: RATIO (noise BAND)" of each figure that passes the test.
template <class Test>
std::vector<std::string> figuresWhere(const std::vector<FigureComparison>& figures, Test test) {
    std::vector<std::string> out;
    for (const FigureComparison& f : figures)
        if (test(f))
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
    judge(c, kFigureFailure);
    return c;
}

FigureComparison compareMean(const std::vector<FigureComparison>& figures, const std::string& section) {
    std::vector<double> logRatios, bands;
    for (const FigureComparison& f : figures) {
        if (f.section != section || f.judgement == Judgement::NotJudged) continue;
        logRatios.push_back(std::log(f.ratio));
        bands.push_back(f.noise);
    }
    FigureComparison c;
    c.section = section;
    c.row = "geometric mean, " + section;
    const size_t n = logRatios.size();
    double mean = 0.0, squares = 0.0;
    for (double l : logRatios) mean += l / double(std::max<size_t>(n, 1));
    for (double l : logRatios) squares += (l - mean) * (l - mean);
    c.ratio = std::exp(mean);
    if (n < kMinFiguresForMean) return c;
    const double standardError = std::sqrt(squares / double(n - 1) / double(n));
    c.noise = median(bands) + 3.0 * standardError;
    judge(c, 0.0);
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
            if (!c.timingsCompared || same == old->figures.end()) continue;
            c.figures.push_back(compareFigure(row.name, *same, f));
            c.figures.back().section = row.section;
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
    for (const char* section : {kRaySection, kRenderSection})
        if (std::any_of(c.figures.begin(), c.figures.end(),
                        [&](const FigureComparison& f) { return f.section == section; }))
            c.means.push_back(compareMean(c.figures, section));
    return c;
}

int BaselineComparison::exitStatus() const {
    if (!changedChecksums.empty()) return kExitChecksumChanged;
    if (equalChecksums == 0) return 2;
    const auto fails = [](const FigureComparison& f) { return f.fails; };
    if (std::any_of(means.begin(), means.end(), fails) || std::any_of(figures.begin(), figures.end(), fails))
        return kExitSlower;
    return 0;
}

std::string BaselineComparison::verdict() const {
    if (!changedChecksums.empty())
        return "baseline: CHECKSUM CHANGED in " + counted(changedChecksums.size(), "row") +
               " (wrong answers, unless the image was meant to change: then record a new baseline): " +
               joined(changedChecksums);
    if (equalChecksums == 0) return "baseline: NOT COMPARED: none of its rows ran here";
    const std::string checksums = counted(size_t(equalChecksums), "checksum") + " equal";
    if (!timingsCompared) return "baseline: PASS, " + checksums + "; timings not compared (another CPU)";
    const auto is = [](Judgement j) { return [j](const FigureComparison& f) { return f.judgement == j; }; };
    const size_t unjudged = figuresWhere(figures, is(Judgement::NotJudged)).size();
    std::string meanText;  // "the geometric means: ray kernels 0.761 (noise 0.23, 20 figures), ..."
    for (const FigureComparison& m : means) {
        const size_t n = size_t(std::count_if(figures.begin(), figures.end(), [&](const FigureComparison& f) {
            return f.section == m.section && f.judgement != Judgement::NotJudged;
        }));
        meanText += (meanText.empty() ? "the geometric means: " : ", ") + m.section +
                    (m.judgement == Judgement::NotJudged
                         ? " not judged (" + counted(n, "figure") + ")"
                         : printed(" %.3f (noise %.2f, ", m.ratio, m.noise) + counted(n, "figure") + ")");
    }
    const std::vector<std::string> failing = figuresWhere(figures, [](const FigureComparison& f) { return f.fails; });
    const std::vector<std::string> slower = figuresWhere(figures, is(Judgement::Slower));
    const bool meanFails = std::any_of(means.begin(), means.end(), [](const FigureComparison& m) { return m.fails; });
    if (meanFails || !failing.empty()) {
        // The table has every figure; the line names those that fail and the slowest.
        const auto slowerRatio = [](const FigureComparison& f) { return f.judgement == Judgement::Slower ? f.ratio : 2.0; };
        const auto slowest = std::min_element(figures.begin(), figures.end(), [&](const auto& a, const auto& b) {
            return slowerRatio(a) < slowerRatio(b);
        });
        return "baseline: SLOWER: " + meanText +
               (slower.empty() ? ""
                               : "; " + std::to_string(slower.size()) + " slower beyond their noise, the slowest " +
                                     figuresWhere({*slowest}, [](const FigureComparison&) { return true; })[0]) +
               (failing.empty() ? "" : "; under half the baseline's: " + joined(failing));
    }
    double narrowest = 0.0, widest = 0.0;  // how small a change this pair of runs could show
    for (const FigureComparison& f : figures) {
        if (f.judgement == Judgement::NotJudged) continue;
        narrowest = narrowest == 0.0 ? f.noise : std::min(narrowest, f.noise);
        widest = std::max(widest, f.noise);
    }
    const size_t faster = figuresWhere(figures, is(Judgement::Faster)).size();
    const size_t within = figures.size() - faster - unjudged - slower.size();
    return "baseline: PASS, " + meanText + "; " + std::to_string(within) + " within their noise" +
           (widest > 0.0 ? printed(" (bands %.2f to %.2f)", narrowest, widest) : "") +
           (slower.empty() ? "" : ", " + std::to_string(slower.size()) + " slower") +
           (faster ? ", " + std::to_string(faster) + " faster" : "") +
           (unjudged ? ", " + std::to_string(unjudged) + " not judged (fewer than " + std::to_string(kMinPasses) +
                           " timed passes)"
                     : "") +
           "; " + checksums;
}

std::string BaselineComparison::table() const {
    std::string out = "| row | threads | baseline | now | ratio | noise | verdict |\n"
                      "|---|---:|---:|---:|---:|---:|---|\n";
    for (const FigureComparison& f : figures)
        out += "| " + f.row + " | " + std::to_string(f.threads) + printed(" | %.4g | %.4g", f.old, f.now) +
               printed(" | %.3f | ", f.ratio) + (f.judgement == Judgement::NotJudged ? "" : printed("%.2f", f.noise)) +
               " | " + judgementText(f) + " |\n";
    for (const FigureComparison& m : means)
        out += "| " + m.row + " | | | " + printed("| %.3f | ", m.ratio) +
               (m.judgement == Judgement::NotJudged ? "" : printed("%.2f", m.noise)) + " | " + judgementText(m) +
               " |\n";
    for (const std::string& n : notes) out += "\n" + n;
    return out + (notes.empty() ? "" : "\n");
}

}  // namespace rt::perf
