// glTF 2.0 materials (spec section 3.9 and appendix B) as the renderer's metallic-roughness
// Material (scene/scene.h), with their base colour and emissive maps.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace tinygltf {
class Model;
struct TextureInfo;
class Value;
}

namespace rt {

// What the mesh loader needs of a primitive's material.
struct GltfMaterial {
    uint32_t index = 0;   // into Scene::materials
    bool textured = false;  // needs TEXCOORD_0
    bool hidden = false;    // alphaMode MASK with a constant alpha below the cutoff: all cut out
};

// Scene materials for a file's materials, each made on first use.
//   baseColorFactor (linear) and baseColorTexture (sRGB)  -> kd and its map
//   metallicFactor, roughnessFactor                       -> metallic, roughness
//   metallicRoughnessTexture (linear; B metal, G rough)   -> their maps (one image, two channels)
//   emissiveFactor x KHR_materials_emissive_strength, emissiveTexture -> ke and its map;
//       doubleSided -> twoSidedEmission (a single-sided emitter emits from its front face)
//   alphaMode MASK (BLEND read as MASK, with a warning): baseColorTexture's alpha is the cut-out
//   normalTexture                                         -> the normal map (scale 1)
//   KHR_texture_transform offset and scale                -> each map's TextureRef scale, offset
// Warned once a file and ignored: occlusionTexture (the path tracer finds occlusion),
// texCoord other than 0, KHR_texture_transform's rotation and texCoord, other extensions,
// alphaCutoff other than kAlphaCutoff. Images are read by scene/texture_file.h, from a file
// next to the glTF file, a data: URI, or a buffer view; one Texture per image and use.
// Throws InputError "element: problem" for indices out of range, factors outside their
// ranges, and images that cannot be read.
class GltfMaterials {
public:
    GltfMaterials(const tinygltf::Model& model, const std::string& path, Scene& scene,
                  std::vector<std::string>& warnings, std::optional<uint32_t> override);

    // material -1: glTF's default material (white, metallic 1, roughness 1); others in range.
    GltfMaterial operator()(int material);

private:
    GltfMaterial make(int material);
    TextureRef texture(const tinygltf::TextureInfo& info, TextureUse use, const std::string& where);
    void transform(const tinygltf::Value& ext, const std::string& where, TextureRef& ref);
    uint32_t image(int index, TextureUse use, const std::string& where);
    void warnOnce(const std::string& what);

    const tinygltf::Model& model_;
    const std::string& path_;
    Scene& scene_;
    std::vector<std::string>& warnings_;
    std::optional<uint32_t> override_;
    std::map<int, GltfMaterial> made_;
    std::set<std::string> warned_;
};

}  // namespace rt
