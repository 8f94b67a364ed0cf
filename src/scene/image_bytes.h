// What the image readers (scene/hdr_image.cpp, scene/texture_file.cpp) share: the whole
// file in memory, the size limits, the extension, and the byte source stb reads through.
#pragma once
#include <algorithm>
#include <cstring>
#include <string>

namespace rt {

// The file's bytes. Throws InputError "PATH: problem" when it cannot be read.
std::string readImageBytes(const std::string& path);

// Throws InputError unless width x height is within kMaxHdrImageSide and kMaxHdrImagePixels
// (scene/hdr_image.h).
void checkImageSize(const std::string& path, long long width, long long height);

// Throws InputError when a compressed image's header claims more pixels than its file
// could encode: stb decodes the bytes missing past the end as zeros, so a damaged 100-byte
// header could otherwise cost seconds and gigabytes before the truncation shows. No format
// stb reads packs more than 8256 pixels a byte (deflate's 1032:1 of a 1-bit PNG); the limit
// is twice that.
void checkImageFitsFile(const std::string& path, long long width, long long height, size_t fileBytes);

// ".png", ".hdr", ...: the extension in lower case, empty if none.
std::string lowerExtension(const std::string& path);

// stb reads through these callbacks (stbi_io_callbacks) so that a file that ends early is
// caught: stb itself decodes missing bytes as zeros, but only asks for more than there are then.
struct ByteSource {
    const std::string& data;
    size_t pos = 0;
    bool overrun = false;

    static int read(void* user, char* out, int size) {
        auto& s = *static_cast<ByteSource*>(user);
        const size_t n = std::min(size_t(size), s.data.size() - s.pos);
        if (n == 0) s.overrun = true;
        std::memcpy(out, s.data.data() + s.pos, n);
        s.pos += n;
        return int(n);
    }
    static void skip(void* user, int n) {
        auto& s = *static_cast<ByteSource*>(user);
        s.pos = n < 0 ? s.pos - std::min(s.pos, size_t(-n)) : std::min(s.data.size(), s.pos + size_t(n));
    }
    static int eof(void* user) {
        const auto& s = *static_cast<ByteSource*>(user);
        return s.pos >= s.data.size();
    }
};

}  // namespace rt
