// A small strict JSON reader for the files render --bench writes (bench/results/*.json),
// which render --bench --baseline reads back. It takes standard JSON: objects, arrays,
// strings, numbers, true, false, null; \u escapes only below 0x80 (the writer's
// jsonString escapes nothing else that way). Anything else, trailing text or nesting
// deeper than 16 is refused with the line it is on: never a crash on a bad file.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace rt::perf {

struct JsonValue {
    enum class Kind { Null, Boolean, Number, String, Array, Object };
    Kind kind = Kind::Null;
    bool boolean = false;
    double number = 0.0;
    std::string string;
    std::vector<JsonValue> items;                             // an array's
    std::vector<std::pair<std::string, JsonValue>> members;  // an object's, in file order
    int line = 0;                                             // where the value starts

    // The member named key of an object; nullptr when there is none (or this is no object).
    const JsonValue* find(const std::string& key) const;
};

// The one value that text holds; throws InputError("file:line: problem") otherwise.
JsonValue parseJson(const std::string& text, const std::string& file);

}  // namespace rt::perf
