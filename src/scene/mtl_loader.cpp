#include "scene/mtl_loader.h"

#include <filesystem>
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

float singleNumber(WordCursor& in) {
    const float x = in.number();
    in.expectEnd();
    return x;
}

// Checks one statement we map (tinyobjloader reads a bad number as 0 and "Kd 0.5" as
// red). Returns the line to hand on in its place, or an empty string for as is.
std::string checkStatement(WordCursor& in, const std::vector<std::string_view>& words, bool& texturesSeen) {
    const std::string_view key = words[0];
    if (key == "newmtl") {
        in.word("material name after newmtl");
    } else if (isColorKey(key)) {
        if (in.peek() == "spectral" || in.peek() == "xyz")
            in.fail(std::string(key) + " " + std::string(in.peek()) + " is not supported, only R G B");
        const size_t count = in.remaining();
        if (count != 1 && count != 3) in.fail(std::string(key) + " needs 3 numbers (R G B) or 1 (grey)");
        const Spectrum c = in.color();
        if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f) in.fail("negative " + std::string(key));
        if (count == 1) {
            // The MTL spec's grey, spelled out for tinyobjloader.
            std::string grey(key);
            for (int i = 0; i < 3; ++i) grey.append(" ").append(words[1]);
            return grey;
        }
    } else if (key == "Ns") {
        if (singleNumber(in) < 0.0f) in.fail("Ns must be >= 0");
    } else if (key == "Ni") {
        if (!(singleNumber(in) > 0.0f)) in.fail("Ni must be > 0");
    } else if (key == "d" || key == "Tr") {
        const float x = singleNumber(in);
        if (x < 0.0f || x > 1.0f) in.fail(std::string(key) + " must be in [0, 1]");
    } else if (key == "illum") {
        const long long model = in.integer();
        in.expectEnd();
        if (model < 0 || model > 10) in.fail("illum must be 0 to 10");
    } else if (isTextureKey(key)) {
        texturesSeen = true;
    }
    return {};
}

// The MTL text with every statement checked, for tinyobjloader to parse. Line
// numbers are kept.
std::string checkedMtlText(const TextFile& file, std::vector<std::string>& warnings) {
    std::string out;
    out.reserve(file.text.size());
    std::vector<std::string_view> words;
    LineSplitter lines(file.text);
    std::string_view line;
    bool texturesSeen = false;
    while (lines.next(line)) {
        splitWords(line, words);
        std::string replacement;
        if (!words.empty() && words[0][0] != '#') {
            WordCursor in(file.path, lines.lineNumber(), words, 1);
            replacement = checkStatement(in, words, texturesSeen);
        }
        out += replacement.empty() ? line : std::string_view(replacement);
        out += '\n';
    }
    if (texturesSeen) warnings.push_back(file.path + ": texture maps are not supported; ignored");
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
        const std::string text = checkedMtlText(readTextFile(path, "MTL"), warnings_);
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
    // The MTL spec's transparent models; Tf alone decides nothing, as exporters write
    // "Tf 1 1 1" on opaque materials too.
    const bool glass = model == 4 || model == 6 || model == 7 || model == 9 || (mtl.ior > 1.0f && transparent);
    if (glass) {
        const Spectrum tf = rgb(mtl.transmittance);
        m.km = isBlack(tf) ? Spectrum(1.0f) : tf;
        // In illum 4-9 Ks is the reflection colour; our glass reflects by Fresnel on km.
        m.ks = Spectrum(0.0f);
        // Ni defaults to 1 in tinyobjloader, where glass would be invisible.
        if (mtl.ior < 1.0f) warn("Ni " + formatNumber(mtl.ior) + " below 1 on glass; using 1.5");
        m.ior = mtl.ior > 1.0f ? mtl.ior : 1.5f;
    } else if (model == 5) {
        m.km = isBlack(m.ks) ? Spectrum(1.0f) : m.ks;
        m.ks = Spectrum(0.0f);
    } else if (transparent) {
        warn("partial opacity (d < 1 or Tr > 0) is not supported; rendered opaque");
    }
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
