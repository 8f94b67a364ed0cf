// MTL material libraries: read for tinyobjloader after our own checks, and mapped to
// the renderer's material model (scene.h).
#pragma once
#include <exception>
#include <string>
#include <vector>

#include <tiny_obj_loader.h>

#include "scene/scene.h"

namespace rt {

// Where an MTL file names a texture map that the renderer reads (map_Kd, map_Ks, map_Ns,
// map_Ke, map_d, norm, bump, map_Pr, map_Pm), for the loader's messages and to find the
// file (relative to the MTL's folder).
struct TextureStatement {
    std::string material;  // the newmtl it belongs to
    std::string key;       // "map_Kd", ...
    std::string mtlPath;
    int line = 0;
};

// What tinyobjloader calls for each `mtllib` file. A missing library is not an error
// (the OBJ still renders, grey); a library that exists but is not a readable text MTL
// file, or holds a malformed or non-finite number, is; a harmless out-of-range value
// (Ni <= 0, illum beyond 0 to 10, Ns < 0, d or Tr outside [0, 1]) is a warning. Since
// the call comes from inside the library, such an error is kept and rethrown by
// rethrowError().
class MtlLibraryReader final : public tinyobj::MaterialReader {
public:
    // baseDir: the OBJ's folder, which `mtllib` names are relative to.
    MtlLibraryReader(std::string objPath, std::string baseDir, std::vector<std::string>& warnings)
        : objPath_(std::move(objPath)), baseDir_(std::move(baseDir)), warnings_(warnings) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* nameToIndex, std::string* warn, std::string* err) override;

    void rethrowError() const {
        if (error_) std::rethrow_exception(error_);
    }
    bool anyMissing() const { return anyMissing_; }
    const std::vector<TextureStatement>& textureStatements() const { return textureStatements_; }

private:
    std::string objPath_;
    std::string baseDir_;
    std::vector<std::string>& warnings_;
    std::exception_ptr error_;
    bool anyMissing_ = false;
    std::vector<TextureStatement> textureStatements_;
};

// Maps one MTL material onto kd/ks/km/ior/ke (see the table in scenes/README.md):
// Kd -> kd; Ks, Ns -> Phong ks, ns (not under illum 0 and 1); Ke -> ke; illum 3 ->
// km = Ks on top of kd; illum 5 -> mirror (km = Ks, or 1); illum 4/6/7/9 -> clear glass
// (ior = Ni, or 1.5; km = 1; Kd and Tf dropped). Components over 1 in sum are scaled
// down. Warnings name objPath.
Material toMaterial(const tinyobj::material_t& mtl, const std::string& objPath,
                    std::vector<std::string>& warnings);

}  // namespace rt
