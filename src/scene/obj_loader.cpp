#include "scene/obj_loader.h"

#include <filesystem>
#include <istream>
#include <set>
#include <streambuf>

#include <tiny_obj_loader.h>

#include "scene/input_error.h"
#include "scene/mtl_loader.h"
#include "scene/mtl_textures.h"
#include "scene/obj_scan.h"
#include "scene/tokens.h"
#include "scene/triangulate.h"

namespace rt {

namespace {

// Lets tinyobjloader read the text we already hold and checked, without a copy.
class MemoryBuffer : public std::streambuf {
public:
    explicit MemoryBuffer(std::string& text) { setg(text.data(), text.data(), text.data() + text.size()); }
};

// Scene material indices for the OBJ's material ids, made only for ids in use.
class MaterialTable {
public:
    MaterialTable(Scene& scene, const std::vector<tinyobj::material_t>& mtl,
                  const std::vector<TextureStatement>& textureStatements, const std::string& objPath,
                  std::vector<std::string>& warnings, std::optional<uint32_t> override)
        : scene_(scene), mtl_(mtl), textureStatements_(textureStatements), objPath_(objPath), warnings_(warnings),
          override_(override), index_(mtl.size(), kNone) {}

    uint32_t operator()(int id) {
        if (override_) return *override_;
        if (id < 0 || size_t(id) >= mtl_.size()) {
            if (default_ == kNone) {
                Material grey;
                grey.name = "default-grey";
                grey.kd = Spectrum(0.5f);
                default_ = scene_.addMaterial(grey);
            }
            return default_;
        }
        uint32_t& index = index_[size_t(id)];
        if (index == kNone) {
            const tinyobj::material_t& mtl = mtl_[size_t(id)];
            Material m = toMaterial(mtl, objPath_, warnings_);
            attachTextures(mtl, textureStatements_, scene_, m, warnings_);
            index = scene_.addMaterial(m);
        }
        return index;
    }

private:
    static constexpr uint32_t kNone = 0xffffffffu;
    Scene& scene_;
    const std::vector<tinyobj::material_t>& mtl_;
    const std::vector<TextureStatement>& textureStatements_;
    const std::string& objPath_;
    std::vector<std::string>& warnings_;
    std::optional<uint32_t> override_;
    std::vector<uint32_t> index_;
    uint32_t default_ = kNone;
};

// Appends the positions and the unit normals; returns which normals are usable. A zero
// normal (or one the transform turns to zero or overflows) names no direction: the
// triangles that use it are shaded with their geometric normal.
std::vector<bool> appendVertices(const tinyobj::attrib_t& attrib, const glm::mat4& transform, Scene& scene) {
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(transform)));
    for (size_t i = 0; i + 2 < attrib.vertices.size(); i += 3) {
        const glm::vec4 p(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2], 1.0f);
        scene.positions.emplace_back(transform * p);
    }
    std::vector<bool> usable;
    for (size_t i = 0; i + 2 < attrib.normals.size(); i += 3) {
        const Vec3 n = normalMatrix * Vec3(attrib.normals[i], attrib.normals[i + 1], attrib.normals[i + 2]);
        const float length = glm::length(n);
        usable.push_back(length > 0.0f && std::isfinite(length));
        scene.normals.push_back(packNormal(usable.back() ? n / length : Vec3(0.0f, 0.0f, 1.0f)));
    }
    return usable;
}

// Appends the file's texture coordinates; returns the index of the first.
uint32_t appendUvs(const tinyobj::attrib_t& attrib, Scene& scene) {
    const auto base = uint32_t(scene.uvs.size());
    for (size_t i = 0; i + 1 < attrib.texcoords.size(); i += 2)
        scene.uvs.emplace_back(attrib.texcoords[i], attrib.texcoords[i + 1]);
    return base;
}

void warnUnknownMaterials(const ObjScan& scan, const std::vector<tinyobj::material_t>& mtl,
                          const std::string& path, std::vector<std::string>& warnings) {
    std::set<std::string> defined;
    for (const tinyobj::material_t& m : mtl) defined.insert(m.name);
    for (const auto& [name, line] : scan.materialUses)
        if (!defined.count(name))
            warnings.push_back(path + ":" + std::to_string(line) + ": material " + inQuotes(name) +
                               " is in no material library; using grey diffuse");
}

std::string untriangulable(size_t size) {
    const std::string face = "a face of " + std::to_string(size) + " vertices";
    if (size > kMaxEarClipVertices)
        return face + " must be convex (over " + std::to_string(kMaxEarClipVertices) + " vertices), and is not";
    return face + " is too tangled to triangulate";
}

// Whether the triangle's winding (its geometric normal) points against its vertex
// normals. The normals then decide the front side, as in pbrt and Mitsuba: it is
// the side emission leaves from and glass is entered from.
bool windingAgainstNormals(const Scene& scene, const Triangle& tri, const NormalIndices& n) {
    const Vec3& p0 = scene.positions[tri.v[0]];
    const Vec3 ng = glm::cross(scene.positions[tri.v[1]] - p0, scene.positions[tri.v[2]] - p0);
    const Vec3 sum = unpackNormal(scene.normals[n[0]]) + unpackNormal(scene.normals[n[1]]) +
                     unpackNormal(scene.normals[n[2]]);
    return glm::dot(ng, sum) < 0.0f;
}

[[noreturn]] void failDisagreement(const std::string& path) {
    throw InputError(path, 0, "tinyobjloader read other faces than the pre-scan found");
}

}  // namespace

void loadObj(const std::string& path, Scene& scene, std::vector<std::string>& warnings,
             const ObjOptions& options) {
    TextFile file = readTextFile(path, "OBJ");
    const ObjScan scan = scanObj(file, warnings);
    const float det = glm::determinant(glm::mat3(options.transform));
    if (det == 0.0f || !std::isfinite(det)) throw InputError(path, 0, "the mesh transform is singular");

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> mtl;
    std::string tinyWarnings, tinyErrors;  // ours are better: the scan has line numbers
    MemoryBuffer buffer(file.text);
    std::istream stream(&buffer);
    MtlLibraryReader reader(path, std::filesystem::path(path).parent_path().string(), warnings);
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &mtl, &tinyWarnings, &tinyErrors, &stream,
                                     options.material ? nullptr : &reader, /*triangulate=*/false);
    reader.rethrowError();
    if (!ok) throw InputError(path, 0, "tinyobjloader: " + tinyErrors.substr(0, tinyErrors.find('\n')));
    if (!options.material && !reader.anyMissing()) warnUnknownMaterials(scan, mtl, path, warnings);

    const auto vertexBase = uint32_t(scene.positions.size());
    const auto normalBase = uint32_t(scene.normals.size());
    const std::vector<bool> usableNormal = appendVertices(attrib, options.transform, scene);
    MaterialTable materialOf(scene, mtl, reader.textureStatements(), path, warnings, options.material);
    // The file's texture coordinates go into the scene with its first textured triangle.
    uint32_t uvBase = kNoUv;
    bool warnedNoUvs = false;
    const bool mirrored = det < 0.0f;
    size_t turned = 0;  // triangles whose winding was turned to follow their normals

    // tinyobjloader keeps faces in file order but their sizes only modulo 256, so the
    // face boundaries come from the scan.
    size_t face = 0;
    std::vector<Vec3> polygon;
    std::vector<std::array<uint32_t, 3>> corners;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& mesh = shape.mesh;
        size_t first = 0;
        for (const int materialId : mesh.material_ids) {
            if (face >= scan.faceSizes.size()) failDisagreement(path);
            const size_t size = scan.faceSizes[face];
            if (first + size > mesh.indices.size()) failDisagreement(path);
            const tinyobj::index_t* idx = &mesh.indices[first];
            polygon.clear();
            for (size_t k = 0; k < size; ++k)
                polygon.push_back(scene.positions[vertexBase + uint32_t(idx[k].vertex_index)]);
            corners.clear();
            if (!triangulatePolygon(polygon, corners))
                throw InputError(path, scan.faceLines[face], untriangulable(size));
            Triangle tri;
            tri.material = materialOf(materialId);
            const bool textured = scene.materials[tri.material].textures.any();
            if (textured && uvBase == kNoUv) uvBase = appendUvs(attrib, scene);
            for (const std::array<uint32_t, 3>& c : corners) {
                bool haveNormals = true;
                NormalIndices n;
                UvIndices uv = kNoUvs;
                for (int j = 0; j < 3; ++j) {
                    const tinyobj::index_t& corner = idx[c[size_t(j)]];
                    tri.v[size_t(j)] = vertexBase + uint32_t(corner.vertex_index);
                    if (textured && corner.texcoord_index >= 0) uv[size_t(j)] = uvBase + uint32_t(corner.texcoord_index);
                    n[size_t(j)] = normalBase + uint32_t(corner.normal_index);
                    if (corner.normal_index >= int(usableNormal.size())) failDisagreement(path);
                    haveNormals = haveNormals && corner.normal_index >= 0 && usableNormal[size_t(corner.normal_index)];
                }
                if (!haveNormals) n = kFlatNormals;
                // A corner without vt leaves the triangle without uvs (uv 0 everywhere).
                if (uv[0] == kNoUv || uv[1] == kNoUv || uv[2] == kNoUv) {
                    if (textured && !warnedNoUvs) {
                        warnedNoUvs = true;
                        warnings.push_back(path + ":" + std::to_string(scan.faceLines[face]) +
                                           ": a face of a textured material has no texture coordinates (vt); "
                                           "its textures are read at uv 0");
                    }
                    uv = kNoUvs;
                }
                if (mirrored) {
                    std::swap(tri.v[1], tri.v[2]);
                    std::swap(n[1], n[2]);
                    std::swap(uv[1], uv[2]);
                }
                if (haveNormals && windingAgainstNormals(scene, tri, n)) {
                    std::swap(tri.v[1], tri.v[2]);
                    std::swap(n[1], n[2]);
                    std::swap(uv[1], uv[2]);
                    ++turned;
                }
                scene.addTriangle(tri, n, uv);
            }
            first += size;
            ++face;
        }
        if (first != mesh.indices.size()) failDisagreement(path);
    }
    if (face != scan.faceSizes.size()) failDisagreement(path);
    if (turned > 0)
        warnings.push_back(path + ": " + std::to_string(turned) +
                           " triangles wound against their vertex normals; front sides follow the normals");
    // Normals no face refers to are not kept (a flat-shaded mesh stores none).
    if (!scene.smoothShaded()) {
        scene.normals.clear();
        scene.normals.shrink_to_fit();
    }
}

}  // namespace rt
