// Structural checks of PNG and JPEG files, made before stb_image (v2.27) reads them, for
// damage that stb itself does not catch and turns into a huge allocation or a write past
// a table. Each throws InputError "PATH: problem"; files of other formats pass untouched.
#pragma once
#include <string>

namespace rt {

// Every PNG chunk fits in the file (stb first grows its buffer to a chunk's declared length).
void checkPngChunks(const std::string& path, const std::string& data);

// Every JPEG Huffman table codes at most 256 symbols (stb writes one code length a symbol
// into a table of 257 without counting them).
void checkJpegHuffmanTables(const std::string& path, const std::string& data);

}  // namespace rt
