#include "perf/bench_record.h"

#include <algorithm>
#include <cmath>

#include "perf/json_reader.h"
#include "scene/input_error.h"
#include "scene/tokens.h"

namespace rt::perf {

namespace {

using Kind = JsonValue::Kind;

constexpr const char* kNotOurs = " (not a render --bench result of this version)";

// Members of one JSON object, each required with its type; problems name the object
// ("renders[2]", empty for the whole file) and the line.
class Members {
public:
    Members(const JsonValue& object, std::string what, const std::string& file)
        : object_(object), what_(std::move(what)), file_(file) {
        if (object.kind != Kind::Object)
            throw InputError(file_, object.line,
                             (what_.empty() ? "the file" : what_) + " is not a JSON object" + kNotOurs);
    }

    const JsonValue& get(const char* key, Kind kind, const char* kindName) const {
        const JsonValue* v = object_.find(key);
        if (!v) fail(object_, std::string("has no \"") + key + "\"");
        if (v->kind != kind) fail(*v, std::string("\"") + key + "\" is not " + kindName);
        return *v;
    }
    const std::string& string(const char* key) const { return get(key, Kind::String, "a string").string; }
    double number(const char* key) const { return get(key, Kind::Number, "a number").number; }
    int integer(const char* key) const {
        const double v = number(key);
        if (v != std::floor(v) || std::fabs(v) > 1e9)
            fail(*object_.find(key), std::string("\"") + key + "\" is not an integer");
        return int(v);
    }
    const std::vector<JsonValue>& array(const char* key) const { return get(key, Kind::Array, "an array").items; }

    // A list of count numbers above 0; count 0: any length from 1 on.
    std::vector<double> numbers(const JsonValue& list, const std::string& name, size_t count) const {
        if (list.kind != Kind::Array || list.items.empty() || (count && list.items.size() != count))
            fail(list, name + " is not a list of " + (count ? std::to_string(count) : "some") + " numbers");
        std::vector<double> out;
        for (const JsonValue& v : list.items) {
            if (v.kind != Kind::Number || !(v.number > 0.0))
                fail(v, name + " holds something not a number above 0");
            out.push_back(v.number);
        }
        return out;
    }

    [[noreturn]] void fail(const JsonValue& at, const std::string& problem) const {
        throw InputError(file_, at.line, (what_.empty() ? "" : what_ + " ") + problem + kNotOurs);
    }

private:
    const JsonValue& object_;
    std::string what_;
    const std::string& file_;
};

// One row's figures per thread count: value[t], passes[t], cpuUse[t] (renders) and the run's otherShare.
std::vector<BenchFigure> figures(const Members& row, const char* valueKey, const char* passesKey,
                                 const char* cpuUseKey, const std::vector<int>& threads, double otherShare) {
    const std::vector<double> values = row.numbers(row.get(valueKey, Kind::Array, "a list"), valueKey, threads.size());
    const JsonValue& passLists = row.get(passesKey, Kind::Array, "a list");
    if (passLists.items.size() != threads.size())
        row.fail(passLists, std::string(passesKey) + " has not one list per thread count");
    std::vector<double> cpuUse(threads.size(), 1.0);
    if (cpuUseKey) cpuUse = row.numbers(row.get(cpuUseKey, Kind::Array, "a list"), cpuUseKey, threads.size());
    std::vector<BenchFigure> out;
    for (size_t t = 0; t < threads.size(); ++t)
        out.push_back({threads[t], values[t], row.numbers(passLists.items[t], passesKey, 0),
                       std::min(1.0, cpuUse[t]), otherShare});
    return out;
}

std::string size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

BenchRecord parseBenchRecord(const std::string& text, const std::string& file) {
    const JsonValue doc = parseJson(text, file);
    const Members top(doc, "", file);
    const JsonValue& benchmark = top.get("benchmark", Kind::String, "a string");
    if (benchmark.string != "render --bench")
        top.fail(benchmark, "\"benchmark\" is \"" + benchmark.string + "\", not \"render --bench\"");
    BenchRecord r;
    r.utc = top.string("utc");
    r.cpu = top.string("cpu");
    r.simd = top.string("simd");
    r.compiler = top.string("compiler");
    r.scale = top.number("scale");
    const JsonValue& threads = top.get("threads", Kind::Array, "an array");
    for (const JsonValue& t : threads.items) {
        if (t.kind != Kind::Number || t.number != std::floor(t.number) || t.number < 1 || t.number > 4096)
            top.fail(t, "\"threads\" holds something not a thread count");
        r.threads.push_back(int(t.number));
    }
    if (r.threads.empty()) top.fail(threads, "\"threads\" is empty");
    const Members summary(top.get("summary", Kind::Object, "an object"), "\"summary\"", file);
    const JsonValue& share = summary.get("other_cpu_share", Kind::Number, "a number");
    if (!(share.number >= 0.0 && share.number <= 1.0)) summary.fail(share, "\"other_cpu_share\" is not in [0, 1]");
    r.otherCpuShare = share.number;

    const std::vector<JsonValue>& rays = top.array("rays");
    for (size_t i = 0; i < rays.size(); ++i) {
        const Members row(rays[i], "rays[" + std::to_string(i) + "]", file);
        const int camera = row.integer("camera_size");
        r.rows.push_back({kRaySection, row.string("scene") + " rays: " + row.string("kind") + " (" + row.string("layout") + ", " +
                              size(camera, camera) + ")",
                          row.string("checksum"),
                          figures(row, "mrays_per_second", "pass_mrays_per_second", nullptr, r.threads,
                                  r.otherCpuShare)});
    }
    const std::vector<JsonValue>& renders = top.array("renders");
    for (size_t i = 0; i < renders.size(); ++i) {
        const Members row(renders[i], "renders[" + std::to_string(i) + "]", file);
        r.rows.push_back({kRenderSection, row.string("scene") + " " + row.string("integrator") + " " + row.string("sampler") + " (" +
                              size(row.integer("width"), row.integer("height")) + ", " +
                              std::to_string(row.integer("spp")) + " spp, seed " + std::to_string(row.integer("seed")) +
                              ")",
                          row.string("checksum"),
                          figures(row, "mpaths_per_second", "pass_mpaths_per_second", "cpu_use", r.threads,
                                  r.otherCpuShare)});
    }
    return r;
}

BenchRecord readBenchRecord(const std::string& path) { return parseBenchRecord(readTextFile(path, "JSON").text, path); }

}  // namespace rt::perf
