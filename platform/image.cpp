// Large files on 32-bit targets too: a 16384 x 16384 PFM is 3.2 GB (fseeko takes off_t).
#define _FILE_OFFSET_BITS 64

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

#include "platform/png_rows.h"

namespace platform {

namespace {

using Bytes = std::vector<unsigned char>;

std::string failure(const std::string& path, const std::string& why) { return "cannot write " + path + ": " + why; }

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

unsigned char toSrgb8(float linear, float exposure) {
    if (!std::isfinite(linear)) return 0;  // a NaN must not become a bright speck
    return static_cast<unsigned char>(255.0f * linearToSrgb(exposure * linear) + 0.5f);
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

struct ImageWriter::File {
    File(const std::string& p, ImageFormat fmt, int width, int height, float e)
        : path(p), format(fmt), w(width), h(height), exposure(e) {}

    std::string path, tmp;
    ImageFormat format;
    int w, h;
    float exposure;
    std::FILE* f = nullptr;
    int rowsDone = 0;
    off_t headerBytes = 0;
    off_t end = 0;  // PPM, PFM: the end of the bytes written so far
    bool blackOnly = false;  // PNG: after black rows, only black rows (PngRows::blackRows)
    std::unique_ptr<PngRows> png;
    Bytes row;  // one row in the file's encoding
    std::string error;
    bool finished = false;

    // Keeps the first message and removes the temporary: nothing is left behind.
    bool fail(const std::string& why) {
        if (error.empty()) error = failure(path, why);
        png.reset();
        if (f) std::fclose(f);
        f = nullptr;
        if (!tmp.empty()) std::remove(tmp.c_str());
        tmp.clear();
        return false;
    }
    bool put(const Bytes& bytes) {
        if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) return fail(std::strerror(errno));
        end = std::max(end, ftello(f));
        return true;
    }
    off_t rowBytes() const { return off_t(w) * (format == ImageFormat::Pfm ? 12 : 3); }
    bool header(const std::string& text) {
        headerBytes = off_t(text.size());
        return put(Bytes(text.begin(), text.end()));
    }
    // One row in 8-bit sRGB (PNG, PPM) or little-endian float (PFM).
    void encode(const float* rgb) {
        row.clear();
        for (size_t i = 0; i < size_t(w) * 3; ++i) {
            if (format == ImageFormat::Pfm) appendFloatLittleEndian(row, rgb[i]);
            else row.push_back(toSrgb8(rgb[i], exposure));
        }
    }
};

ImageWriter::ImageWriter(const std::string& path, ImageFormat format, int w, int h, float exposure)
    : file_(std::make_unique<File>(path, format, w, h, exposure)) {
    File& o = *file_;
    if (format == ImageFormat::Unknown) {
        o.fail("unsupported image format (use .png, .ppm or .pfm)");
        return;
    }
    if (w <= 0 || h <= 0) {
        o.fail("invalid image size " + std::to_string(w) + "x" + std::to_string(h));
        return;
    }
    if (format != ImageFormat::Pfm && (!std::isfinite(exposure) || exposure < 0.0f)) {
        o.fail("invalid exposure " + std::to_string(exposure));
        return;
    }
    const std::string badTarget = checkTarget(path);
    if (!badTarget.empty()) {
        o.error = badTarget;
        return;
    }
    o.f = createTemp(path, o.tmp);
    if (o.f == nullptr) {
        o.fail(std::strerror(errno));
        return;
    }
    const std::string size = std::to_string(w) + " " + std::to_string(h);
    if (format == ImageFormat::Ppm) o.header("P6\n" + size + "\n255\n");
    if (format == ImageFormat::Pfm) o.header("PF\n" + size + "\n-1.0\n");
    if (format == ImageFormat::Png) {
        o.png = std::make_unique<PngRows>(o.f, w, h);
        if (!o.png->error().empty()) o.fail(o.png->error());
    }
}

ImageWriter::~ImageWriter() {
    if (!file_->finished) file_->fail("unfinished");
}

bool ImageWriter::writeRows(int rows, const float* rgb) {
    File& o = *file_;
    if (!o.error.empty()) return false;
    if (o.blackOnly) return o.fail("rows after black rows");
    if (rgb == nullptr) return o.fail("no pixel data");
    if (rows < 0 || rows > o.h - o.rowsDone) return o.fail("more rows than the image has");
    const size_t rowFloats = size_t(o.w) * 3;
    if (o.format == ImageFormat::Pfm) {
        // The file holds the bottom row first: these rows, bottom up, fill the file from
        // their last row's place on (the rows below them were written before, further on).
        if (rows > 0 && fseeko(o.f, o.headerBytes + off_t(o.h - o.rowsDone - rows) * o.rowBytes(), SEEK_SET) != 0)
            return o.fail(std::strerror(errno));
        for (int i = rows - 1; i >= 0; --i) {
            o.encode(rgb + size_t(i) * rowFloats);
            if (!o.put(o.row)) return false;
        }
    } else {
        for (int i = 0; i < rows; ++i) {
            o.encode(rgb + size_t(i) * rowFloats);
            if (o.png ? !o.png->row(o.row.data()) : !o.put(o.row)) return o.fail(o.png ? o.png->error() : "");
        }
    }
    o.rowsDone += rows;
    return true;
}

bool ImageWriter::writeBlackRows(int rows) {
    File& o = *file_;
    if (!o.error.empty()) return false;
    if (rows < 0 || rows > o.h - o.rowsDone) return o.fail("more rows than the image has");
    if (o.png) {
        o.row.assign(size_t(o.w) * 3, 0);
        if (!o.png->blackRows(rows, o.row.data())) return o.fail(o.png->error());
        o.blackOnly = true;
    } else if (o.format == ImageFormat::Ppm && fseeko(o.f, off_t(rows) * o.rowBytes(), SEEK_CUR) != 0) {
        return o.fail(std::strerror(errno));
    }
    o.rowsDone += rows;
    return true;
}

bool ImageWriter::finish() {
    File& o = *file_;
    if (!o.error.empty()) return false;
    if (o.rowsDone != o.h)
        return o.fail("only " + std::to_string(o.rowsDone) + " of " + std::to_string(o.h) + " rows written");
    if (o.png && !o.png->end()) return o.fail(o.png->error());
    // Black rows at the end of the file are a hole it must still reach over.
    const off_t size = o.headerBytes + off_t(o.h) * o.rowBytes();
    if (!o.png && o.end < size && (fseeko(o.f, size - 1, SEEK_SET) != 0 || !o.put(Bytes(1, 0))))
        return o.fail(std::strerror(errno));
    o.png.reset();
    const int closed = std::fclose(o.f);  // a full disk often shows only here
    o.f = nullptr;
    if (closed != 0) return o.fail(std::strerror(errno));
    if (std::rename(o.tmp.c_str(), o.path.c_str()) != 0) return o.fail(std::strerror(errno));
    o.tmp.clear();
    o.finished = true;
    return true;
}

const std::string& ImageWriter::error() const { return file_->error; }

ImageFormat imageFormatOf(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".ppm") return ImageFormat::Ppm;
    if (ext == ".pfm") return ImageFormat::Pfm;
    return ImageFormat::Unknown;
}

namespace {

std::string writeWhole(const std::string& path, ImageFormat format, int w, int h, const float* rgb, float exposure) {
    ImageWriter out(path, format, w, h, exposure);
    if (out.writeRows(h, rgb)) out.finish();
    return out.error();
}

}  // namespace

std::string writePng(const std::string& path, int w, int h, const float* rgb, float exposure) {
    return writeWhole(path, ImageFormat::Png, w, h, rgb, exposure);
}

std::string writePpm(const std::string& path, int w, int h, const float* rgb, float exposure) {
    return writeWhole(path, ImageFormat::Ppm, w, h, rgb, exposure);
}

std::string writePfm(const std::string& path, int w, int h, const float* rgb) {
    return writeWhole(path, ImageFormat::Pfm, w, h, rgb, 1.0f);
}

std::string writeImage(const std::string& path, int w, int h, const float* rgb, float exposure) {
    return writeWhole(path, imageFormatOf(path), w, h, rgb, exposure);
}

bool isSupportedImageExtension(const std::string& path) { return imageFormatOf(path) != ImageFormat::Unknown; }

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
