// libFuzzer target: a render --bench result as --baseline reads it (perf/bench_record.h,
// perf/json_reader.h). InputError is expected; anything else is a finding.
#include <cstdint>
#include <string>

#include "perf/bench_record.h"
#include "scene/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        rt::perf::parseBenchRecord(std::string(reinterpret_cast<const char*>(data), size), "baseline.json");
    } catch (const rt::InputError&) {
    }
    return 0;
}
