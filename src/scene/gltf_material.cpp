#include "scene/gltf_material.h"

#include <cmath>
#include <filesystem>

#include "scene/tiny_gltf_config.h"

#include "scene/input_error.h"
#include "scene/texture_file.h"
#include "scene/tokens.h"

namespace rt {

namespace {

std::string element(const char* array, int index) { return std::string(array) + "[" + std::to_string(index) + "]"; }

// A factor of n numbers, each finite and in [lo, hi].
std::vector<float> factor(const std::vector<double>& values, size_t n, double lo, double hi, const std::string& where) {
    if (values.size() != n) throw InputError(where + " must have " + std::to_string(n) + " numbers");
    std::vector<float> out;
    for (const double v : values) {
        if (!(v >= lo && v <= hi)) throw InputError(where + ": " + formatNumber(float(v)) + " is outside [" +
                                                    formatNumber(float(lo)) + ", " + formatNumber(float(hi)) + "]");
        out.push_back(float(v));
    }
    return out;
}

// Member `key` of an extension object: fallback.size() finite numbers (one: a number, more:
// an array), or fallback where it is absent.
std::vector<float> numbers(const tinygltf::Value& ext, const char* key, std::vector<float> fallback,
                           const std::string& where) {
    if (!ext.IsObject() || !ext.Has(key)) return fallback;
    const tinygltf::Value& v = ext.Get(key);
    const size_t n = fallback.size();
    bool finite = n == 1 ? v.IsNumber() : v.IsArray() && v.ArrayLen() == n;
    for (size_t i = 0; finite && i < n; ++i) {
        const tinygltf::Value& x = n == 1 ? v : v.Get(int(i));
        const double d = x.IsNumber() ? x.GetNumberAsDouble() : NAN;
        finite = std::fabs(d) <= 3.0e38;
        fallback[i] = float(d);
    }
    if (!finite)
        throw InputError(where + ": " + key + " must be " +
                         (n == 1 ? "a finite number" : std::to_string(n) + " finite numbers"));
    return fallback;
}

float emissiveStrength(const tinygltf::Material& m, const std::string& where) {
    const auto it = m.extensions.find("KHR_materials_emissive_strength");
    if (it == m.extensions.end() || !it->second.Has("emissiveStrength")) return 1.0f;
    const tinygltf::Value& v = it->second.Get("emissiveStrength");
    const double s = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
    if (!(s >= 0.0 && s <= 3.0e38)) throw InputError(where + ": emissiveStrength must be a finite number >= 0");
    return float(s);
}

}  // namespace

GltfMaterials::GltfMaterials(const tinygltf::Model& model, const std::string& path, Scene& scene,
                             std::vector<std::string>& warnings, std::optional<uint32_t> override)
    : model_(model), path_(path), scene_(scene), warnings_(warnings), override_(override) {}

GltfMaterial GltfMaterials::operator()(int material) {
    if (override_) return GltfMaterial{*override_, scene_.materials[*override_].textures.any(), false};
    const auto it = made_.find(material);
    if (it != made_.end()) return it->second;
    return made_[material] = make(material);
}

void GltfMaterials::warnOnce(const std::string& what) {
    if (warned_.insert(what).second) warnings_.push_back(path_ + ": " + what);
}

GltfMaterial GltfMaterials::make(int material) {
    const tinygltf::Material defaults;
    const tinygltf::Material& g = material < 0 ? defaults : model_.materials[size_t(material)];
    const std::string where = material < 0 ? "the default material" : element("materials", material);
    const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
    Material m;
    m.name = g.name.empty() ? where : g.name;
    const std::vector<float> base = factor(pbr.baseColorFactor, 4, 0.0, 1.0, where + ": baseColorFactor");
    m.kd = Spectrum(base[0], base[1], base[2]);
    m.metallic = factor({pbr.metallicFactor}, 1, 0.0, 1.0, where + ": metallicFactor")[0];
    m.roughness = factor({pbr.roughnessFactor}, 1, 0.0, 1.0, where + ": roughnessFactor")[0];
    const std::vector<float> emissive = factor(g.emissiveFactor.empty() ? std::vector<double>(3, 0.0) : g.emissiveFactor,
                                               3, 0.0, 1.0, where + ": emissiveFactor");
    m.ke = emissiveStrength(g, where) * Spectrum(emissive[0], emissive[1], emissive[2]);
    m.twoSidedEmission = g.doubleSided;
    for (const auto& [name, value] : g.extensions)
        if (name != "KHR_materials_emissive_strength") warnOnce("material extension " + name + " is not supported; ignored");

    m.textures.kd = texture(pbr.baseColorTexture, TextureUse::Colour, where + ".pbrMetallicRoughness.baseColorTexture");
    // An emissive map multiplies emissiveFactor: with a black factor it adds nothing.
    if (m.emits()) m.textures.ke = texture(g.emissiveTexture, TextureUse::Colour, where + ".emissiveTexture");
    // A path tracer finds the occlusion itself: a baked map would darken twice.
    if (g.occlusionTexture.index >= 0)
        warnOnce("occlusionTexture is not supported (the path tracer finds occlusion itself); ignored");

    GltfMaterial out;
    const bool mask = g.alphaMode == "MASK" || g.alphaMode == "BLEND";
    if (g.alphaMode == "BLEND") warnOnce("alphaMode BLEND is not supported; read as MASK (cut out below alpha 0.5)");
    else if (!mask && g.alphaMode != "OPAQUE")
        throw InputError(where + ": alphaMode " + inQuotes(g.alphaMode) + " is not OPAQUE, MASK or BLEND");
    if (mask) {
        if (g.alphaMode == "MASK" && float(g.alphaCutoff) != kAlphaCutoff)
            warnOnce("alphaCutoff " + formatNumber(float(g.alphaCutoff)) + " is not supported; cut out below 0.5");
        if (m.emits()) {
            warnOnce("alphaMode MASK on an emitting material is not supported; opaque");
        } else if (m.textures.kd.present()) {
            m.textures.alpha = texture(pbr.baseColorTexture, TextureUse::Alpha,
                                       where + ".pbrMetallicRoughness.baseColorTexture");
            if (base[3] != 1.0f) warnOnce("a baseColorFactor alpha other than 1 with a baseColorTexture is ignored");
        } else {
            out.hidden = base[3] < kAlphaCutoff;
        }
    }
    if (g.normalTexture.index >= 0) {
        // Tangent space, +Y green as MTL's norm (scene/texture_shading.h): glTF's v, turned
        // to the renderer's upward v, keeps green pointing up the image. Loaded after the
        // alpha map, in the OBJ loader's order, so the same files make the same Scene.
        tinygltf::TextureInfo normal;
        normal.index = g.normalTexture.index;
        normal.texCoord = g.normalTexture.texCoord;
        normal.extensions = g.normalTexture.extensions;
        m.textures.normal = texture(normal, TextureUse::Normal, where + ".normalTexture");
        // The map's tangent x and y times scale (spec 3.9.3); a negative one flips them.
        m.textures.normalScale = factor({g.normalTexture.scale}, 1, -1.0e6, 1.0e6, where + ".normalTexture.scale")[0];
    }
    if (pbr.metallicRoughnessTexture.index >= 0) {
        // One linear image, roughness in its green channel and metalness in its blue, each
        // multiplying its factor (spec 3.9.2).
        TextureRef& r = m.textures.roughness;
        r = texture(pbr.metallicRoughnessTexture, TextureUse::DataRgb,
                    where + ".pbrMetallicRoughness.metallicRoughnessTexture");
        m.textures.metallic = r;
        r.channel = 1;
        m.textures.metallic.channel = 2;
    }
    out.textured = m.textures.any();
    out.index = scene_.addMaterial(m);
    return out;
}

TextureRef GltfMaterials::texture(const tinygltf::TextureInfo& info, TextureUse use, const std::string& where) {
    TextureRef ref;
    if (info.index < 0) return ref;
    if (size_t(info.index) >= model_.textures.size())
        throw InputError(where + ": texture " + std::to_string(info.index) + " out of range (the file has " +
                         std::to_string(model_.textures.size()) + ")");
    if (info.texCoord != 0) warnOnce("texCoord " + std::to_string(info.texCoord) + " is not supported; TEXCOORD_0 is used");
    if (const auto it = info.extensions.find("KHR_texture_transform"); it != info.extensions.end())
        transform(it->second, where + ".extensions.KHR_texture_transform", ref);
    const tinygltf::Texture& t = model_.textures[size_t(info.index)];
    const std::string textureWhere = element("textures", info.index);
    if (t.sampler >= int(model_.samplers.size()))
        throw InputError(textureWhere + ": sampler " + std::to_string(t.sampler) + " out of range");
    if (t.sampler >= 0) {
        const tinygltf::Sampler& s = model_.samplers[size_t(t.sampler)];
        ref.clamp = s.wrapS == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE && s.wrapT == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        if (!ref.clamp && (s.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT || s.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT))
            warnOnce("wrap modes other than REPEAT or CLAMP_TO_EDGE on both axes are not supported; REPEAT is used");
    }
    if (t.source < 0 || size_t(t.source) >= model_.images.size())
        throw InputError(textureWhere + ": source " + std::to_string(t.source) + " out of range (the file has " +
                         std::to_string(model_.images.size()) + " images)");
    ref.texture = image(t.source, use, element("images", t.source));
    return ref;
}

void GltfMaterials::transform(const tinygltf::Value& ext, const std::string& where, TextureRef& ref) {
    const std::vector<float> offset = numbers(ext, "offset", {0.0f, 0.0f}, where);
    const std::vector<float> scale = numbers(ext, "scale", {1.0f, 1.0f}, where);
    if (numbers(ext, "rotation", {0.0f}, where)[0] != 0.0f)
        warnOnce("KHR_texture_transform rotation is not supported; ignored (its offset and scale are used)");
    if (numbers(ext, "texCoord", {0.0f}, where)[0] != 0.0f)
        warnOnce("KHR_texture_transform texCoord is not supported; TEXCOORD_0 is used");
    // glTF's uv' = uv s + o has v downward; the renderer's v is 1 - glTF's (gltf_loader.cpp),
    // so in its coordinates v' = v s_v + (1 - s_v - o_v).
    ref.scale = Vec2(scale[0], scale[1]);
    ref.offset = Vec2(offset[0], 1.0f - scale[1] - offset[1]);
}

uint32_t GltfMaterials::image(int index, TextureUse use, const std::string& where) {
    const tinygltf::Image& img = model_.images[size_t(index)];
    // tinygltf keeps an external file's uri, and hands us (gltf_loader.cpp) the bytes of
    // a data: URI in img.image; those of a buffer view are found here.
    const bool external = !img.uri.empty();
    const std::string name =
        external ? (std::filesystem::path(path_).parent_path() / img.uri).string() : path_ + "#" + where;
    if (const uint32_t known = scene_.findTexture(name, use); known != kNoTexture) return known;
    try {
        if (external) {
            scene_.textures.push_back(loadTexture(name, use));
        } else if (img.bufferView >= 0) {
            if (size_t(img.bufferView) >= model_.bufferViews.size()) throw InputError("bufferView out of range");
            const tinygltf::BufferView& v = model_.bufferViews[size_t(img.bufferView)];
            if (v.buffer < 0 || size_t(v.buffer) >= model_.buffers.size()) throw InputError("buffer out of range");
            const std::vector<unsigned char>& data = model_.buffers[size_t(v.buffer)].data;
            if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
                throw InputError("bufferView " + std::to_string(img.bufferView) + " is past the end of its buffer");
            const std::string bytes(data.begin() + long(v.byteOffset), data.begin() + long(v.byteOffset + v.byteLength));
            scene_.textures.push_back(decodeTexture(name, bytes, use));
        } else {
            scene_.textures.push_back(decodeTexture(name, std::string(img.image.begin(), img.image.end()), use));
        }
    } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
    }
    return uint32_t(scene_.textures.size() - 1);
}

}  // namespace rt
