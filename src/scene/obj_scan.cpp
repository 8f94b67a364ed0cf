#include "scene/obj_scan.h"

#include <algorithm>
#include <initializer_list>
#include <set>

#include "scene/input_error.h"

namespace rt {

namespace {

// One of the three index spaces a face vertex refers to ("v/vt/vn").
struct IndexSpace {
    const char* noun;       // for messages
    long long defined = 0;  // elements defined so far
    long long maxForward = 0;  // largest positive index seen, checked at the end
    int maxForwardLine = 0;
};

class Scanner {
public:
    Scanner(const TextFile& file, std::vector<std::string>& warnings) : file_(file), warnings_(warnings) {}

    ObjScan run() {
        LineSplitter lines(file_.text);
        std::string_view line;
        while (lines.next(line)) {
            splitWords(line, words_);
            if (words_.empty() || words_[0][0] == '#') continue;
            statement(WordCursor(file_.path, lines.lineNumber(), words_, 1));
        }
        if (scan_.faceSizes.empty()) throw InputError(file_.path, 0, "no faces");
        for (const IndexSpace* space : {&positions_, &texcoords_, &normals_})
            if (space->maxForward > space->defined)
                throw InputError(file_.path, space->maxForwardLine,
                                 std::string(space->noun) + " index " + std::to_string(space->maxForward) +
                                     " out of range (the file has " + std::to_string(space->defined) + ")");
        return std::move(scan_);
    }

private:
    void statement(WordCursor in) {
        const std::string_view keyword = words_[0];
        if (keyword == "v") {
            numbers(in, counts({3, 4, 6}), "v takes x y z, x y z w, or x y z r g b");
            ++positions_.defined;
        } else if (keyword == "vn") {
            numbers(in, counts({3}), "vn takes x y z");
            ++normals_.defined;
        } else if (keyword == "vt") {
            numbers(in, counts({1, 2, 3}), "vt takes u [v [w]]");
            ++texcoords_.defined;
        } else if (keyword == "f") {
            const size_t count = indices(in);
            if (count < 3) in.fail("a face needs at least 3 vertices, this has " + std::to_string(count));
            scan_.faceSizes.push_back(uint32_t(count));
            scan_.faceLines.push_back(in.line());
        } else if (keyword == "l" || keyword == "p") {
            // tinyobjloader parses these too and fails on a bad index, so check them.
            indices(in);
            warnOnce("l", in.line(), "line and point elements are not rendered; ignored");
        } else if (keyword == "usemtl") {
            if (in.atEnd()) {
                warnOnce("usemtl", in.line(), "usemtl without a name; its faces get the default material");
                return;
            }
            const std::string name(in.word("material name"));
            if (usedNames_.insert(name).second) scan_.materialUses.emplace_back(name, in.line());
        } else if (keyword != "o" && keyword != "g" && keyword != "s" && keyword != "mtllib") {
            warnOnce(std::string(keyword), in.line(), "unsupported statement " + inQuotes(keyword) + " ignored");
        }
    }

    // tinyobjloader would take a trailing comment's '#' for a 0.
    static void noComment(const WordCursor& in) {
        if (in.peek()[0] == '#') in.fail("a comment must be on a line of its own");
    }

    // A set of allowed number counts (all below 8) as a bit mask.
    static unsigned counts(std::initializer_list<unsigned> allowed) {
        unsigned mask = 0;
        for (const unsigned c : allowed) mask |= 1u << c;
        return mask;
    }

    // Checks the numbers of a v/vn/vt line: all finite, and as many as allowed.
    static void numbers(WordCursor& in, unsigned allowedCounts, const char* usage) {
        const size_t count = in.remaining();
        while (!in.atEnd()) {
            noComment(in);
            in.number("coordinate");
        }
        if (count >= 8 || !(allowedCounts & (1u << count)))
            in.fail(std::string(usage) + ", got " + std::to_string(count) + " numbers");
    }

    // Checks every "v", "v/t", "v//n" or "v/t/n" word; returns how many there are.
    size_t indices(WordCursor& in) {
        size_t count = 0;
        while (!in.atEnd()) {
            noComment(in);
            const std::string_view word = in.word("index");
            IndexSpace* spaces[3] = {&positions_, &texcoords_, &normals_};
            size_t part = 0, start = 0;
            for (;;) {
                const size_t slash = std::min(word.find('/', start), word.size());
                const std::string_view text = word.substr(start, slash - start);
                // "v//n" leaves the texture part empty; nothing else may be.
                if (!(part == 1 && text.empty() && slash < word.size())) index(in, word, text, *spaces[part]);
                if (slash == word.size()) break;
                if (++part == 3) in.fail("bad index " + inQuotes(word));
                start = slash + 1;
            }
            ++count;
        }
        return count;
    }

    void index(const WordCursor& in, std::string_view word, std::string_view text, IndexSpace& space) {
        long long value = 0;
        if (!parseInteger(text, value)) in.fail("bad index " + inQuotes(word));
        if (value == 0) in.fail("index 0 in " + inQuotes(word) + " (OBJ indices start at 1)");
        if (value < -space.defined)
            in.fail(std::string(space.noun) + " index " + std::to_string(value) + " out of range (" +
                    std::to_string(space.defined) + " defined before this line)");
        if (value > space.maxForward) {
            space.maxForward = value;
            space.maxForwardLine = in.line();
        }
    }

    void warnOnce(const std::string& key, int line, const std::string& message) {
        if (warned_.insert(key).second)
            warnings_.push_back(file_.path + ":" + std::to_string(line) + ": " + message);
    }

    const TextFile& file_;
    std::vector<std::string>& warnings_;
    std::vector<std::string_view> words_;
    IndexSpace positions_{"vertex"}, texcoords_{"texture coordinate"}, normals_{"normal"};
    std::set<std::string> usedNames_, warned_;
    ObjScan scan_;
};

}  // namespace

ObjScan scanObj(const TextFile& file, std::vector<std::string>& warnings) {
    return Scanner(file, warnings).run();
}

}  // namespace rt
