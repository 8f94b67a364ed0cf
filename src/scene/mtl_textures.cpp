#include "scene/mtl_textures.h"

#include <cmath>
#include <filesystem>
#include <string_view>

#include "scene/input_error.h"
#include "scene/texture_file.h"
#include "scene/tokens.h"

namespace rt {

namespace {

// tinyobjloader reads bump, map_bump and map_Bump into one map: named "bump" here.
std::string_view mapOf(std::string_view key) { return key == "map_bump" || key == "map_Bump" ? "bump" : key; }

// The statement of map `key` in material `name`; the last one wins, as in tinyobjloader.
const TextureStatement* findStatement(const std::vector<TextureStatement>& statements, const std::string& name,
                                      const char* key) {
    const TextureStatement* found = nullptr;
    for (const TextureStatement& s : statements)
        if (s.material == name && mapOf(s.key) == key) found = &s;
    return found;
}

std::string where(const TextureStatement& s) { return s.mtlPath + ":" + std::to_string(s.line) + ": "; }

// The index of the texture of file `path` read for `use`, loading it the first time.
uint32_t textureIndex(const std::string& path, TextureUse use, const TextureStatement& s, Scene& scene) {
    if (const uint32_t known = scene.findTexture(path, use); known != kNoTexture) return known;
    try {
        scene.textures.push_back(loadTexture(path, use));
    } catch (const InputError& e) {
        throw InputError(where(s) + s.key + ": " + e.what());
    }
    return uint32_t(scene.textures.size() - 1);
}

// Sets ref to the map `key` of mtl, if it names one whose file exists.
bool attach(const tinyobj::material_t& mtl, const std::vector<TextureStatement>& statements, const char* key,
            const std::string& name, const tinyobj::texture_option_t& options, TextureUse use, Scene& scene,
            TextureRef& ref, std::vector<std::string>& warnings) {
    if (name.empty()) return false;
    const TextureStatement* s = findStatement(statements, mtl.name, key);
    if (!s) return false;  // tinyobjloader read it from a statement we did not check: cannot be
    const std::string path = (std::filesystem::path(s->mtlPath).parent_path() / name).string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        const bool perturbs = use == TextureUse::Normal || mapOf(key) == "bump";
        warnings.push_back(where(*s) + s->key + " " + inQuotes(name) + " not found (" + path + "); " +
                           (perturbs ? "the normal is not perturbed" : "the material's constant is used"));
        return false;
    }
    ref.texture = textureIndex(path, use, *s, scene);
    ref.scale = Vec2(options.scale[0], options.scale[1]);
    ref.offset = Vec2(options.origin_offset[0], options.origin_offset[1]);
    ref.clamp = options.clamp;
    if (!(isFinite(Vec3(ref.scale, 0.0f)) && isFinite(Vec3(ref.offset, 0.0f))))
        throw InputError(where(*s) + s->key + ": -s or -o is not finite");
    return true;
}

// A warning for map `key` of mtl (file `name`) where the material cannot use it (used false).
void warnIgnored(const tinyobj::material_t& mtl, const std::vector<TextureStatement>& statements, const char* key,
                 const std::string& name, bool used, const char* why, std::vector<std::string>& warnings) {
    const TextureStatement* s = name.empty() || used ? nullptr : findStatement(statements, mtl.name, key);
    if (s) warnings.push_back(where(*s) + key + " on material " + inQuotes(mtl.name) + " is ignored: " + why);
}

// Returns whether it raised c.
bool oneIfBlack(Spectrum& c) {
    if (!isBlack(c)) return false;
    c = Spectrum(1.0f);
    return true;
}

}  // namespace

void attachTextures(const tinyobj::material_t& mtl, const std::vector<TextureStatement>& statements, Scene& scene,
                    Material& m, std::vector<std::string>& warnings) {
    MaterialTextures& t = m.textures;
    const bool phong = mtl.illum == 2 || mtl.illum == 8 || mtl.illum == 10;
    const bool glass = m.ior > 0.0f;
    const char* raised = nullptr;  // the map whose constant was raised to 1 (kd or ks)
    if (!glass && attach(mtl, statements, "map_Kd", mtl.diffuse_texname, mtl.diffuse_texopt, TextureUse::Colour,
                         scene, t.kd, warnings) &&
        oneIfBlack(m.kd))
        raised = "map_Kd";
    if (phong && attach(mtl, statements, "map_Ks", mtl.specular_texname, mtl.specular_texopt, TextureUse::Colour,
                        scene, t.ks, warnings) &&
        oneIfBlack(m.ks))
        raised = "map_Ks";
    if (phong)
        attach(mtl, statements, "map_Ns", mtl.specular_highlight_texname, mtl.specular_highlight_texopt, TextureUse::Data,
               scene, t.ns, warnings);
    if (attach(mtl, statements, "map_Ke", mtl.emissive_texname, mtl.emissive_texopt, TextureUse::Colour, scene,
               t.ke, warnings))
        oneIfBlack(m.ke);
    if (attach(mtl, statements, "map_d", mtl.alpha_texname, mtl.alpha_texopt, TextureUse::Alpha, scene, t.alpha,
               warnings) &&
        m.emits()) {
        warnings.push_back(where(*findStatement(statements, mtl.name, "map_d")) +
                           "map_d on an emitting material is not supported; ignored");
        t.alpha = TextureRef{};
    }
    attach(mtl, statements, "norm", mtl.normal_texname, mtl.normal_texopt, TextureUse::Normal, scene, t.normal,
           warnings);
    if (attach(mtl, statements, "bump", mtl.bump_texname, mtl.bump_texopt, TextureUse::Data, scene, t.bump,
               warnings)) {
        t.bumpMultiplier = mtl.bump_texopt.bump_multiplier;
        if (!std::isfinite(t.bumpMultiplier))
            throw InputError(where(*findStatement(statements, mtl.name, "bump")) + "-bm is not finite");
    }
    // map_Pr scales the roughness of every lobe that has one (toMaterial: metallic-roughness,
    // rough glass, a rough mirror), map_Pm the metalness; a constant of 0 is taken as 1.
    const bool rough = m.metallicRoughness() || !isBlack(m.km);
    if (rough && attach(mtl, statements, "map_Pr", mtl.roughness_texname, mtl.roughness_texopt, TextureUse::Data,
                        scene, t.roughness, warnings) &&
        m.roughness == 0.0f)
        m.roughness = 1.0f;
    if (m.metallicRoughness() && attach(mtl, statements, "map_Pm", mtl.metallic_texname, mtl.metallic_texopt,
                                        TextureUse::Data, scene, t.metallic, warnings) &&
        m.metallic == 0.0f)
        m.metallic = 1.0f;
    warnIgnored(mtl, statements, "map_Pr", mtl.roughness_texname, rough, "it has no rough lobe", warnings);
    warnIgnored(mtl, statements, "map_Pm", mtl.metallic_texname, m.metallicRoughness(),
                "it is not a metallic-roughness material", warnings);
    // A constant raised to 1 can break kd + ks + km <= 1: scaled as toMaterial scales.
    const float sum = maxComponent(m.kd + m.ks + m.km);
    if (raised && sum > 1.0f) {
        const float scale = 1.0f / sum;
        m.kd *= scale;
        m.ks *= scale;
        m.km *= scale;
        warnings.push_back(where(*findStatement(statements, mtl.name, raised)) +
                           "material " + inQuotes(mtl.name) + ": with its maps kd+ks+km reaches " +
                           formatNumber(sum) + " > 1; scaled by " + formatNumber(scale));
    }
}

}  // namespace rt
