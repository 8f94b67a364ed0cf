// Reading linear float images back for comparisons with other renderers: PFM (ours,
// and the standard's bottom-row-first order) and Radiance RGBE .hdr (what SmallVCM's
// command line writes besides 8-bit BMP). Both come back as RGB floats, top row first.
//
// RGBE decoding adds half a unit of the 8-bit mantissa, (m + 0.5) 2^(e - 136), as Ward's
// reference decoder does: an encoder that truncates (SmallVCM's does) then leaves no bias
// in the image mean, only a quantisation noise of at most 1/256 of the largest channel. A
// zero mantissa stays 0 (a channel below 1/128 of the pixel's largest, or a black pixel).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rt::bench {

struct FloatImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  // 3 values a pixel, top row first
};

namespace image_read_detail {

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
    throw std::runtime_error(path + ": " + what);
}

inline std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The next line without its '\n'; pos moves past it.
inline std::string line(const std::string& path, const std::string& data, size_t& pos) {
    const size_t end = data.find('\n', pos);
    if (end == std::string::npos) fail(path, "header ends early");
    std::string l = data.substr(pos, end - pos);
    pos = end + 1;
    return l;
}

inline FloatImage readPfm(const std::string& path, const std::string& data) {
    // "PF", whitespace, width height, whitespace, scale (negative: little endian), one
    // whitespace byte, then the rows bottom first.
    std::istringstream header(data);
    std::string magic;
    FloatImage im;
    double scale = 0.0;
    header >> magic >> im.width >> im.height >> scale;
    if (magic != "PF") fail(path, "not an RGB PFM (magic '" + magic + "', want 'PF')");
    if (!header || im.width <= 0 || im.height <= 0 || scale == 0.0) fail(path, "bad PFM header");
    if (scale > 0.0) fail(path, "big-endian PFM is not supported");
    const size_t start = static_cast<size_t>(header.tellg()) + 1;
    const size_t count = size_t(im.width) * im.height * 3;
    if (data.size() < start + count * 4) fail(path, "PFM data is shorter than its header says");
    im.rgb.resize(count);
    const size_t row = size_t(im.width) * 3;
    for (int y = 0; y < im.height; ++y)
        std::memcpy(&im.rgb[size_t(im.height - 1 - y) * row], data.data() + start + size_t(y) * row * 4, row * 4);
    return im;
}

inline FloatImage readRgbe(const std::string& path, const std::string& data) {
    size_t pos = 0;
    if (line(path, data, pos).rfind("#?", 0) != 0) fail(path, "not a Radiance .hdr (no '#?' line)");
    for (std::string l; !(l = line(path, data, pos)).empty();)
        if (l.rfind("FORMAT=", 0) == 0 && l != "FORMAT=32-bit_rle_rgbe") fail(path, "unsupported " + l);
    FloatImage im;
    char ySign = 0, xSign = 0, yAxis = 0, xAxis = 0;
    const std::string size = line(path, data, pos);
    if (std::sscanf(size.c_str(), "%c%c %d %c%c %d", &ySign, &yAxis, &im.height, &xSign, &xAxis, &im.width) != 6 ||
        yAxis != 'Y' || xAxis != 'X' || ySign != '-' || xSign != '+' || im.width <= 0 || im.height <= 0)
        fail(path, "only the '-Y H +X W' orientation is supported, not '" + size + "'");
    const size_t pixels = size_t(im.width) * im.height;
    if (data.size() - pos != pixels * 4) fail(path, "not flat RGBE (run-length encoded or truncated data)");
    im.rgb.resize(pixels * 3);
    for (size_t i = 0; i < pixels; ++i) {
        const auto* p = reinterpret_cast<const unsigned char*>(data.data() + pos + 4 * i);
        const float f = p[3] == 0 ? 0.0f : std::ldexp(1.0f, int(p[3]) - 136);
        for (int c = 0; c < 3; ++c) im.rgb[3 * i + c] = p[c] == 0 ? 0.0f : (p[c] + 0.5f) * f;
    }
    return im;
}

}  // namespace image_read_detail

// Picks the format by the file's first bytes. Throws std::runtime_error naming the file.
inline FloatImage readFloatImage(const std::string& path) {
    const std::string data = image_read_detail::readAll(path);
    if (data.rfind("PF", 0) == 0) return image_read_detail::readPfm(path, data);
    if (data.rfind("#?", 0) == 0) return image_read_detail::readRgbe(path, data);
    image_read_detail::fail(path, "neither a PFM nor a Radiance .hdr");
}

}  // namespace rt::bench
