// Reading linear float images for lights and textures: Radiance RGBE .hdr through
// stb_image (flat or run-length encoded, the "-Y H +X W" orientation) and PFM by our own
// reader (RGB "PF" or grey "Pf", either byte order; PFM rows are stored bottom first).
#pragma once
#include <string>
#include <vector>

#include "core/math.h"

namespace rt {

struct HdrImage {
    int width = 0, height = 0;
    std::vector<Spectrum> pixels;  // row 0 the TOP of the image
};

// The largest image side and pixel count accepted (16k x 16k: 3 GB of texels).
constexpr int kMaxHdrImageSide = 65536;
constexpr long long kMaxHdrImagePixels = 1ll << 28;

// By extension, case-insensitive: .hdr or .pfm. Throws InputError "PATH: problem" for a
// file that is missing, of another format, truncated or too large.
HdrImage readHdrImage(const std::string& path);

}  // namespace rt
