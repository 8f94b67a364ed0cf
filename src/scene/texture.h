// Image textures of OBJ/MTL materials: one decoded, mip-mapped image per file (and use),
// shared by every material that names it, and the per-material reference to it with the
// MTL options (-s, -o, -clamp).
//
// Conventions: texture coordinates (u, v) as OBJ's vt: u = 0 the image's left edge, v = 0
// its BOTTOM row, v = 1 its top; outside [0, 1] the image repeats (wrap), or with -clamp
// on the edge texels continue. Texels are linear: colour images are decoded from sRGB,
// data images (alpha, shininess, height, normals) are not; an 8-bit image is kept as its
// codes and decoded by a table as it is read. The footprint of a
// lookup is the width of the ray cone (integrator/ray_cone.h) in texture-coordinate
// units; the mip level is log2 of that width in texels (Akenine-Moller et al. 2021, eq.
// 34), trilinear between levels of a box-filtered pyramid, so a distant pattern renders
// as its mean.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace rt {

// What a texture's texels mean, which decides how its file is decoded.
enum class TextureUse : uint8_t {
    Colour,  // RGB, sRGB-encoded in 8-bit files (map_Kd, map_Ks, map_Ke)
    Alpha,   // one channel: the alpha channel if the file has one, else its first (map_d)
    Data,    // one channel, linear (map_Ns, a factor on Ns; bump, a height; map_Pr, map_Pm)
    Normal,  // RGB, linear (norm: a tangent-space normal, 2c - 1)
    DataRgb, // RGB, linear, each channel its own number (glTF's metallicRoughnessTexture)
};

class Texture {
public:
    Texture() = default;
    // texels: width x height x channels (1 or 3) floats, row 0 the TOP of the image.
    Texture(std::string path, TextureUse use, int width, int height, int channels, std::vector<float> texels);
    // The same from an 8-bit image's codes, each texel's value decode[code] (decode must
    // outlive the texture: a static table). The image is kept as its codes, a quarter of
    // the floats' bytes; the levels below it, as floats.
    Texture(std::string path, TextureUse use, int width, int height, int channels, std::vector<uint8_t> codes,
            const std::array<float, 256>& decode);

    const std::string& path() const { return path_; }
    TextureUse use() const { return use_; }
    int width() const { return levels_.front().width; }
    int height() const { return levels_.front().height; }
    int channels() const { return channels_; }
    size_t levelCount() const { return levels_.size(); }
    size_t bytes() const;

    // The filtered value at uv over a footprint `width` in uv units (0: the finest level,
    // bilinear). One-channel textures give the value in all three components.
    Spectrum lookup(Vec2 uv, float width, bool clamp) const;
    // One texel of mip level `level` (for tests), row 0 the top.
    Spectrum texel(size_t level, int x, int y) const;
    // The mean of the whole image (the coarsest level's texel).
    Spectrum mean() const { return texel(levels_.size() - 1, 0, 0); }

private:
    struct Level {
        int width = 0, height = 0;
        std::vector<float> texels;     // channels_ per texel, row 0 the top ...
        std::vector<uint8_t> codes;    // ... or, for level 0 of an 8-bit image, their codes
        const float* decode = nullptr; // and the value of each code
        float value(size_t i) const { return decode ? decode[codes[i]] : texels[i]; }
    };
    void buildPyramid(int width, int height);
    Spectrum bilinear(const Level& level, float s, float t, bool clamp) const;

    std::string path_;
    TextureUse use_ = TextureUse::Colour;
    int channels_ = 3;
    float texelsPerUnit_ = 1.0f;  // sqrt(width x height): uv width -> texels at level 0
    std::vector<Level> levels_;   // level 0 the image, each next half the size, down to 1 x 1
};

constexpr uint32_t kNoTexture = 0xffffffffu;

// A material's use of a texture: which one (kNoTexture: none), and the MTL options.
struct TextureRef {
    uint32_t texture = kNoTexture;
    Vec2 scale{1.0f, 1.0f};   // -s u v: uv is multiplied by this ...
    Vec2 offset{0.0f, 0.0f};  // -o u v: ... and then moved by this
    bool clamp = false;       // -clamp on
    uint8_t channel = 0;      // the component a one-number map reads (0 of a one-channel image)

    bool present() const { return texture != kNoTexture; }
    Vec2 apply(Vec2 uv) const { return uv * scale + offset; }
};

// The textures of one material: each map multiplies its constant (Kd, Ks, Ns, Ke, and
// roughness and metallic: MTL's map_Pr and map_Pm, glTF's metallicRoughnessTexture; the
// MTL loader takes a constant that is not given as 1); -s/-o change where a map is read,
// not its values. map_d cuts the surface out where its value is below kAlphaCutoff.
// normal (norm; its tangent x and y times normalScale, glTF's normalTexture.scale) and bump
// (bump, map_bump, a height times bumpMultiplier, -bm) perturb the shading normal
// (scene/texture_shading.h, perturbedNormal).
struct MaterialTextures {
    TextureRef kd, ks, ns, ke, alpha, normal, bump, roughness, metallic;
    float bumpMultiplier = 1.0f;
    float normalScale = 1.0f;

    // Every reference, for the code that renumbers or hashes them all.
    std::array<TextureRef*, 9> refs() { return {&kd, &ks, &ns, &ke, &alpha, &normal, &bump, &roughness, &metallic}; }
    std::array<const TextureRef*, 9> refs() const {
        return {&kd, &ks, &ns, &ke, &alpha, &normal, &bump, &roughness, &metallic};
    }
    bool perturbsNormal() const { return normal.present() || bump.present(); }
    bool any() const {
        for (const TextureRef* ref : refs())
            if (ref->present()) return true;
        return false;
    }
};

// Alpha below this is a hole (glTF's default alphaCutoff).
constexpr float kAlphaCutoff = 0.5f;

}  // namespace rt
