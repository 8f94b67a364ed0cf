// PNG encoding one row at a time (Debian's libpng), so an image is written as a
// streamed render finishes its rows, never held whole. 8-bit RGB, zlib's default
// compression and libpng's default filter choice: the same bytes however the rows
// are handed over.
#pragma once
#include <cstdio>
#include <memory>
#include <string>

namespace platform {

class PngRows {
public:
    // Writes the signature and header of a w x h image to file. On failure error()
    // says why and every later call does nothing.
    PngRows(std::FILE* file, int w, int h);
    ~PngRows();
    PngRows(const PngRows&) = delete;
    PngRows& operator=(const PngRows&) = delete;

    // The next row, top first: 3 w bytes.
    bool row(const unsigned char* rgb);
    // The next n rows all zero, and only such rows after them: the bytes of row() with
    // zeros, without trying the filters on them (every filter gives zeros; the heuristic
    // keeps the first, none).
    bool blackRows(int n, const unsigned char* zeros);
    // After the last row: the end of the stream (the file stays open).
    bool end();
    const std::string& error() const;

    struct Codec;  // libpng's state and the first error (png_rows.cpp)

private:
    std::unique_ptr<Codec> codec_;
};

}  // namespace platform
