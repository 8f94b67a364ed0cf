#include "scene/texture_file.h"

#include <array>
#include <cmath>
#include <memory>
#include <utility>

#include "scene/hdr_image.h"
#include "scene/image_bytes.h"
#include "scene/image_structure.h"
#include "scene/input_error.h"

#define STBI_NO_STDIO
#include <stb/stb_image.h>

namespace rt {

namespace {

// The sRGB transfer function's inverse (IEC 61966-2-1) for the 256 codes.
const std::array<float, 256>& srgbToLinear() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            t[size_t(i)] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
        }
        return t;
    }();
    return table;
}

// Code / 255, for data, alpha and normal maps.
const std::array<float, 256>& codeOver255() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[size_t(i)] = float(i) * (1.0f / 255.0f);
        return t;
    }();
    return table;
}

struct Decoded {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> bytes;
};

Decoded decode8Bit(const std::string& path, const std::string& data) {
    checkPngChunks(path, data);
    checkJpegHuffmanTables(path, data);
    const stbi_io_callbacks io{&ByteSource::read, &ByteSource::skip, &ByteSource::eof};
    Decoded d;
    ByteSource probe{data}, info{data};
    // The one stb build also decodes HDR, which this path would quantise to 8 bits.
    if (stbi_is_hdr_from_callbacks(&io, &probe))
        throw InputError(path, 0, "a Radiance HDR image under another extension (name it .hdr)");
    if (!stbi_info_from_callbacks(&io, &info, &d.width, &d.height, &d.channels))
        throw InputError(path, 0, std::string("not a PNG, JPEG, TGA or BMP image, or a damaged one (") +
                                      stbi_failure_reason() + ")");
    checkImageSize(path, d.width, d.height);
    checkImageFitsFile(path, d.width, d.height, data.size());
    ByteSource source{data};
    int w = 0, h = 0;
    const std::unique_ptr<unsigned char, void (*)(void*)> pixels(
        stbi_load_from_callbacks(&io, &source, &w, &h, &d.channels, 0), stbi_image_free);
    if (!pixels) {
        const std::string reason = stbi_failure_reason() ? stbi_failure_reason() : "";
        throw InputError(path, 0, "damaged or truncated image" + (reason.empty() ? "" : " (" + reason + ")"));
    }
    if (source.overrun) throw InputError(path, 0, "the image data ends early (truncated file)");
    if (w != d.width || h != d.height) throw InputError(path, 0, "the image's size changed while decoding it");
    d.bytes.assign(pixels.get(), pixels.get() + size_t(w) * h * d.channels);
    return d;
}

// Colour, normal and RGB data maps have three channels, the others one.
int channelsOf(TextureUse use) {
    return use == TextureUse::Colour || use == TextureUse::Normal || use == TextureUse::DataRgb ? 3 : 1;
}

// The texture keeps the file's codes of the channels it uses, decoded as it reads them.
Texture from8Bit(const std::string& path, TextureUse use, const Decoded& d) {
    const size_t count = size_t(d.width) * d.height;
    const int out = channelsOf(use);
    std::vector<uint8_t> codes(count * out);
    // Grey (1), grey + alpha (2), RGB (3) or RGBA (4) bytes per texel.
    const bool hasAlpha = d.channels == 2 || d.channels == 4;
    for (size_t i = 0; i < count; ++i) {
        const unsigned char* p = &d.bytes[i * d.channels];
        if (out == 3) {
            for (int c = 0; c < 3; ++c) codes[i * 3 + c] = p[d.channels >= 3 ? c : 0];
        } else {
            codes[i] = p[use == TextureUse::Alpha && hasAlpha ? d.channels - 1 : 0];
        }
    }
    return Texture(path, use, d.width, d.height, out, std::move(codes),
                   use == TextureUse::Colour ? srgbToLinear() : codeOver255());
}

Texture fromFloat(const std::string& path, TextureUse use, const HdrImage& image) {
    const int out = channelsOf(use);
    std::vector<float> texels;
    texels.reserve(image.pixels.size() * out);
    for (const Spectrum& p : image.pixels) {
        if (!(p.x >= 0.0f && p.y >= 0.0f && p.z >= 0.0f && isFinite(p)))
            throw InputError(path, 0, "a texel is negative or not finite");
        for (int c = 0; c < out; ++c) texels.push_back(p[c]);
    }
    return Texture(path, use, image.width, image.height, out, std::move(texels));
}

}  // namespace

Texture loadTexture(const std::string& path, TextureUse use) {
    const std::string ext = lowerExtension(path);
    if (ext == ".hdr" || ext == ".pfm") return fromFloat(path, use, readHdrImage(path));
    return decodeTexture(path, readImageBytes(path), use);
}

Texture decodeTexture(const std::string& name, const std::string& bytes, TextureUse use) {
    return from8Bit(name, use, decode8Bit(name, bytes));
}

}  // namespace rt
