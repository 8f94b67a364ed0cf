#include "platform/image.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

// Static and without stdio: stb's symbols stay private to this file, and every
// byte reaches the disk through replaceFile below.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace platform {

namespace {

using Bytes = std::vector<unsigned char>;

std::string failure(const std::string& path, const std::string& why) { return "cannot write " + path + ": " + why; }

std::string checkPixels(const std::string& path, int w, int h, const float* rgb) {
    if (w <= 0 || h <= 0) return failure(path, "invalid image size " + std::to_string(w) + "x" + std::to_string(h));
    if (rgb == nullptr) return failure(path, "no pixel data");
    return "";
}

std::string checkExposure(const std::string& path, float exposure) {
    if (!std::isfinite(exposure) || exposure < 0.0f) return failure(path, "invalid exposure " + std::to_string(exposure));
    return "";
}

// Opens a new PATH.tmp-<unique> for writing. Exclusive creation ("x") never reuses a
// file another process is writing; on a name clash we simply try the next name.
// Returns nullptr with errno set on failure.
std::FILE* createTemp(const std::string& path, std::string& tmpPath) {
    if (path.empty()) {
        errno = ENOENT;
        return nullptr;
    }
    static std::atomic<unsigned long long> counter{0};
    const auto now = static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
    for (int attempt = 0; attempt < 64; ++attempt) {
        char suffix[24];
        std::snprintf(suffix, sizeof suffix, ".tmp-%08llx", (now ^ (counter++ * 0x9E3779B97F4A7C15ull)) & 0xffffffffull);
        tmpPath = path + suffix;
        std::FILE* f = std::fopen(tmpPath.c_str(), "wbx");
        if (f != nullptr || errno != EEXIST) return f;
    }
    return nullptr;  // errno is still EEXIST
}

// The rename would replace whatever sits at path: refuse directories, and devices or
// pipes (as root, rename over /dev/null would replace the device). A symbolic link
// to a regular file is itself replaced, not written through.
std::string checkTarget(const std::string& path) {
    std::error_code ignored;
    const std::filesystem::file_status target = std::filesystem::status(path, ignored);
    if (std::filesystem::is_directory(target)) return failure(path, std::strerror(EISDIR));
    if (std::filesystem::exists(target) && !std::filesystem::is_regular_file(target))
        return failure(path, "not a regular file");
    return "";
}

// Write to a temporary, then rename over path: within one directory the rename is
// atomic. No fsync: that would guard against power loss, not against readers, and
// costs a disk flush on every progressive save.
std::string replaceFile(const std::string& path, const Bytes& data) {
    const std::string badTarget = checkTarget(path);
    if (!badTarget.empty()) return badTarget;
    std::string tmp;
    std::FILE* f = createTemp(path, tmp);
    if (f == nullptr) return failure(path, std::strerror(errno));
    int error = 0;
    if (std::fwrite(data.data(), 1, data.size(), f) != data.size()) error = errno;
    if (std::fclose(f) != 0 && error == 0) error = errno;  // a full disk often shows only here
    if (error == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
    if (error == 0) return "";
    std::remove(tmp.c_str());
    return failure(path, std::strerror(error));
}

void appendText(Bytes& out, const std::string& text) { out.insert(out.end(), text.begin(), text.end()); }

unsigned char toSrgb8(float linear, float exposure) {
    if (!std::isfinite(linear)) return 0;  // a NaN must not become a bright speck
    return static_cast<unsigned char>(255.0f * linearToSrgb(exposure * linear) + 0.5f);
}

// The 8-bit encoding PNG and PPM share: interleaved RGB bytes, top row first.
Bytes encodeSrgb8(int w, int h, const float* rgb, float exposure) {
    Bytes out(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = toSrgb8(rgb[i], exposure);
    return out;
}

void appendBytes(void* context, void* data, int size) {
    Bytes& out = *static_cast<Bytes*>(context);
    const auto* bytes = static_cast<const unsigned char*>(data);
    out.insert(out.end(), bytes, bytes + size);
}

void appendFloatLittleEndian(Bytes& out, float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);  // keeps NaN payloads, unlike arithmetic
    for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<unsigned char>(bits >> shift));
}

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

}  // namespace

float linearToSrgb(float linear) {
    if (!(linear > 0.0f)) return 0.0f;  // also catches NaN
    if (linear >= 1.0f) return 1.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

std::string writePng(const std::string& path, int w, int h, const float* rgb, float exposure) {
    std::string error = checkPixels(path, w, h, rgb);
    if (error.empty()) error = checkExposure(path, exposure);
    if (!error.empty()) return error;
    // stb_image_write sizes its buffers with int: keep the filtered rows well below 2^31.
    if ((static_cast<uint64_t>(w) * 3 + 1) * static_cast<uint64_t>(h) > (uint64_t{1} << 30))
        return failure(path, "image too large for PNG");
    const Bytes pixels = encodeSrgb8(w, h, rgb, exposure);
    Bytes file;
    if (stbi_write_png_to_func(appendBytes, &file, w, h, 3, pixels.data(), w * 3) == 0)
        return failure(path, "PNG encoding failed");
    return replaceFile(path, file);
}

std::string writePpm(const std::string& path, int w, int h, const float* rgb, float exposure) {
    std::string error = checkPixels(path, w, h, rgb);
    if (error.empty()) error = checkExposure(path, exposure);
    if (!error.empty()) return error;
    Bytes file;
    appendText(file, "P6\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n");
    const Bytes pixels = encodeSrgb8(w, h, rgb, exposure);
    file.insert(file.end(), pixels.begin(), pixels.end());
    return replaceFile(path, file);
}

std::string writePfm(const std::string& path, int w, int h, const float* rgb) {
    const std::string error = checkPixels(path, w, h, rgb);
    if (!error.empty()) return error;
    Bytes file;
    appendText(file, "PF\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1.0\n");
    file.reserve(file.size() + static_cast<size_t>(w) * static_cast<size_t>(h) * 12);
    for (int y = h - 1; y >= 0; --y) {
        const size_t rowFloats = static_cast<size_t>(w) * 3;
        const float* row = rgb + static_cast<size_t>(y) * rowFloats;
        for (size_t i = 0; i < rowFloats; ++i) appendFloatLittleEndian(file, row[i]);
    }
    return replaceFile(path, file);
}

std::string writeImage(const std::string& path, int w, int h, const float* rgb, float exposure) {
    const std::string ext = lowerExtension(path);
    if (ext == ".png") return writePng(path, w, h, rgb, exposure);
    if (ext == ".ppm") return writePpm(path, w, h, rgb, exposure);
    if (ext == ".pfm") return writePfm(path, w, h, rgb);
    return failure(path, "unsupported image format (use .png, .ppm or .pfm)");
}

bool isSupportedImageExtension(const std::string& path) {
    const std::string ext = lowerExtension(path);
    return ext == ".png" || ext == ".ppm" || ext == ".pfm";
}

std::string replaceFileContents(const std::string& path, const std::string& contents) {
    return replaceFile(path, Bytes(contents.begin(), contents.end()));
}

std::string checkWritable(const std::string& path) {
    const std::string badTarget = checkTarget(path);
    if (!badTarget.empty()) return badTarget;
    std::string tmp;
    std::FILE* f = createTemp(path, tmp);
    if (f == nullptr) return failure(path, std::strerror(errno));
    std::fclose(f);
    std::remove(tmp.c_str());
    return "";
}

}  // namespace platform
