#include "scene/image_bytes.h"

#include <cctype>
#include <fstream>
#include <sstream>

#include "scene/hdr_image.h"
#include "scene/input_error.h"

namespace rt {

std::string readImageBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open the image");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "cannot read the image");
    return s.str();
}

void checkImageSize(const std::string& path, long long width, long long height) {
    if (width < 1 || height < 1 || width > kMaxHdrImageSide || height > kMaxHdrImageSide ||
        width * height > kMaxHdrImagePixels)
        throw InputError(path, 0,
                         "image size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is not 1 to " + std::to_string(kMaxHdrImageSide) + " a side and at most " +
                             std::to_string(kMaxHdrImagePixels) + " pixels");
}

void checkImageFitsFile(const std::string& path, long long width, long long height, size_t fileBytes) {
    constexpr long long kMaxPixelsPerByte = 16384;
    if (width * height / kMaxPixelsPerByte > (long long)(fileBytes))
        throw InputError(path, 0,
                         "the header claims " + std::to_string(width) + "x" + std::to_string(height) +
                             " pixels, more than a file of " + std::to_string(fileBytes) +
                             " bytes can hold: damaged or truncated");
}

std::string lowerExtension(const std::string& path) {
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return "";
    std::string ext = path.substr(dot);
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext;
}

}  // namespace rt
