// The strict JSON reader of render --bench --baseline (perf/json_reader.h): what the
// bench's writer emits reads back to the same values, and everything else is refused with
// the file and line of the problem.
#include <doctest/doctest.h>

#include <string>

#include "perf/json_reader.h"
#include "scene/input_error.h"

namespace rt {
namespace {

using perf::JsonValue;

// The message parseJson refuses text with ("" if it takes it).
std::string refusal(const std::string& text) {
    try {
        perf::parseJson(text, "b.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST_CASE("json: the bench writer's shapes read back to their values") {
    const JsonValue v = perf::parseJson(
        "{\n  \"name\": \"cornell \\\"box\\\" \\\\ \\u001f\",\n  \"scale\": 0.001,\n  \"n\": -12,\n"
        "  \"e\": 2.5e-3,\n  \"list\": [[1.5, 2], [], [3]],\n  \"ok\": true, \"no\": false, \"none\": null,\n"
        "  \"empty\": {}\n}\n",
        "b.json");
    REQUIRE(v.kind == JsonValue::Kind::Object);
    CHECK(v.members.size() == 9);
    CHECK(v.find("name")->string == "cornell \"box\" \\ \x1f");
    CHECK(v.find("scale")->number == 0.001);
    CHECK(v.find("n")->number == -12.0);
    CHECK(v.find("e")->number == 2.5e-3);
    const JsonValue& list = *v.find("list");
    REQUIRE(list.items.size() == 3);
    CHECK(list.items[0].items[1].number == 2.0);
    CHECK(list.items[1].items.empty());
    CHECK(list.items[2].line == 6);
    CHECK(v.find("ok")->boolean);
    CHECK(v.find("no")->kind == JsonValue::Kind::Boolean);
    CHECK_FALSE(v.find("no")->boolean);
    CHECK(v.find("none")->kind == JsonValue::Kind::Null);
    CHECK(v.find("empty")->kind == JsonValue::Kind::Object);
    CHECK(v.find("missing") == nullptr);
}

TEST_CASE("json: anything else is refused with the file and the line") {
    CHECK(refusal("") == "b.json:1: expected a JSON value at the end of the file");
    CHECK(refusal("{\"a\": 1,\n}") == "b.json:2: expected a member name in quotes at '}'");
    CHECK(refusal("[1, 2,]") == "b.json:1: expected a JSON value at ']'");
    CHECK(refusal("[1\n\n2]") == "b.json:3: expected ']' at '2'");
    CHECK(refusal("{\"a\" 1}") == "b.json:1: expected ':' at '1'");
    CHECK(refusal("{\"a\": 1, \"a\": 2}") == "b.json:1: member 'a' appears twice");
    CHECK(refusal("{} {}") == "b.json:1: unexpected text after the JSON value");
    CHECK(refusal("[01]") == "b.json:1: '01' is not a JSON number");
    CHECK(refusal("[1.]") == "b.json:1: '1.' is not a JSON number");
    CHECK(refusal("[-]") == "b.json:1: '-' is not a JSON number");
    CHECK(refusal("[1e]") == "b.json:1: '1e' is not a JSON number");
    CHECK(refusal("[1e999]") == "b.json:1: '1e999' is out of range");
    CHECK(refusal("[nan]") == "b.json:1: expected a JSON value at 'n'");
    CHECK(refusal("[tru]") == "b.json:1: expected a JSON value at 't'");
    CHECK(refusal("[\"abc") == "b.json:1: a string without its closing quote");
    CHECK(refusal("[\"a\nb\"]") == "b.json:1: a control character inside a string");
    CHECK(refusal("[\"\\x\"]") == "b.json:1: a bad escape in a string");
    CHECK(refusal("[\"\\u00e9\"]") == "b.json:1: \\u00e9 is not an escape this reader takes (below \\u0080)");
    CHECK(refusal("[\"\\u 041\"]") == "b.json:1: \\u 041 is not an escape this reader takes (below \\u0080)");
    CHECK(refusal(std::string(16, '[') + std::string(16, ']')) == "");
    CHECK(refusal(std::string(17, '[') + std::string(17, ']')) == "b.json:1: nested deeper than 16");
    CHECK(refusal(std::string(100000, '[')) == "b.json:1: nested deeper than 16");
}

}  // namespace
}  // namespace rt
