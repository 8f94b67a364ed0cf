// Lexing shared by the line-based text loaders (.scene, .obj pre-scan, .mtl pre-scan):
// whole-file reading with the checks every loader needs, line splitting, words and
// strict, locale-independent numbers. Every problem becomes an InputError naming the
// file and line.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.h"

namespace rt {

// A text file read whole. text has no UTF-8 byte-order mark.
struct TextFile {
    std::string path;  // as given, for messages
    std::string text;
};

// Reads path. Throws "PATH: no such file", "PATH: is a directory, not a file",
// "PATH: cannot read file", or "PATH: not a text KIND file" (NUL bytes or other control
// characters: binary data, UTF-16). Empty files are returned as such.
TextFile readTextFile(const std::string& path, const char* kind);

// Splits text into lines ended by "\n", "\r\n" or a lone "\r" (the endings
// tinyobjloader accepts too, so line numbers agree).
class LineSplitter {
public:
    explicit LineSplitter(std::string_view text) : rest_(text) {}
    // The next line without its ending; false at the end of the text.
    bool next(std::string_view& line);
    int lineNumber() const { return line_; }  // 1-based number of the line last returned

private:
    std::string_view rest_;
    int line_ = 0;
    bool done_ = false;
};

// Splits a line at spaces and tabs into words (views into line); out is reused.
void splitWords(std::string_view line, std::vector<std::string_view>& out);

enum class NumberStatus { ok, bad, nonFinite, overflow };

// Strict decimal float: the whole word, an optional sign, digits, fraction, exponent;
// no hex. "nan"/"inf" parse but report nonFinite, values beyond float range overflow.
NumberStatus parseFloat(std::string_view word, float& out);
// Strict decimal integer with an optional sign; false if bad or beyond long long.
bool parseInteger(std::string_view word, long long& out);

// One line's words with a read position, for parsers that consume them in order.
// Errors name file and line; "missing ..." errors append the usage line when set.
class WordCursor {
public:
    WordCursor(const std::string& file, int line, const std::vector<std::string_view>& words,
               size_t start)
        : file_(file), line_(line), words_(words), pos_(start) {}

    void setUsage(const char* usage) { usage_ = usage; }
    bool atEnd() const { return pos_ >= words_.size(); }
    size_t remaining() const { return atEnd() ? 0 : words_.size() - pos_; }
    std::string_view peek() const { return atEnd() ? std::string_view() : words_[pos_]; }
    bool nextIsNumber() const;

    std::string_view word(const char* what);                // "missing WHAT"
    // Any finite float; errors "bad number 'x'", "non-finite NOUN 'nan'",
    // "NOUN '1e39' overflows float".
    float number(const char* noun = "number");
    long long integer();                                    // strict decimal integer
    Vec3 vec3() { return {number(), number(), number()}; }  // braces: read left to right
    // R G B, or one number meaning grey.
    Spectrum color();
    void expectEnd() const;                                 // "unexpected 'x'"

    [[noreturn]] void fail(const std::string& problem) const;
    [[noreturn]] void failMissing(const char* what) const;
    int line() const { return line_; }

private:
    const std::string& file_;
    int line_;
    const std::vector<std::string_view>& words_;
    size_t pos_;
    const char* usage_ = nullptr;
};

// word in single quotes for messages, cut to a sane length, control bytes as '?'.
std::string inQuotes(std::string_view word);

// A number for messages: 3 significant digits.
std::string formatNumber(double x);

}  // namespace rt
