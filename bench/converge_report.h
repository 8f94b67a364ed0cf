// The convergence report's outputs from measured error curves: a CSV of every
// checkpoint, a Markdown table per scene (time to a stated relMSE, efficiency, fitted
// slope, a bias flag) and a gnuplot script for a log-log plot of each scene.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "bench/converge_metrics.h"
#include "core/sampler.h"
#include "integrator/integrator.h"

namespace rt::bench {

struct Checkpoint {
    int spp = 0;
    double seconds = 0.0;  // the method's setup plus its rendering so far
    ImageErrors errors;
};

struct Curve {
    std::string method;
    SamplerKind sampler = SamplerKind::Independent;
    std::vector<Checkpoint> points;  // spp 1, 2, 4, ...
    double setupSeconds = 0.0;       // before the first sample (a radiosity solve), in every point's seconds
    int threads = 0;                 // the threads it rendered on
    bool peer = false;               // rendered by another renderer (bench/converge_peer.h): method names it
};

struct SceneResult {
    std::string scene;
    int width = 0, height = 0;
    std::string reference;  // how the reference was made
    int referenceSpp = 0;   // 0: exact
    double referenceMean = 0.0;  // over pixels and channels
    std::vector<Curve> curves;
};

// The sampler column: a peer samples its own way.
inline const char* samplerLabel(const Curve& c) { return c.peer ? "its own" : samplerName(c.sampler); }

// The method, with its thread count where the scene's curves ran on several.
inline std::string curveLabel(const SceneResult& r, const Curve& c) {
    for (const Curve& other : r.curves)
        if (other.threads != c.threads)
            return c.method + " (" + std::to_string(c.threads) + (c.threads == 1 ? " thread)" : " threads)");
    return c.method;
}

// The slope is fitted over the last kFitPoints checkpoints from kFitFromSpp on,
// against the rendering seconds (setup left out): the first few are dominated by
// fixed costs (thread start, the first pass), a setup would squeeze the time axis, and
// a bias shows only at the end, once the noise has fallen below it.
constexpr int kFitFromSpp = 4;
constexpr size_t kFitPoints = 4;
// A relMSE slope above this means the error stops falling: a biased method.
constexpr double kBiasedSlope = -0.5;
// A rendered reference should have this many times the samples of any checkpoint: its
// variance is subtracted, but relMSE's weights 1 / (r^2 + eps) stay as noisy as r.
constexpr int kReferenceSppFactor = 8;

struct CurveSummary {
    double slope = 0.0, efficiency = 0.0;
    double timeToTarget = 0.0;  // NaN: not reached, and biased (no extrapolation)
    bool extrapolated = false;  // the target lies beyond the budget: timeToTarget from the slope
    bool biased = false;
};

inline CurveSummary summarize(const Curve& c, double targetRelMse) {
    std::vector<double> seconds, relMse, fitSeconds, fitRelMse;
    for (const Checkpoint& p : c.points) {
        seconds.push_back(p.seconds);
        relMse.push_back(p.errors.relMse);
        if (p.spp >= kFitFromSpp) {
            fitSeconds.push_back(p.seconds - c.setupSeconds);
            fitRelMse.push_back(p.errors.relMse);
        }
    }
    const size_t skip = fitSeconds.size() > kFitPoints ? fitSeconds.size() - kFitPoints : 0;
    fitSeconds.erase(fitSeconds.begin(), fitSeconds.begin() + skip);
    fitRelMse.erase(fitRelMse.begin(), fitRelMse.begin() + skip);
    const Checkpoint& last = c.points.back();
    CurveSummary s;
    s.slope = logLogSlope(fitSeconds, fitRelMse);
    s.biased = s.slope > kBiasedSlope;
    s.efficiency = efficiency(last.errors.relMse, last.seconds);
    s.timeToTarget = timeToReach(seconds, relMse, targetRelMse);
    if (std::isnan(s.timeToTarget) && s.slope <= kBiasedSlope && last.errors.relMse > 0.0) {
        // relMSE = relMSE_last (t / t_last)^slope in rendering seconds t, solved for
        // relMSE = target; the setup comes once on top.
        s.timeToTarget = c.setupSeconds + (last.seconds - c.setupSeconds) *
                                              std::pow(targetRelMse / last.errors.relMse, 1.0 / s.slope);
        s.extrapolated = true;
    }
    return s;
}

// The stated target when none is given: the 1-2-5 step at or above the median final
// relMSE of the runs not flagged biased, so at least half of them reach it within the
// budget (the others are extrapolated).
inline double automaticTarget(const std::vector<Curve>& curves) {
    std::vector<double> finals;
    for (const Curve& c : curves)
        if (!summarize(c, 1.0).biased && c.points.back().errors.relMse > 0.0) finals.push_back(c.points.back().errors.relMse);
    if (finals.empty()) return 0.01;
    std::sort(finals.begin(), finals.end());
    const double median = finals[(finals.size() - 1) / 2];
    const double decade = std::pow(10.0, std::floor(std::log10(median)));
    for (double step : {1.0, 2.0, 5.0})
        if (step * decade >= median) return step * decade;
    return 10.0 * decade;
}

// relMSE at spp, or NaN if the curve has no such checkpoint.
inline double relMseAt(const Curve& c, int spp) {
    for (const Checkpoint& p : c.points)
        if (p.spp == spp) return p.errors.relMse;
    return std::numeric_limits<double>::quiet_NaN();
}

inline std::string csvHeader() { return "scene,method,sampler,spp,seconds,rmse,relmse,mae,bias,threads\n"; }

inline std::string csvRows(const SceneResult& r) {
    std::string out;
    char line[256];
    for (const Curve& c : r.curves)
        for (const Checkpoint& p : c.points) {
            std::snprintf(line, sizeof line, "%s,%s,%s,%d,%.6f,%.6g,%.6g,%.6g,%.6g,%d\n", r.scene.c_str(),
                          c.method.c_str(), samplerLabel(c), p.spp, p.seconds, p.errors.rmse, p.errors.relMse,
                          p.errors.mae, p.errors.bias, c.threads);
            out += line;
        }
    return out;
}

inline std::string fixedOr(double v, const char* format, const char* otherwise) {
    if (!std::isfinite(v)) return otherwise;
    char text[64];
    std::snprintf(text, sizeof text, format, v);
    return text;
}

// One line in words for a run the slope flags: where its error levels off, and what
// its method leaves out (render --help's description) when it is a known method.
inline std::string biasedNote(const SceneResult& r, const Curve& c) {
    const Checkpoint& last = c.points.back();
    char text[256];
    std::snprintf(text, sizeof text, "- %s %s: relMSE %.3g at %d spp, bias of the mean %.3g", curveLabel(r, c).c_str(),
                  samplerLabel(c), last.errors.relMse, last.spp, last.errors.bias);
    const IntegratorInfo* info = c.peer ? nullptr : findIntegrator(c.method);
    return text + (info ? std::string(". ") + info->description : std::string()) + ".\n";
}

// targetRelMse <= 0: automaticTarget. plotFile: "" when there is no plot.
inline std::string markdownSection(const SceneResult& r, double targetRelMse, const std::string& plotFile) {
    const bool automatic = !(targetRelMse > 0.0);
    if (automatic) targetRelMse = automaticTarget(r.curves);
    char text[1024];
    std::snprintf(text, sizeof text, "## %s (%dx%d)\n\nReference: %s.\n\n", r.scene.c_str(), r.width, r.height,
                  r.reference.c_str());
    std::string out = text;
    // Only the unbiased runs' errors can fall to the reference's noise; the biased ones
    // level off far above it, however many samples they take.
    int mostSpp = 0;
    for (const Curve& c : r.curves)
        if (!summarize(c, targetRelMse).biased) mostSpp = std::max(mostSpp, c.points.back().spp);
    if (r.referenceSpp > 0 && mostSpp * kReferenceSppFactor > r.referenceSpp) {
        std::snprintf(text, sizeof text,
                      "**Warning:** the reference has fewer than %d times the samples of the last checkpoints "
                      "(%d spp): their errors measure the reference too; give --reference-spp %d or more.\n\n",
                      kReferenceSppFactor, mostSpp, mostSpp * kReferenceSppFactor);
        out += text;
    }
    std::snprintf(text, sizeof text,
                  "Target relMSE %.3g%s.\n\n"
                  "| method | sampler | spp | seconds (setup) | relMSE | bias of the mean | time to relMSE %.3g | "
                  "efficiency 1/(relMSE x s) | slope |\n|---|---|---:|---:|---:|---:|---:|---:|---|\n",
                  targetRelMse,
                  automatic ? " (the 1-2-5 step at or above the median final relMSE of the unbiased runs)" : "",
                  targetRelMse);
    out += text;
    std::string biasedNotes;
    for (const Curve& c : r.curves) {
        const CurveSummary s = summarize(c, targetRelMse);
        const Checkpoint& last = c.points.back();
        const std::string slope =
            fixedOr(s.slope, "%.2f", "n/a") + (s.biased ? " **biased? the error stops falling**" : "");
        const std::string time =
            fixedOr(s.timeToTarget, s.extrapolated ? "~%.3g s (extrapolated)" : "%.2f s", "not reached");
        const std::string setup = c.setupSeconds >= 0.005 ? fixedOr(c.setupSeconds, " (%.2f)", "") : "";
        std::snprintf(text, sizeof text, "| %s | %s | %d | %.2f%s | %.4g | %.3g | %s | %.4g | %s |\n",
                      curveLabel(r, c).c_str(), samplerLabel(c), last.spp, last.seconds, setup.c_str(),
                      last.errors.relMse, last.errors.bias, time.c_str(), s.efficiency, slope.c_str());
        out += text;
        if (s.biased) biasedNotes += biasedNote(r, c);
    }
    if (!biasedNotes.empty())
        out += "\nFlagged by the slope: more time no longer lowers the error, so these runs converge to a different "
               "image than the reference (their relMSE levels off at the per-pixel squared bias, however small the bias of "
               "the image mean):\n\n" + biasedNotes;
    // The samplers side by side for every method run with both: the efficiency ratio
    // (timing noise included) and the relMSE ratio at equal spp (the samplers alone).
    std::string ratios;
    for (const Curve& sobol : r.curves) {
        if (sobol.sampler != SamplerKind::Sobol || sobol.peer) continue;
        for (const Curve& independent : r.curves) {
            if (independent.sampler != SamplerKind::Independent || independent.peer ||
                independent.method != sobol.method || independent.threads != sobol.threads)
                continue;
            const int spp = std::min(sobol.points.back().spp, independent.points.back().spp);
            std::snprintf(text, sizeof text, "\n| %s | %.2fx | %d | %.2fx |", curveLabel(r, sobol).c_str(),
                          summarize(sobol, targetRelMse).efficiency / summarize(independent, targetRelMse).efficiency,
                          spp, relMseAt(independent, spp) / relMseAt(sobol, spp));
            ratios += text;
        }
    }
    if (!ratios.empty())
        out += "\n| sobol over independent | efficiency ratio | at spp | relMSE ratio independent / sobol |\n"
               "|---|---:|---:|---:|" + ratios + "\n";
    if (!plotFile.empty()) out += "\n![" + r.scene + ": relative RMSE against seconds](" + plotFile + ")\n";
    return out + "\n";
}

// A gnuplot script drawing sqrt(relMSE) against seconds, log-log, one curve per
// method and sampler (a colour and point per method, solid for independent and dashed
// for sobol), with a c / sqrt(t) guide through the first curve's end.
inline std::string gnuplotScript(const SceneResult& r, const std::string& pngPath) {
    // Ten colours that stay apart on white (matplotlib's tab10).
    static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                           "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
    std::string out = "set terminal pngcairo size 760,620 font ',10'\nset output '" + pngPath +
                      "'\nset logscale xy\nset grid\nset key below maxcols 3 samplen 3\n"
                      "set xlabel 'seconds (setup included)'\nset ylabel 'relative RMSE = sqrt(relMSE)'\nset title '" +
                      r.scene + "'\n";
    char line[256];
    const Checkpoint& anchor = r.curves.front().points.back();
    std::snprintf(line, sizeof line, "guide(t) = %.6g / sqrt(t)\n",
                  std::sqrt(std::fmax(anchor.errors.relMse, 1e-30)) * std::sqrt(anchor.seconds));
    out += line;
    for (size_t i = 0; i < r.curves.size(); ++i) {
        out += "$curve" + std::to_string(i) + " << EOD\n";
        for (const Checkpoint& p : r.curves[i].points) {
            if (!(p.errors.relMse > 0.0)) continue;
            std::snprintf(line, sizeof line, "%.6g %.6g\n", p.seconds, std::sqrt(p.errors.relMse));
            out += line;
        }
        out += "EOD\n";
    }
    std::vector<std::string> methods;  // in order of first appearance: the colour index
    out += "plot ";
    for (size_t i = 0; i < r.curves.size(); ++i) {
        const Curve& c = r.curves[i];
        const std::string key = curveLabel(r, c);
        const size_t m = size_t(std::find(methods.begin(), methods.end(), key) - methods.begin());
        if (m == methods.size()) methods.push_back(key);
        std::snprintf(line, sizeof line, "$curve%zu using 1:2 with linespoints lc rgb '%s' pt %zu dt %d title '%s %s', ",
                      i, kColours[m % 10], 1 + m % 13, c.sampler == SamplerKind::Sobol ? 2 : 1, curveLabel(r, c).c_str(),
                      samplerLabel(c));
        out += line;
    }
    return out + "guide(x) with lines dashtype 3 lc 'black' title '1/sqrt(t)'\n";
}

}  // namespace rt::bench
