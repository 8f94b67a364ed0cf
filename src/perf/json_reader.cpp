#include "perf/json_reader.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "scene/input_error.h"

namespace rt::perf {

const JsonValue* JsonValue::find(const std::string& key) const {
    for (const auto& [name, value] : members)
        if (name == key) return &value;
    return nullptr;
}

namespace {

constexpr int kMaxDepth = 16;

class Parser {
public:
    Parser(const std::string& text, const std::string& file) : text_(text), file_(file) {}

    JsonValue document() {
        JsonValue v = value(0);
        skipSpace();
        if (at_ < text_.size()) fail("unexpected text after the JSON value");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& problem) const { throw InputError(file_, line_, problem); }

    void skipSpace() {
        while (at_ < text_.size() && std::strchr(" \t\r\n", text_[at_])) line_ += text_[at_++] == '\n';
    }

    // The next character after white space, without taking it; '\0' at the end.
    char peek() {
        skipSpace();
        return at_ < text_.size() ? text_[at_] : '\0';
    }

    void expect(char c) {
        if (peek() != c) fail(std::string("expected '") + c + "'" + found());
        ++at_;
    }

    std::string found() const {
        return at_ < text_.size() ? std::string(" at '") + text_[at_] + "'" : " at the end of the file";
    }

    JsonValue value(int depth) {
        const char c = peek();
        JsonValue v;
        v.line = line_;
        if (c == '{' || c == '[') {
            if (depth == kMaxDepth) fail("nested deeper than " + std::to_string(kMaxDepth));
            if (c == '{') members(v, depth + 1);
            else items(v, depth + 1);
        } else if (c == '"') {
            v.kind = JsonValue::Kind::String;
            v.string = string();
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            v.kind = JsonValue::Kind::Number;
            v.number = number();
        } else if (word("true") || word("false")) {
            v.kind = JsonValue::Kind::Boolean;
            v.boolean = c == 't';
        } else if (!word("null")) {
            fail("expected a JSON value" + found());
        }
        return v;
    }

    bool word(const char* w) {
        const size_t n = std::strlen(w);
        if (text_.compare(at_, n, w) != 0) return false;
        at_ += n;
        return true;
    }

    void members(JsonValue& v, int depth) {
        v.kind = JsonValue::Kind::Object;
        expect('{');
        if (peek() == '}') {
            ++at_;
            return;
        }
        do {
            if (peek() != '"') fail("expected a member name in quotes" + found());
            std::string name = string();
            if (v.find(name)) fail("member '" + name + "' appears twice");
            expect(':');
            v.members.emplace_back(std::move(name), value(depth));
        } while (comma());
        expect('}');
    }

    void items(JsonValue& v, int depth) {
        v.kind = JsonValue::Kind::Array;
        expect('[');
        if (peek() == ']') {
            ++at_;
            return;
        }
        do v.items.push_back(value(depth));
        while (comma());
        expect(']');
    }

    bool comma() {
        if (peek() != ',') return false;
        ++at_;
        return true;
    }

    std::string string() {
        std::string s;
        ++at_;  // the opening quote
        while (at_ < text_.size() && text_[at_] != '"') {
            const char c = text_[at_++];
            if (static_cast<unsigned char>(c) < 0x20) fail("a control character inside a string");
            if (c != '\\') {
                s += c;
                continue;
            }
            const char e = at_ < text_.size() ? text_[at_++] : '\0';
            const char* plain = std::strchr("\"\\/bfnrt", e);
            if (e != '\0' && plain) {
                s += "\"\\/\b\f\n\r\t"[plain - "\"\\/bfnrt"];
            } else if (e == 'u' && at_ + 4 <= text_.size()) {
                const std::string digits = text_.substr(at_, 4);
                const bool hex = digits.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
                const long code = hex ? std::strtol(digits.c_str(), nullptr, 16) : 0x80;
                if (code >= 0x80)
                    fail("\\u" + digits + " is not an escape this reader takes (below \\u0080)");
                s += char(code);
                at_ += 4;
            } else {
                fail("a bad escape in a string");
            }
        }
        if (at_ == text_.size()) fail("a string without its closing quote");
        ++at_;
        return s;
    }

    // JSON's grammar exactly: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
    double number() {
        const size_t start = at_;
        const auto digits = [&] {
            const size_t from = at_;
            while (at_ < text_.size() && text_[at_] >= '0' && text_[at_] <= '9') ++at_;
            return at_ - from;
        };
        if (text_[at_] == '-') ++at_;
        const bool leadingZero = at_ < text_.size() && text_[at_] == '0';
        const size_t whole = digits();
        bool ok = whole > 0 && !(leadingZero && whole > 1);
        if (ok && at_ < text_.size() && text_[at_] == '.') {
            ++at_;
            ok = digits() > 0;
        }
        if (ok && at_ < text_.size() && (text_[at_] == 'e' || text_[at_] == 'E')) {
            ++at_;
            if (at_ < text_.size() && (text_[at_] == '+' || text_[at_] == '-')) ++at_;
            ok = digits() > 0;
        }
        const std::string literal = text_.substr(start, at_ - start);
        if (!ok) fail("'" + literal + "' is not a JSON number");
        const double v = std::strtod(literal.c_str(), nullptr);
        if (!std::isfinite(v)) fail("'" + literal + "' is out of range");
        return v;
    }

    const std::string& text_;
    const std::string& file_;
    size_t at_ = 0;
    int line_ = 1;
};

}  // namespace

JsonValue parseJson(const std::string& text, const std::string& file) { return Parser(text, file).document(); }

}  // namespace rt::perf
