#include "scene/mtl_loader.h"

#include <filesystem>
#include <set>
#include <sstream>

#include "scene/input_error.h"
#include "scene/tokens.h"

namespace rt {

namespace {

bool isColorKey(std::string_view key) {
    return key == "Kd" || key == "Ks" || key == "Ke" || key == "Kt" || key == "Tf";
}

bool isTextureKey(std::string_view key) {
    return key.substr(0, 4) == "map_" || key == "bump" || key == "disp" || key == "decal" ||
           key == "refl" || key == "norm";
}

// The PBR extension's keys we do not map (clearcoat, sheen, anisotropy).
bool isUnsupportedPbrKey(std::string_view key) {
    return key == "Pc" || key == "Pcr" || key == "Ps" || key == "aniso" || key == "anisor";
}

// Unknown to tinyobjloader, so it keeps them in material_t::unknown_parameter: whether the
// material gave Pr or Pm at all (their value 0 is also tinyobjloader's default).
constexpr const char* kRoughnessSeen = "rt-Pr-given";
constexpr const char* kMetallicSeen = "rt-Pm-given";

// The texture maps scene/mtl_textures.cpp reads (tinyobjloader's spelling).
bool isReadTextureKey(std::string_view key) {
    return key == "map_Kd" || key == "map_Ks" || key == "map_Ns" || key == "map_Ke" || key == "map_d" ||
           key == "norm" || key == "bump" || key == "map_bump" || key == "map_Bump" || key == "map_Pr" ||
           key == "map_Pm";
}

// tinyobjloader reads three numbers after -o, -s and -t, taking the next word (the file
// name) for one that is not written: the statement with the missing ones written out (their
// defaults: 1 for -s, 0 for -o and -t), or an empty string where none is missing.
std::string withThreeNumbers(const std::vector<std::string_view>& words) {
    std::string out(words[0]);
    bool padded = false;
    const size_t fileName = words.size() - 1;
    for (size_t i = 1; i < words.size(); ++i) {
        out.append(" ").append(words[i]);
        const std::string_view option = words[i];
        if (option != "-o" && option != "-s" && option != "-t") continue;
        int count = 0;
        float x = 0.0f;
        for (; count < 3 && i + 1 < fileName && parseFloat(words[i + 1], x) != NumberStatus::bad; ++count)
            out.append(" ").append(words[++i]);
        for (; count < 3; ++count, padded = true) out += option == "-s" ? " 1" : " 0";
    }
    return padded ? out : std::string();
}

float singleNumber(WordCursor& in) {
    const float x = in.number();
    in.expectEnd();
    return x;
}

// Checks each statement we map, line by line, before tinyobjloader reads the text (it
// reads a bad number as 0 and "Kd 0.5" as red). Unreadable values are errors; harmless
// out-of-range ones (exporters write them) are warnings, and the line handed on then
// carries the value used.
class MtlChecker {
public:
    MtlChecker(const std::string& path, std::vector<std::string>& warnings, std::vector<TextureStatement>& textures)
        : path_(path), warnings_(warnings), textures_(textures) {}

    // The line to hand on in place of line, or an empty string for as is.
    std::string statement(WordCursor& in, const std::vector<std::string_view>& words, std::string_view line) {
        const std::string_view key = words[0];
        if (key == "newmtl") {
            material_ = in.word("material name after newmtl");
            // A material without illum is illum 2 (highlights on), not tinyobjloader's 0,
            // which has no Ks. An illum line later in the material overrides this one.
            return std::string(line) + "\nillum 2";
        }
        if (isColorKey(key)) return color(in, words);
        if (key == "Ns") {
            const float x = singleNumber(in);
            if (x < 0.0f) return replaced(in, "Ns " + formatNumber(x) + " is negative; using 0", "Ns 0");
        } else if (key == "Ni") {
            const float x = singleNumber(in);
            // Commented out, so tinyobjloader keeps its default (1), and glass uses 1.5.
            if (x <= 0.0f) return replaced(in, "Ni " + formatNumber(x) + " is not above 0; ignored", "#");
        } else if (key == "d" || key == "Tr") {
            const float x = singleNumber(in);
            if (x < 0.0f || x > 1.0f) {
                const std::string used = x < 0.0f ? "0" : "1";
                return replaced(in, std::string(key) + " " + formatNumber(x) + " is outside [0, 1]; using " + used,
                                std::string(key) + " " + used);
            }
        } else if (key == "illum") {
            const long long model = in.integer();
            in.expectEnd();
            if (model < 0 || model > 10)
                return replaced(in, "illum " + std::to_string(model) + " is not a model (0 to 10); using 2",
                                "illum 2");
        } else if (key == "Pr" || key == "Pm") {
            // The MTL PBR extension (Exocortex 2016, as Blender writes it): roughness, metallic.
            const float x = singleNumber(in);
            const char* seen = key == "Pr" ? kRoughnessSeen : kMetallicSeen;
            if (!(x >= 0.0f && x <= 1.0f)) {
                const std::string used = x < 0.0f ? "0" : "1";
                return replaced(in, std::string(key) + " " + formatNumber(x) + " is outside [0, 1]; using " + used,
                                std::string(key) + " " + used + "\n" + seen + " 1");
            }
            return std::string(line) + "\n" + seen + " 1";
        } else if (isUnsupportedPbrKey(key)) {
            // Exporters write 0 for these on every material: only a non-zero one is news.
            if (singleNumber(in) != 0.0f)
                return replaced(in, std::string(key) + " is not supported (no clearcoat, sheen or anisotropy); ignored",
                                "#");
        } else if (isReadTextureKey(key)) {
            if (in.atEnd()) in.fail(std::string(key) + " needs a file name");
            textures_.push_back({material_, std::string(key), path_, in.line()});
            const std::string padded = withThreeNumbers(words);
            // A roughness or metallic map chooses the PBR model as Pr or Pm does.
            if (key == "map_Pr" || key == "map_Pm")
                return (padded.empty() ? std::string(line) : padded) + "\n" +
                       (key == "map_Pr" ? kRoughnessSeen : kMetallicSeen) + " 1";
            return padded;
        } else if (isTextureKey(key) && unsupported_.insert(std::string(key)).second) {
            warnings_.push_back(path_ + ":" + std::to_string(in.line()) + ": " + std::string(key) +
                                " is not supported; ignored");
        }
        return {};
    }

private:
    std::string color(WordCursor& in, const std::vector<std::string_view>& words) {
        const std::string_view key = words[0];
        if (in.peek() == "spectral" || in.peek() == "xyz")
            in.fail(std::string(key) + " " + std::string(in.peek()) + " is not supported, only R G B");
        const size_t count = in.remaining();
        if (count != 1 && count != 3) in.fail(std::string(key) + " needs 3 numbers (R G B) or 1 (grey)");
        const Spectrum c = in.color();
        if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f) in.fail("negative " + std::string(key));
        if (count != 1) return {};
        // The MTL spec's grey, spelled out for tinyobjloader.
        std::string grey(key);
        for (int i = 0; i < 3; ++i) grey.append(" ").append(words[1]);
        return grey;
    }

    std::string replaced(const WordCursor& in, const std::string& warning, std::string replacement) {
        warnings_.push_back(path_ + ":" + std::to_string(in.line()) + ": " + warning);
        return replacement;
    }

    const std::string& path_;
    std::vector<std::string>& warnings_;
    std::vector<TextureStatement>& textures_;
    std::string material_;
    std::set<std::string> unsupported_;  // texture keys warned about, once per file
};

// The MTL text with every statement checked, for tinyobjloader to parse. (Its line
// numbers do not match the file's: a line is added after each newmtl. Every message
// with a line comes from our checks.)
std::string checkedMtlText(const TextFile& file, std::vector<std::string>& warnings,
                           std::vector<TextureStatement>& textures) {
    std::string out;
    out.reserve(file.text.size());
    std::vector<std::string_view> words;
    LineSplitter lines(file.text);
    std::string_view line;
    MtlChecker checker(file.path, warnings, textures);
    while (lines.next(line)) {
        splitWords(line, words);
        std::string replacement;
        if (!words.empty() && words[0][0] != '#') {
            WordCursor in(file.path, lines.lineNumber(), words, 1);
            replacement = checker.statement(in, words, line);
        }
        out += replacement.empty() ? line : std::string_view(replacement);
        out += '\n';
    }
    return out;
}

Spectrum rgb(const tinyobj::real_t* c) { return {c[0], c[1], c[2]}; }

}  // namespace

bool MtlLibraryReader::operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                                  std::map<std::string, int>* nameToIndex, std::string* warn,
                                  std::string* err) {
    try {
        const std::string path = (std::filesystem::path(baseDir_) / name).string();
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            anyMissing_ = true;
            warnings_.push_back(objPath_ + ": material library " + inQuotes(name) + " not found (" + path +
                                "); its materials become grey diffuse");
            return false;
        }
        const std::string text = checkedMtlText(readTextFile(path, "MTL"), warnings_, textureStatements_);
        std::istringstream in(text);
        tinyobj::LoadMtl(nameToIndex, materials, &in, warn, err);
        return true;
    } catch (...) {
        // Unwinding through the library's frames is best avoided: keep it for later.
        if (!error_) error_ = std::current_exception();
        return false;
    }
}

Material toMaterial(const tinyobj::material_t& mtl, const std::string& objPath,
                    std::vector<std::string>& warnings) {
    const auto warn = [&](const std::string& what) {
        warnings.push_back(objPath + ": material " + inQuotes(mtl.name) + ": " + what);
    };
    Material m;
    m.name = mtl.name;
    m.kd = rgb(mtl.diffuse);
    m.ks = rgb(mtl.specular);
    m.ns = mtl.shininess;
    m.ke = rgb(mtl.emission);
    const bool transparent = mtl.dissolve < 1.0f;  // tinyobjloader folds Tr into dissolve
    const int model = mtl.illum;
    // Only the MTL spec's transparent models are glass: Blender writes Ni 1.45 on every
    // material, so Ni with d < 1 would make any cut-out material glass, and exporters
    // write "Tf 1 1 1" on opaque materials too.
    if (model == 4 || model == 6 || model == 7 || model == 9) {
        // Clear glass, as Mitsuba's importer makes it. In these models Ks is the
        // reflection colour and our glass reflects by Fresnel; Kd on glass would make it
        // milky; and km = Tf would weight the Fresnel reflection as well as the
        // transmission, so Tf 0.1 would render nearly black.
        if (!isBlack(m.kd)) warn("Kd on glass (illum " + std::to_string(model) + ") is dropped; clear glass");
        const Spectrum tf = rgb(mtl.transmittance);
        // Black is tinyobjloader's value when Tf is not given.
        if (!isBlack(tf) && tf != Spectrum(1.0f))
            warn("Tf is ignored: glass has no transmission tint; clear glass");
        m.kd = Spectrum(0.0f);
        m.ks = Spectrum(0.0f);
        m.km = Spectrum(1.0f);
        // Ni defaults to 1 in tinyobjloader, where glass would be invisible.
        if (mtl.ior < 1.0f) warn("Ni " + formatNumber(mtl.ior) + " below 1 on glass; using 1.5");
        m.ior = mtl.ior > 1.0f ? mtl.ior : 1.5f;
        m.roughness = mtl.roughness;  // Pr: rough glass
        if (mtl.unknown_parameter.count(kMetallicSeen) && mtl.metallic > 0.0f)
            warn("Pm on glass (illum " + std::to_string(model) + ") is ignored");
        return m;
    }
    const bool metallicGiven = mtl.unknown_parameter.count(kMetallicSeen) > 0;
    const bool roughnessGiven = mtl.unknown_parameter.count(kRoughnessSeen) > 0;
    if (metallicGiven || (roughnessGiven && model != 3 && model != 5)) {
        // The PBR extension's model is glTF's metallic-roughness: Kd is the base colour.
        if (!isBlack(m.ks)) warn("Ks is ignored by the metallic-roughness model (Pr, Pm): Kd is the base colour");
        if (model == 3 || model == 5) warn("illum " + std::to_string(model) + "'s mirror is replaced by Pm (metallic)");
        m.ks = Spectrum(0.0f);
        m.metallic = mtl.metallic;
        m.roughness = mtl.roughness;
    } else if (model == 5) {
        m.km = isBlack(m.ks) ? Spectrum(1.0f) : m.ks;
        m.ks = Spectrum(0.0f);
    } else if (model == 3) {
        // Ks is the ray-traced reflection colour here: a mirror on top of the diffuse.
        m.km = m.ks;
        m.ks = Spectrum(0.0f);
    } else if (model <= 1 && !isBlack(m.ks)) {
        // illum 0 and 1 have no specular term.
        warn("Ks is ignored under illum " + std::to_string(model) + " (no highlights)");
        m.ks = Spectrum(0.0f);
    }
    if (!m.metallicRoughness()) m.roughness = mtl.roughness;  // Pr on illum 3 or 5: a rough mirror
    if (transparent) warn("partial opacity (d < 1 or Tr > 0) is not supported; rendered opaque");
    // Uniform scaling keeps the hue while restoring kd + ks + km <= 1 per channel.
    const float sum = maxComponent(m.kd + m.ks + m.km);
    if (sum > 1.0f) {
        const float scale = 1.0f / sum;
        m.kd *= scale;
        m.ks *= scale;
        m.km *= scale;
        warn("kd+ks+km reaches " + formatNumber(sum) + " > 1; scaled by " + formatNumber(scale) +
             " to conserve energy");
    }
    return m;
}

}  // namespace rt
