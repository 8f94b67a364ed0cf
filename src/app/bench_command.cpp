// render --bench [--bench-scale F] [--threads N] [--results DIR] [--baseline OLD.json]
// [--quiet]: the fixed benchmark workload of perf/bench_workload.h, a table on stdout and
// the same figures as JSON in DIR (default bench/results) under a UTC timestamped name;
// with --baseline, each figure against OLD.json's and a verdict (perf/bench_compare.h).
// Exit 0; 1 when a checksum or ray answer differs between thread counts or kernels; 2
// for bad arguments or a baseline that cannot be read or compared; 3 for a figure slower
// than the baseline's beyond the noise, 4 for a checksum that differs from the
// baseline's; 128 + signal when Ctrl-C or SIGTERM stops it (no JSON is written then).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/summary.h"
#include "perf/bench_compare.h"
#include "perf/bench_workload.h"
#include "platform/cpu.h"
#include "platform/image.h"
#include "platform/memory.h"
#include "platform/signals.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "scene/input_error.h"

namespace rt {
namespace {

using namespace rt::perf;

struct BenchOptions {
    double scale = 1.0;
    int threads = 0;  // the "all threads" count; 0: every hardware thread
    std::string resultsDir = "bench/results";
    std::string baseline;  // an earlier run's JSON to compare with; empty: none
    bool help = false;
};

double numberArgument(const std::string& flag, const std::string& text, double lo, double hi) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno == ERANGE || !(v >= lo && v <= hi))
        throw InputError(flag + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "] (see render --help)");
    return v;
}

int integerArgument(const std::string& flag, const std::string& text, int lo, int hi) {
    const double v = numberArgument(flag, text, lo, hi);
    if (v != std::floor(v)) throw InputError(flag + ": '" + text + "' is not an integer (see render --help)");
    return int(v);
}

BenchOptions parseBenchOptions(int argc, char** argv) {
    BenchOptions o;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool hasValue = i + 1 < argc;
        if (arg == "--bench" || arg == "--quiet" || arg == "-q") continue;  // no progress bar to hide
        if (arg == "--help" || arg == "-h") {
            o.help = true;
            continue;
        }
        if ((arg == "--bench-scale" || arg == "--threads" || arg == "--results" || arg == "--baseline") && !hasValue)
            throw InputError(arg + " needs a value (see render --help)");
        if (arg == "--bench-scale") o.scale = numberArgument(arg, argv[++i], 1e-4, 100.0);
        else if (arg == "--threads") o.threads = integerArgument(arg, argv[++i], 1, 4096);
        else if (arg == "--results") o.resultsDir = argv[++i];
        else if (arg == "--baseline") o.baseline = argv[++i];
        else throw InputError("--bench runs a fixed workload and takes only --bench-scale, --threads, --results, "
                              "--baseline and --quiet, not '" + arg + "' (see render --help)");
    }
    return o;
}

// snprintf into a string (the JSON rows, which stay well under the buffer).
std::string formatted(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string formatted(const char* format, ...) {
    char buf[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    return buf;
}

std::string hex(uint64_t v) { return formatted("%016llx", static_cast<unsigned long long>(v)); }

// "[a, b]" of per-thread-count figures.
std::string jsonList(const std::vector<double>& values) {
    std::string out = "[";
    for (size_t i = 0; i < values.size(); ++i) out += formatted("%s%.4f", i ? ", " : "", values[i]);
    return out + "]";
}

// "[[a, b], [c]]": a list per thread count.
std::string jsonLists(const std::vector<std::vector<double>>& lists) {
    std::string out = "[";
    for (size_t i = 0; i < lists.size(); ++i) out += (i ? ", " : "") + jsonList(lists[i]);
    return out + "]";
}

// One table cell per value, each printed with format (" %.2f |").
void printCells(const std::vector<double>& values, const char* format) {
    for (double v : values) std::printf(format, v);
}

double geometricMean(const std::vector<double>& values) {
    double logSum = 0.0;
    for (double v : values) logSum += std::log(v);
    return values.empty() ? 0.0 : std::exp(logSum / double(values.size()));
}

std::string utcStamp() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &utc);
    return buf;
}

#ifdef __clang__
constexpr const char* kCompiler = "clang " __clang_version__;
#else
constexpr const char* kCompiler = "g++ " __VERSION__;
#endif

// What other programs took of the machine's processors from construction on.
class OtherCpuMeter {
public:
    // Their share of the machine's processor time over wallSeconds; 0 where unknown.
    double share(double wallSeconds) const {
        const platform::MachineCpuTime machine = platform::machineCpuTime();
        if (machine.cpus == 0 || start_.cpus == 0 || !(wallSeconds > 0.0)) return 0.0;
        const double self = double(std::clock() - selfStart_) / CLOCKS_PER_SEC;
        const double others = machine.busySeconds - start_.busySeconds - self;
        return std::clamp(others / (wallSeconds * machine.cpus), 0.0, 1.0);
    }

private:
    platform::MachineCpuTime start_ = platform::machineCpuTime();
    std::clock_t selfStart_ = std::clock();  // this process's processor time, every thread's
};

// What one run of the benchmark measured, printed as it goes and saved at the end.
class BenchReport {
public:
    BenchReport(const BenchOptions& o, const std::vector<int>& threads) : threads_(threads) {
        std::printf("## render --bench: %s, SIMD %s (%d lanes), %d hardware threads (%s), scale %g\n",
                    platform::cpuName().c_str(), platform::simdLevel().c_str(), platform::simdWidthFloats(),
                    platform::hardwareThreads(), platform::threadBackendName(), o.scale);
        json_ = "{\n  \"benchmark\": \"render --bench\",\n  \"utc\": " + jsonString(utcStamp()) +
                ",\n  \"scale\": " + formatted("%g", o.scale) + ",\n  \"cpu\": " + jsonString(platform::cpuName()) +
                ",\n  \"simd\": " + jsonString(platform::simdLevel()) +
                ",\n  \"simd_lanes\": " + std::to_string(platform::simdWidthFloats()) +
                ",\n  \"hardware_threads\": " + std::to_string(platform::hardwareThreads()) +
                ",\n  \"thread_backend\": " + jsonString(platform::threadBackendName()) +
                ",\n  \"compiler\": " + jsonString(kCompiler) + ",\n  \"threads\": [";
        for (size_t i = 0; i < threads.size(); ++i) json_ += formatted("%s%d", i ? ", " : "", threads[i]);
        json_ += "],\n";
    }

    void beginRays() {
        std::printf("\n### Ray kernels (Mrays/s; checksum: the t of every ray)\n\n");
        std::printf("| scene | triangles | layout | kind |");
        printThreadColumns();
        std::printf(" scaling | load | checksum |\n|---|---:|---|---|%s---:|---:|---|\n", columns().c_str());
        json_ += "  \"rays\": [\n";
    }

    void addRays(const RayCaseResult& r) {
        for (int kind = 0; kind < kRayKindCount; ++kind) {
            const RayKindResult& k = r.kinds[kind];
            std::vector<double> mrays;
            for (double s : k.seconds) mrays.push_back(double(k.rays) / s * 1e-6);
            std::vector<std::vector<double>> passMrays(k.passSeconds.size());
            for (size_t t = 0; t < k.passSeconds.size(); ++t)
                for (double s : k.passSeconds[t]) passMrays[t].push_back(double(k.rays) / s * 1e-6);
            const double scaling = mrays.back() / mrays.front();
            rayMrays_.push_back(mrays);
            std::printf("| %s | %zu | %s | %s |", r.spec.scene.c_str(), r.triangles, r.layout.c_str(),
                        kRayKindNames[kind]);
            printCells(mrays, " %.2f |");
            std::printf(" %.2f | %.1f | %s |\n", scaling, k.load.back(), hex(k.checksum).c_str());
            std::fflush(stdout);
            json_ += formatted(
                          "%s    {\"scene\": %s, \"triangles\": %zu, \"layout\": %s, \"camera_size\": %d, "
                          "\"kind\": %s, \"rays\": %zu, \"mrays_per_second\": %s, \"pass_mrays_per_second\": %s, "
                          "\"scaling\": %.4f, \"load\": %s, \"checksum\": \"%s\", \"mismatches\": %zu}",
                          rayRows_++ ? ",\n" : "", jsonString(r.spec.scene).c_str(), r.triangles,
                          jsonString(r.layout).c_str(), r.spec.size, jsonString(kRayKindNames[kind]).c_str(), k.rays,
                          jsonList(mrays).c_str(), jsonLists(passMrays).c_str(), scaling, jsonList(k.load).c_str(),
                          hex(k.checksum).c_str(), k.mismatches);
            if (k.mismatches) problems_.push_back(r.spec.scene + ", " + kRayKindNames[kind] + ": " +
                                                  std::to_string(k.mismatches) + " ray answers differ");
        }
    }

    void beginRenders() {
        json_ += "\n  ],\n  \"renders\": [\n";
        std::printf("\n### Renderer (Mpaths/s; checksum: the film's integers)\n\n"
                    "| scene | integrator | sampler | size | spp |");
        printThreadColumns();
        std::printf(" scaling | Mrays/s %d threads | CPU use | checksum |\n", threads_.back());
        std::printf("|---|---|---|---|---:|%s---:|---:|---|---|\n", columns().c_str());
    }

    void addRender(const RenderCase& c, const std::vector<RenderRun>& runs) {
        std::vector<double> mpaths, mrays, cpuUse;
        std::vector<std::vector<double>> passMpaths;
        bool agree = true;
        for (const RenderRun& run : runs) {
            passMpaths.push_back(run.passMpaths);
            mpaths.push_back(double(run.stats.paths) / run.stats.seconds * 1e-6);
            mrays.push_back(double(run.stats.rays) / run.stats.seconds * 1e-6);
            cpuUse.push_back(run.cpuUse);
            agree = agree && run.checksum == runs.front().checksum;
        }
        const double scaling = mpaths.back() / mpaths.front();
        renderMpaths_.push_back(mpaths);
        std::printf("| %s | %s | %s | %d | %d |", c.scene.c_str(), c.integrator.c_str(), samplerName(c.sampler), c.size,
                    c.spp);
        printCells(mpaths, " %.3f |");
        std::printf(" %.2f | %.2f |", scaling, mrays.back());
        printCells(cpuUse, " %.2f");
        std::printf(" | %s%s |\n", hex(runs.front().checksum).c_str(), agree ? "" : " MISMATCH");
        std::fflush(stdout);
        json_ += formatted(
                      "%s    {\"scene\": %s, \"integrator\": %s, \"sampler\": \"%s\", \"seed\": %llu, \"width\": %d, "
                      "\"height\": %d, \"spp\": %d, \"mpaths_per_second\": %s, \"pass_mpaths_per_second\": %s, "
                      "\"mrays_per_second\": %s, \"scaling\": %.4f, \"cpu_use\": %s, \"checksum\": \"%s\", "
                      "\"checksums_agree\": %s}",
                      renderRows_++ ? ",\n" : "", jsonString(c.scene).c_str(), jsonString(c.integrator).c_str(),
                      samplerName(c.sampler), static_cast<unsigned long long>(c.seed), c.size, c.size, c.spp,
                      jsonList(mpaths).c_str(), jsonLists(passMpaths).c_str(), jsonList(mrays).c_str(), scaling,
                      jsonList(cpuUse).c_str(), hex(runs.front().checksum).c_str(), agree ? "true" : "false");
        if (!agree)
            problems_.push_back(c.scene + " (" + samplerName(c.sampler) + "): the film differs between thread counts");
    }

    // The summary table and line; returns the JSON document.
    std::string finish(double seconds, double otherCpuShare) {
        const std::vector<double> paths = columnMeans(renderMpaths_), rays = columnMeans(rayMrays_);
        const double peakMiB = double(platform::peakResidentBytes()) / (1024.0 * 1024.0);
        std::printf("\n### Summary (geometric means)\n\n| figure |");
        printThreadColumns();
        std::printf(" scaling |\n|---|%s---:|\n| Mpaths/s |", columns().c_str());
        printCells(paths, " %.3f |");
        std::printf(" %.2f |\n| Mrays/s (kernels) |", paths.back() / paths.front());
        printCells(rays, " %.2f |");
        std::printf(" %.2f |\n\npeak memory %.1f MiB, %.1f s in all, other programs took %.0f%% of the processors\n",
                    rays.back() / rays.front(), peakMiB, seconds, 100.0 * otherCpuShare);
        for (const std::string& p : problems_) std::printf("MISMATCH: %s\n", p.c_str());
        return json_ + formatted(
                      "\n  ],\n  \"summary\": {\"mpaths_per_second\": %s, \"path_scaling\": %.4f, "
                      "\"mrays_per_second\": %s, \"ray_scaling\": %.4f, \"peak_memory_bytes\": %zu, "
                      "\"seconds\": %.3f, \"other_cpu_share\": %.4f, \"checksums_agree\": %s}\n}\n",
                      jsonList(paths).c_str(), paths.back() / paths.front(), jsonList(rays).c_str(),
                      rays.back() / rays.front(), platform::peakResidentBytes(), seconds, otherCpuShare,
                      problems_.empty() ? "true" : "false");
    }

    bool agreed() const { return problems_.empty(); }

private:
    void printThreadColumns() const {
        for (int t : threads_) std::printf(" %d thread%s |", t, t > 1 ? "s" : "");
    }
    std::string columns() const {
        std::string c;
        for (size_t i = 0; i < threads_.size(); ++i) c += "---:|";
        return c;
    }
    // Per thread count, the geometric mean over the rows.
    std::vector<double> columnMeans(const std::vector<std::vector<double>>& rows) const {
        std::vector<double> means;
        for (size_t t = 0; t < threads_.size(); ++t) {
            std::vector<double> column;
            for (const std::vector<double>& row : rows) column.push_back(row[t]);
            means.push_back(geometricMean(column));
        }
        return means;
    }

    std::vector<int> threads_;
    std::string json_;
    int rayRows_ = 0, renderRows_ = 0;
    std::vector<std::vector<double>> rayMrays_, renderMpaths_;
    std::vector<std::string> problems_;
};

// The baseline in path, refused unless it ran this workload (the same scale).
BenchRecord readBaseline(const std::string& path, double scale) {
    const BenchRecord b = readBenchRecord(path);
    if (std::fabs(b.scale - scale) > 1e-6 * scale)
        throw InputError(path, 0, formatted("ran --bench-scale %g, this run %g: no checksum or figure compares "
                                            "(run with --bench-scale %g)", b.scale, scale, b.scale));
    return b;
}

std::string runText(const BenchRecord& r) {
    return r.utc + ", " + r.cpu + ", SIMD " + r.simd + ", " + r.compiler +
           formatted(", other programs took %.0f%% of the processors", 100.0 * r.otherCpuShare);
}

// This run (json, as written to jsonPath) against the baseline: the table, then the
// verdict as the last line; returns the verdict's exit status.
int printComparison(const std::string& baselinePath, const BenchRecord& baseline, const std::string& json,
                    const std::string& jsonPath) {
    const BenchRecord now = parseBenchRecord(json, jsonPath);
    const BaselineComparison c = compareWithBaseline(baseline, now);
    std::printf("\n### Against the baseline %s\n\nthat run: %s\nthis run: %s\n\n%s\n%s\n", baselinePath.c_str(),
                runText(baseline).c_str(), runText(now).c_str(), c.table().c_str(), c.verdict().c_str());
    return c.exitStatus();
}

int stopped() {
    std::fflush(stdout);
    std::fprintf(stderr, "render: benchmark stopped by signal %d; no results written\n", platform::stopSignal());
    return 128 + platform::stopSignal();
}

}  // namespace

int benchCommand(int argc, char** argv) {
    const BenchOptions o = parseBenchOptions(argc, argv);
    if (o.help) {
        std::fputs(usageText(), stdout);
        return 0;
    }
    defaultAccelLayout();  // a bad RT_BVH_LAYOUT fails here, before any output
    const BenchRecord baseline = o.baseline.empty() ? BenchRecord{} : readBaseline(o.baseline, o.scale);
    std::error_code error;
    std::filesystem::create_directories(o.resultsDir, error);
    const std::string jsonPath = (std::filesystem::path(o.resultsDir) / ("bench-" + utcStamp() + ".json")).string();
    const std::string problem = platform::checkWritable(jsonPath);
    if (!problem.empty()) throw InputError(problem);

    const int all = o.threads ? o.threads : platform::hardwareThreads();
    const std::vector<int> threads = all > 1 ? std::vector<int>{1, all} : std::vector<int>{1};
    const Workload workload = benchWorkload(o.scale);
    platform::installStopHandlers();
    const platform::Timer timer;
    const OtherCpuMeter otherCpu;
    BenchReport report(o, threads);

    report.beginRays();
    for (const RayCase& c : workload.rays) {
        const RayCaseResult r = runRayCase(c, threads, workload.rayPasses);
        if (r.stopped) return stopped();
        report.addRays(r);
    }
    report.beginRenders();
    for (const RenderCase& c : workload.renders) {
        std::vector<RenderRun> runs;
        for (int t : threads) {
            runs.push_back(runRenderCase(c, t));
            if (runs.back().stats.stopped) return stopped();
        }
        report.addRender(c, runs);
    }
    const double seconds = timer.seconds();
    const std::string json = report.finish(seconds, otherCpu.share(seconds));
    const std::string written = platform::replaceFileContents(jsonPath, json);
    if (!written.empty()) {
        std::fprintf(stderr, "render: %s\n", written.c_str());
        return 1;
    }
    std::printf("results: %s\n", jsonPath.c_str());
    const int verdict = o.baseline.empty() ? 0 : printComparison(o.baseline, baseline, json, jsonPath);
    return report.agreed() ? verdict : 1;
}

}  // namespace rt
