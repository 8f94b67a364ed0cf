#include "scene/image_structure.h"

#include <algorithm>
#include <cstdint>

#include "scene/input_error.h"

namespace rt {

namespace {

uint32_t byteAt(const std::string& data, size_t i) { return uint32_t(uint8_t(data[i])); }

bool isJpegRestart(uint32_t marker) { return marker >= 0xd0 && marker <= 0xd7; }

// Reads a marker as stb does: 0xff, any 0xff fill bytes, then the marker's code; anything
// else is one byte of padding (code 0x100 here, and at the end).
uint32_t nextJpegMarker(const std::string& data, size_t& at) {
    if (at >= data.size()) return 0x100;
    if (byteAt(data, at++) != 0xff) return 0x100;
    while (at < data.size() && byteAt(data, at) == 0xff) ++at;
    return at < data.size() ? byteAt(data, at++) : 0x100;
}

// Entropy-coded data ends at the first 0xff followed by neither a stuffed 0 nor a restart.
void skipJpegScanData(const std::string& data, size_t& at) {
    for (; at + 1 < data.size(); ++at) {
        if (byteAt(data, at) != 0xff) continue;
        size_t next = at + 1;
        while (next < data.size() && byteAt(data, next) == 0xff) ++next;
        if (next < data.size() && byteAt(data, next) != 0 && !isJpegRestart(byteAt(data, next))) return;
        at = next;
    }
    at = data.size();
}

// stb reads a table's 16 counts of codes by length even past the end of the file, as zeros.
void checkHuffmanSegment(const std::string& path, const std::string& data, size_t at, size_t end) {
    while (at < end) {
        uint32_t symbols = 0;
        for (size_t i = at + 1; i <= at + 16 && i < data.size(); ++i) symbols += byteAt(data, i);
        if (symbols > 256)
            throw InputError(path, 0, "a JPEG Huffman table codes " + std::to_string(symbols) +
                                          " symbols (at most 256): damaged file");
        at += 17 + symbols;
    }
}

}  // namespace

void checkPngChunks(const std::string& path, const std::string& data) {
    static const char kSignature[] = "\x89PNG\r\n\x1a\n";
    if (data.compare(0, 8, kSignature, 8) != 0) return;
    for (size_t at = 8; at + 8 <= data.size();) {
        const uint32_t length = byteAt(data, at) << 24 | byteAt(data, at + 1) << 16 | byteAt(data, at + 2) << 8 |
                                byteAt(data, at + 3);
        if (length > data.size() - at - 8)
            throw InputError(path, 0, "a PNG chunk of " + std::to_string(length) + " bytes runs past the end of the file (" +
                                          std::to_string(data.size() - at - 8) + " left): damaged or truncated");
        at += 12 + size_t(length);  // length, type, data, CRC
    }
}

void checkJpegHuffmanTables(const std::string& path, const std::string& data) {
    size_t at = 0;
    if (nextJpegMarker(data, at) != 0xd8) return;  // not a JPEG (stb's start-of-image test)
    while (at < data.size()) {
        const uint32_t marker = nextJpegMarker(data, at);
        if (marker == 0x100 || marker == 0xd8 || marker == 0x01 || isJpegRestart(marker)) continue;
        if (marker == 0xd9 || at + 2 > data.size()) return;  // end of image, or of the file
        const size_t length = byteAt(data, at) << 8 | byteAt(data, at + 1);
        const size_t end = std::min(data.size(), at + length);
        if (marker == 0xc4) checkHuffmanSegment(path, data, at + 2, end);
        at = end;
        if (marker == 0xda) skipJpegScanData(data, at);
    }
}

}  // namespace rt
