#include "scene/tokens.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "scene/input_error.h"

namespace rt {

namespace fs = std::filesystem;

namespace {

// Text may hold tab, line ends, form feed and vertical tab; any other control byte
// means binary data (NUL-laden UTF-16 included). Bytes >= 0x80 pass: UTF-8 or Latin-1
// names and comments are fine.
bool looksLikeText(const std::string& s) {
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') return false;
    }
    return true;
}

// from_chars rejects a leading '+', which number writers do emit.
std::string_view dropPlus(std::string_view w) {
    if (w.size() > 1 && w[0] == '+' && w[1] != '+' && w[1] != '-') w.remove_prefix(1);
    return w;
}

// For a number that from_chars found beyond double's range: whether its magnitude is
// above 1 (it overflows) rather than below (it underflows to zero), from the decimal
// position of its first nonzero digit plus its exponent. Not by parsing it as a long
// double, which is no wider than double on 32-bit ARM (make test-cross) or with MSVC.
bool aboveOne(std::string_view word) {
    const size_t e = word.find_first_of("eE");
    long long position = 0;  // of the first nonzero digit: 1 for "1", 0 for "0.5", -1 for ".05"
    bool point = false, nonzero = false;
    for (const char c : word.substr(0, e)) {
        if (c == '.') point = true;
        else if (c != '0' && c != '-') nonzero = true;
        if (c >= '0' && c <= '9' && (nonzero ? !point : point)) position += nonzero ? 1 : -1;
    }
    const std::string_view exponentText = e == std::string_view::npos ? std::string_view() : word.substr(e + 1);
    long long exponent = 0;  // saturated: a long run of digits must not wrap
    for (const char c : exponentText)
        if (c >= '0' && c <= '9') exponent = std::min(10 * exponent + (c - '0'), 1000000LL);
    return position + (!exponentText.empty() && exponentText[0] == '-' ? -exponent : exponent) > 0;
}

std::string numberProblem(NumberStatus status, std::string_view word, const char* noun) {
    switch (status) {
        case NumberStatus::nonFinite: return std::string("non-finite ") + noun + " " + inQuotes(word);
        case NumberStatus::overflow: return std::string(noun) + " " + inQuotes(word) + " overflows float";
        case NumberStatus::ok:
        case NumberStatus::bad: break;
    }
    return "bad number " + inQuotes(word);
}

}  // namespace

TextFile readTextFile(const std::string& path, const char* kind) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) throw InputError(path, 0, "no such file");
    if (st.type() == fs::file_type::directory) throw InputError(path, 0, "is a directory, not a file");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (ec || !in) throw InputError(path, 0, "cannot read file");
    // One read of the whole file: meshes run to hundreds of megabytes.
    const std::streamoff size = in.tellg();
    TextFile file{path, std::string(size > 0 ? size_t(size) : 0, '\0')};
    in.seekg(0);
    if (size < 0 || !in.read(file.text.data(), std::streamsize(file.text.size())))
        throw InputError(path, 0, "cannot read file");
    if (!looksLikeText(file.text)) throw InputError(path, 0, std::string("not a text ") + kind + " file");
    // Neither tinyobjloader nor a keyword match would see past a UTF-8 BOM.
    if (file.text.compare(0, 3, "\xEF\xBB\xBF") == 0) file.text.erase(0, 3);
    return file;
}

bool LineSplitter::next(std::string_view& line) {
    if (done_) return false;
    const size_t end = rest_.find_first_of("\r\n");
    ++line_;
    if (end == std::string_view::npos) {
        line = rest_;
        done_ = true;
        // A final line ending does not start another line.
        return !line.empty();
    }
    line = rest_.substr(0, end);
    const size_t endingLength = (rest_[end] == '\r' && end + 1 < rest_.size() && rest_[end + 1] == '\n') ? 2 : 1;
    rest_.remove_prefix(end + endingLength);
    return true;
}

void splitWords(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
}

NumberStatus parseFloat(std::string_view word, float& out) {
    word = dropPlus(word);
    const char* end = word.data() + word.size();
    double d = 0.0;
    const std::from_chars_result r = std::from_chars(word.data(), end, d);
    if (r.ptr != end || word.empty()) return NumberStatus::bad;
    if (r.ec == std::errc::result_out_of_range) {
        // Beyond double: an overflow is an error, an underflow zero.
        if (aboveOne(word)) return NumberStatus::overflow;
        out = word[0] == '-' ? -0.0f : 0.0f;
        return NumberStatus::ok;
    }
    if (r.ec != std::errc()) return NumberStatus::bad;
    if (!std::isfinite(d)) return NumberStatus::nonFinite;
    if (std::fabs(d) > std::numeric_limits<float>::max()) return NumberStatus::overflow;
    out = static_cast<float>(d);
    return NumberStatus::ok;
}

bool parseInteger(std::string_view word, long long& out) {
    word = dropPlus(word);
    const char* end = word.data() + word.size();
    const std::from_chars_result r = std::from_chars(word.data(), end, out);
    return !word.empty() && r.ec == std::errc() && r.ptr == end;
}

std::string inQuotes(std::string_view word) {
    constexpr size_t kMaxShown = 40;
    std::string s = "'";
    for (size_t i = 0; i < word.size() && i < kMaxShown; ++i) {
        const auto c = static_cast<unsigned char>(word[i]);
        s += (c < 0x20 || c == 0x7f) ? '?' : word[i];
    }
    if (word.size() > kMaxShown) s += "...";
    return s + "'";
}

std::string formatNumber(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", x);
    return buffer;
}

bool WordCursor::nextIsNumber() const {
    float unused;
    return !atEnd() && parseFloat(peek(), unused) != NumberStatus::bad;
}

void WordCursor::fail(const std::string& problem) const { throw InputError(file_, line_, problem); }

void WordCursor::failMissing(const char* what) const {
    std::string problem = std::string("missing ") + what;
    if (usage_) problem += std::string(" (usage: ") + usage_ + ")";
    fail(problem);
}

std::string_view WordCursor::word(const char* what) {
    if (atEnd()) failMissing(what);
    return words_[pos_++];
}

float WordCursor::number(const char* noun) {
    if (atEnd()) failMissing(noun);
    const std::string_view w = words_[pos_++];
    float value = 0.0f;
    const NumberStatus status = parseFloat(w, value);
    if (status != NumberStatus::ok) fail(numberProblem(status, w, noun));
    return value;
}

long long WordCursor::integer() {
    if (atEnd()) failMissing("integer");
    const std::string_view w = words_[pos_++];
    long long value = 0;
    if (!parseInteger(w, value)) fail("bad integer " + inQuotes(w));
    return value;
}

Spectrum WordCursor::color() {
    const float r = number();
    if (!nextIsNumber()) return Spectrum(r);
    const float g = number();
    if (!nextIsNumber()) fail("a colour is 3 numbers (R G B) or 1 (grey), not 2");
    return {r, g, number()};
}

void WordCursor::expectEnd() const {
    if (atEnd()) return;
    std::string problem = "unexpected " + inQuotes(peek());
    if (usage_) problem += std::string(" (usage: ") + usage_ + ")";
    fail(problem);
}

}  // namespace rt
