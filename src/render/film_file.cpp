#include "render/film_file.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "platform/image.h"
#include "scene/input_error.h"

namespace rt {

namespace {

constexpr int kMaxFilmSide = 1 << 16;

template <typename T>
void appendLittleEndian(std::string& out, T value) {
    for (size_t i = 0; i < sizeof(T); ++i) out.push_back(char((value >> (8 * i)) & 0xff));
}

template <typename T>
T readLittleEndian(const std::string& in, size_t at) {
    T value = 0;
    for (size_t i = 0; i < sizeof(T); ++i) value |= T(static_cast<unsigned char>(in[at + i])) << (8 * i);
    return value;
}

}  // namespace

void mergeSampleRanges(std::vector<std::pair<int, int>>& a, const std::vector<std::pair<int, int>>& b,
                       const std::string& what) {
    a.insert(a.end(), b.begin(), b.end());
    std::sort(a.begin(), a.end());
    std::vector<std::pair<int, int>> merged;
    for (const auto& r : a) {
        if (!merged.empty() && r.first < merged.back().second)
            throw InputError(what + ": samples [" + std::to_string(r.first) + ", " + std::to_string(r.second) +
                             ") overlap samples already merged");
        if (!merged.empty() && r.first == merged.back().second) merged.back().second = r.second;
        else merged.push_back(r);
    }
    a = merged;
}

bool FilmInfo::startsAtZero() const {
    const int end = samples.empty() ? 0 : samples[0].second;
    if (samples.size() > 1 || (!samples.empty() && samples[0].first != 0)) return false;
    return !isPartial() || partial.first == end;
}

std::string writeFilmFile(const std::string& path, const Film& film, const FilmInfo& info) {
    char fingerprint[32];
    std::snprintf(fingerprint, sizeof fingerprint, "%016" PRIx64, info.fingerprint);
    std::string out = "rt-film 1\nsize " + std::to_string(film.width()) + " " + std::to_string(film.height()) +
                      "\nfingerprint " + fingerprint + "\nsamples";
    for (const auto& r : info.samples) out += " " + std::to_string(r.first) + " " + std::to_string(r.second);
    if (info.isPartial())
        out += "\npartial " + std::to_string(info.partial.first) + " " + std::to_string(info.partial.second);
    out += "\ndata\n";
    out.reserve(out.size() + film.rawSums().size() * 8 + film.rawCounts().size() * 4);
    for (uint64_t s : film.rawSums()) appendLittleEndian(out, s);
    for (uint32_t c : film.rawCounts()) appendLittleEndian(out, c);
    return platform::replaceFileContents(path, out);
}

Film readFilmFile(const std::string& path, FilmInfo& info) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, 0, "cannot open film file");
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    auto bad = [&](const std::string& problem) -> InputError { return InputError(path, 0, problem); };

    const size_t dataMark = bytes.find("\ndata\n");
    if (bytes.compare(0, 10, "rt-film 1\n") != 0 || dataMark == std::string::npos)
        throw bad("not an rt film file");
    // With the line end kept, a number cut short by the end of the header still fails.
    std::istringstream header(bytes.substr(10, dataMark + 1 - 10));
    std::string word, hex;
    int w = 0, h = 0;
    if (!(header >> word >> w >> h) || word != "size" || w < 1 || h < 1 || w > kMaxFilmSide || h > kMaxFilmSide)
        throw bad("bad size line");
    if (!(header >> word >> hex) || word != "fingerprint" || hex.size() != 16 ||
        hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
        throw bad("bad fingerprint line");
    info.fingerprint = std::stoull(hex, nullptr, 16);
    std::string samplesLine;
    if (!(header >> word) || word != "samples" || !std::getline(header, samplesLine)) throw bad("bad samples line");
    std::istringstream numbers(samplesLine);
    info.samples.clear();
    std::vector<std::pair<int, int>> ranges;
    for (int b, e; numbers >> b;) {
        if (!(numbers >> e) || b < 0 || e <= b) throw bad("bad sample range");
        ranges.push_back({b, e});
    }
    if (!numbers.eof()) throw bad("bad samples line");
    mergeSampleRanges(info.samples, ranges, path);
    info.partial = {0, 0};
    if (header >> word) {
        int b, e;
        if (word != "partial" || !(header >> b >> e) || b < 0 || e <= b) throw bad("bad partial line");
        info.partial = {b, e};
        if (!(header >> std::ws).eof()) throw bad("bad partial line");
    }
    int64_t held = 0;
    for (const auto& r : info.samples) held += r.second - r.first;
    const int64_t mostHeld = held + (info.partial.second - info.partial.first);

    // The size is checked before the film is made: the header may claim 2^32 pixels.
    const size_t pixels = size_t(w) * size_t(h), sums = 3 * pixels, counts = pixels;
    const size_t start = dataMark + 6;
    if (bytes.size() != start + sums * 8 + counts * 4) throw bad("truncated or oversized film data");
    Film film(w, h);
    for (size_t i = 0; i < sums; ++i) film.rawSums()[i] = readLittleEndian<uint64_t>(bytes, start + 8 * i);
    for (size_t i = 0; i < counts; ++i) {
        const uint32_t n = readLittleEndian<uint32_t>(bytes, start + 8 * sums + 4 * i);
        if (n < held || n > mostHeld) throw bad("sample counts disagree with the samples line");
        film.rawCounts()[i] = n;
    }
    return film;
}

}  // namespace rt
