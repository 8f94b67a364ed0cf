// Another renderer's convergence curve beside ours (bench/cycles: Blender Cycles): its
// images at checkpoints, listed in a CSV, compared with the same reference as our runs,
// and a table of the time each needs to reach the peer's final RMSE.
//
// CSV, one row per checkpoint (the header line first):
//   scene,method,threads,spp,seconds,image
// scene: the name of the scene it belongs to (rows of other scenes are skipped); method:
// the curve's name ("cycles"); seconds: its own rendering time; image: a PFM of the
// same size (or a Radiance .hdr: bench/image_read.h), relative to the CSV's folder. Rows of one method and thread count make a
// curve, in the order given.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "bench/converge_reference.h"
#include "bench/image_read.h"
#include "bench/converge_report.h"
#include "scene/input_error.h"

namespace rt::bench {

inline double meanOf(const std::vector<float>& values) {
    return std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
}

// The curves csvPath lists for scene, each checkpoint's errors against reference.
inline std::vector<Curve> peerCurves(const std::string& csvPath, const std::string& scene, int width, int height,
                                     const Reference& reference) {
    std::ifstream in(csvPath);
    if (!in) throw InputError(csvPath + ": cannot read");
    const std::filesystem::path folder = std::filesystem::path(csvPath).parent_path();
    std::vector<Curve> curves;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (number == 1 || line.empty()) continue;  // the header
        std::vector<std::string> fields;
        std::stringstream row(line);
        for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
        const std::string where = csvPath + ":" + std::to_string(number);
        if (fields.size() != 6) throw InputError(where + ": expected scene,method,threads,spp,seconds,image");
        if (fields[0] != scene) continue;
        char* end = nullptr;
        const long threads = std::strtol(fields[2].c_str(), &end, 10), spp = std::strtol(fields[3].c_str(), &end, 10);
        const double seconds = std::strtod(fields[4].c_str(), &end);
        if (threads < 1 || spp < 1 || !(seconds >= 0.0)) throw InputError(where + ": bad threads, spp or seconds");
        FloatImage image;
        try {
            image = readFloatImage((folder / fields[5]).string());
        } catch (const std::runtime_error& e) {
            throw InputError(where + ": " + e.what());
        }
        if (image.width != width || image.height != height)
            throw InputError(where + ": image is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                             ", the scene " + std::to_string(width) + "x" + std::to_string(height));
        if (curves.empty() || curves.back().method != fields[1] || curves.back().threads != int(threads)) {
            curves.push_back({fields[1], SamplerKind::Independent, {}, 0.0});
            curves.back().threads = int(threads);
            curves.back().peer = true;
        }
        curves.back().points.push_back({int(spp), seconds, imageErrors(image.rgb, reference.rgb, reference.variance)});
    }
    return curves;
}

// Seconds for c to reach an error (metric: rmse or relMse) of target: log-log between
// its checkpoints; beyond its last one, the samples that error takes along the slope
// of the error (MSE, the square of the RMSE, or relMSE) against spp, fitted as
// summarize fits relMSE against seconds but free of timing noise (for a given seed the
// errors are exact), at the last checkpoint's seconds per sample. NaN for a curve whose
// error stops falling.
inline double timeToError(const Curve& c, double ImageErrors::*metric, double target, bool& extrapolated) {
    std::vector<double> seconds, error, fitSpp, fitError;
    const double power = metric == &ImageErrors::rmse ? 2.0 : 1.0;
    for (const Checkpoint& p : c.points) {
        seconds.push_back(p.seconds);
        error.push_back(p.errors.*metric);
        if (p.spp >= kFitFromSpp) {
            fitSpp.push_back(p.spp);
            fitError.push_back(std::pow(p.errors.*metric, power));
        }
    }
    extrapolated = false;
    const double t = timeToReach(seconds, error, target);
    const size_t skip = fitSpp.size() > kFitPoints ? fitSpp.size() - kFitPoints : 0;
    fitSpp.erase(fitSpp.begin(), fitSpp.begin() + skip);
    fitError.erase(fitError.begin(), fitError.begin() + skip);
    const double slope = logLogSlope(fitSpp, fitError);
    const Checkpoint& last = c.points.back();
    if (!std::isnan(t) || !(slope <= kBiasedSlope) || !(last.errors.*metric > 0.0)) return t;
    extrapolated = true;
    const double samples = std::pow(std::pow(target / last.errors.*metric, power), 1.0 / slope);
    return c.setupSeconds + (last.seconds - c.setupSeconds) * samples;
}

// "12.3 s (0.52x)": c's time to the peer's final error and its ratio to the peer's.
inline std::string timeAndRatio(const Curve& c, const Curve& peer, double ImageErrors::*metric) {
    const double target = peer.points.back().errors.*metric;
    bool extrapolated = false, peerExtrapolated = false;
    const double time = timeToError(c, metric, target, extrapolated);
    const double peerTime = timeToError(peer, metric, target, peerExtrapolated);
    return fixedOr(time, extrapolated ? "~%.3g s (extrapolated)" : "%.3g s", "not reached") + " | " +
           fixedOr(time / peerTime, "%.2fx", "n/a");
}

// Per peer curve: the time it and each of our curves on as many threads take to reach
// its final RMSE and its final relMSE, ours over its, and every curve's image mean
// against the reference's (a convention mismatch, in units, emission or colour, shows
// as a bias far beyond the noise of the mean, about RMSE / sqrt(values)).
inline std::string peerSection(const SceneResult& r) {
    std::string out;
    char text[1024];
    const double values = 3.0 * r.width * r.height;
    for (const Curve& peer : r.curves) {
        if (!peer.peer) continue;
        const Checkpoint& end = peer.points.back();
        const char* name = peer.method.c_str();
        std::snprintf(text, sizeof text,
                      "### Ours against %s, %d thread%s\n\nTargets: the RMSE and the relMSE of %s at its last checkpoint "
                      "(%d spp).\n\n| renderer | sampler | spp | seconds | RMSE | relMSE | image mean | bias of the mean (z) "
                      "| time to RMSE %.4g | over %s | time to relMSE %.4g | over %s |\n"
                      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
                      name, peer.threads, peer.threads == 1 ? "" : "s", name, end.spp, end.errors.rmse, name,
                      end.errors.relMse, name);
        out += text;
        for (const Curve& c : r.curves) {
            if (c.threads != peer.threads || (c.peer && &c != &peer)) continue;
            const Checkpoint& last = c.points.back();
            const double z = last.errors.rmse > 0.0 ? last.errors.bias / (last.errors.rmse / std::sqrt(values)) : 0.0;
            std::snprintf(text, sizeof text, "| %s | %s | %d | %.3f | %.4g | %.4g | %.6g | %+.3g (%+.1f) | %s | %s |\n",
                          c.method.c_str(), samplerLabel(c), last.spp, last.seconds, last.errors.rmse, last.errors.relMse,
                          r.referenceMean + last.errors.bias, last.errors.bias, z,
                          timeAndRatio(c, peer, &ImageErrors::rmse).c_str(),
                          timeAndRatio(c, peer, &ImageErrors::relMse).c_str());
            out += text;
        }
        std::snprintf(text, sizeof text,
                      "\nReference mean %.6g. z = bias / (RMSE / sqrt(%.0f values)): the bias in units of the "
                      "mean's noise if pixels were independent; |z| well above 3 is a real difference.\n\n",
                      r.referenceMean, values);
        out += text;
    }
    return out;
}

}  // namespace rt::bench
