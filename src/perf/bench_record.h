// What one run of render --bench measured, read back from the JSON it wrote
// (bench/results/bench-*.json): per row its checksum and, per thread count, its figure
// with the same figure for every timed pass. render --bench --baseline reads both the
// earlier run and its own run through this, so the two sides are read alike.
#pragma once
#include <string>
#include <vector>

namespace rt::perf {

struct BenchFigure {
    int threads = 0;
    double value = 0.0;          // the row's figure on that many threads: Mrays/s or Mpaths/s
    std::vector<double> passes;  // the same figure for each timed pass (bench/README.md)
    // What the passes' spread cannot show: the share of the wall time the render's threads
    // ran (its CPU use, at most 1; 1 for the ray rows, whose figure takes each task's
    // fastest run and so does not see a thread descheduled), and the run's otherCpuShare.
    double cpuUse = 1.0;
    double otherCpuShare = 0.0;
};

// The bench's two tables, which --baseline judges apart.
constexpr const char* kRaySection = "ray kernels";
constexpr const char* kRenderSection = "renderer";

struct BenchRow {
    std::string section;   // kRaySection or kRenderSection
    std::string name;      // what identifies the row between runs: scene, kind, layout, sizes, ...
    std::string checksum;  // of the image or the rays' answers
    std::vector<BenchFigure> figures;
};

struct BenchRecord {
    std::string utc, cpu, simd, compiler;
    double scale = 0.0;
    std::vector<int> threads;
    // The share of the machine's processor time that other programs used during the run
    // (platform::MachineCpuTime); 0 where it was not measured.
    double otherCpuShare = 0.0;
    std::vector<BenchRow> rows;  // the ray rows, then the render rows
};

// The record in text, the JSON of a render --bench run; anything else, a missing or
// mistyped member included, throws InputError("file:line: problem").
BenchRecord parseBenchRecord(const std::string& text, const std::string& file);

// The same from the file at path; a file that cannot be read throws InputError too.
BenchRecord readBenchRecord(const std::string& path);

}  // namespace rt::perf
