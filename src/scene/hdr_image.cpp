#include "scene/hdr_image.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <sstream>

#include "scene/image_bytes.h"
#include "scene/input_error.h"

#define STBI_NO_STDIO
#include <stb/stb_image.h>

namespace rt {

namespace {

HdrImage readRadiance(const std::string& path, const std::string& data) {
    const stbi_io_callbacks io{&ByteSource::read, &ByteSource::skip, &ByteSource::eof};
    int w = 0, h = 0, channels = 0;
    ByteSource probe{data};
    if (!stbi_is_hdr_from_callbacks(&io, &probe))
        throw InputError(path, 0, "not a Radiance .hdr file (no '#?RADIANCE' or '#?RGBE' line)");
    ByteSource info{data};
    if (stbi_info_from_callbacks(&io, &info, &w, &h, &channels)) {
        checkImageSize(path, w, h);
        checkImageFitsFile(path, w, h, data.size());
    }
    ByteSource source{data};
    const std::unique_ptr<float, void (*)(void*)> rgb(stbi_loadf_from_callbacks(&io, &source, &w, &h, &channels, 3),
                                                      stbi_image_free);
    if (!rgb) throw InputError(path, 0, std::string("bad .hdr file (") + stbi_failure_reason() + ")");
    if (source.overrun) throw InputError(path, 0, "the .hdr data ends early (truncated file)");
    checkImageSize(path, w, h);
    HdrImage image{w, h, std::vector<Spectrum>(size_t(w) * h)};
    std::memcpy(image.pixels.data(), rgb.get(), image.pixels.size() * sizeof(Spectrum));
    return image;
}

// "PF" (RGB) or "Pf" (grey), whitespace, width, height, scale (negative: little endian),
// one whitespace byte, then the rows bottom first.
HdrImage readPfm(const std::string& path, const std::string& data) {
    std::istringstream header(data);
    std::string magic;
    long long width = 0, height = 0;
    double scale = 0.0;
    header >> magic >> width >> height >> scale;
    if (magic != "PF" && magic != "Pf")
        throw InputError(path, 0, "not a PFM file (magic '" + magic.substr(0, 8) + "')");
    if (!header || scale == 0.0 || !std::isfinite(scale)) throw InputError(path, 0, "bad PFM header");
    checkImageSize(path, width, height);
    const int channels = magic == "PF" ? 3 : 1;
    const size_t start = size_t(header.tellg()) + 1;
    const size_t count = size_t(width) * size_t(height) * channels;
    if (data.size() < start || data.size() - start < count * 4)
        throw InputError(path, 0, "PFM data is shorter than its header says");
    const uint16_t one = 1;
    const bool hostLittleEndian = *reinterpret_cast<const unsigned char*>(&one) == 1;
    const bool swap = (scale < 0.0) != hostLittleEndian;
    HdrImage image{int(width), int(height), std::vector<Spectrum>(size_t(width) * height)};
    for (size_t y = 0; y < size_t(height); ++y)
        for (size_t x = 0; x < size_t(width); ++x) {
            Spectrum& out = image.pixels[(size_t(height) - 1 - y) * width + x];
            for (int c = 0; c < 3; ++c) {
                unsigned char b[4];
                std::memcpy(b, data.data() + start + ((y * width + x) * channels + (channels == 3 ? c : 0)) * 4, 4);
                if (swap) std::reverse(b, b + 4);
                std::memcpy(&out[c], b, 4);
            }
        }
    return image;
}

}  // namespace

HdrImage readHdrImage(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext != ".hdr" && ext != ".pfm")
        throw InputError(path, 0, "unsupported image format (want .hdr or .pfm)");
    const std::string data = readImageBytes(path);
    return ext == ".hdr" ? readRadiance(path, data) : readPfm(path, data);
}

}  // namespace rt
