#include "platform/png_rows.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstring>

namespace platform {

// libpng reports an error by longjmp to the setjmp of the call that met it: every
// call into libpng below sits behind its own setjmp, in a frame that holds no C++
// object a longjmp would skip.
struct PngRows::Codec {
    png_structp png = nullptr;
    png_infop info = nullptr;
    std::FILE* file = nullptr;
    int writeErrno = 0;  // set by onWrite when the file refused bytes
    std::string error;

    bool fail(const char* why) {
        if (error.empty()) error = writeErrno ? std::strerror(writeErrno) : why;
        return false;
    }
};

namespace {

extern "C" {
static void onError(png_structp png, png_const_charp message) {
    auto* codec = static_cast<PngRows::Codec*>(png_get_error_ptr(png));
    codec->fail(message);
    png_longjmp(png, 1);
}

static void onWarning(png_structp, png_const_charp) {}

static void onWrite(png_structp png, png_bytep data, size_t size) {
    auto* codec = static_cast<PngRows::Codec*>(png_get_io_ptr(png));
    if (std::fwrite(data, 1, size, codec->file) != size) {
        codec->writeErrno = errno ? errno : EIO;
        png_error(png, "write failed");
    }
}

static void onFlush(png_structp) {}
}

}  // namespace

PngRows::PngRows(std::FILE* file, int w, int h) : codec_(new Codec) {
    Codec& c = *codec_;
    c.file = file;
    c.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &c, onError, onWarning);
    if (c.png) c.info = png_create_info_struct(c.png);
    if (!c.png || !c.info) {
        c.fail("out of memory for the PNG encoder");
        return;
    }
    if (setjmp(png_jmpbuf(c.png))) return;  // onError has set the message
    png_set_write_fn(c.png, &c, onWrite, onFlush);
    png_set_IHDR(c.png, c.info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(c.png, c.info);
}

PngRows::~PngRows() {
    if (codec_->png) png_destroy_write_struct(&codec_->png, codec_->info ? &codec_->info : nullptr);
}

bool PngRows::row(const unsigned char* rgb) {
    Codec& c = *codec_;
    if (!c.error.empty()) return false;
    if (setjmp(png_jmpbuf(c.png))) return false;
    png_write_row(c.png, rgb);
    return true;
}

bool PngRows::blackRows(int n, const unsigned char* zeros) {
    Codec& c = *codec_;
    if (!c.error.empty()) return false;
    if (setjmp(png_jmpbuf(c.png))) return false;
    png_set_filter(c.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    for (int i = 0; i < n; ++i) png_write_row(c.png, zeros);
    return true;
}

bool PngRows::end() {
    Codec& c = *codec_;
    if (!c.error.empty()) return false;
    if (setjmp(png_jmpbuf(c.png))) return false;
    png_write_end(c.png, nullptr);
    return true;
}

const std::string& PngRows::error() const { return codec_->error; }

}  // namespace platform
