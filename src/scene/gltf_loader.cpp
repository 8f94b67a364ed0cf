#include "scene/gltf_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include "scene/tiny_gltf_config.h"

#include "core/trig.h"
#include "scene/gltf_accessor.h"
#include "scene/gltf_material.h"
#include "scene/image_bytes.h"
#include "scene/input_error.h"
#include "scene/tokens.h"

namespace rt {

namespace {

namespace fs = std::filesystem;

std::string element(const char* array, size_t index) { return std::string(array) + "[" + std::to_string(index) + "]"; }

std::string firstLine(const std::string& text) {
    const std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? "unknown error" : line;
}

// tinygltf's image hook: keeps a data: URI's bytes undecoded for scene/gltf_material.cpp.
// Images in buffer views are read there, after their ranges are checked.
bool keepEncodedImage(tinygltf::Image* image, int, std::string*, std::string*, int, int, const unsigned char* bytes,
                      int size, void*) {
    if (image->bufferView < 0) image->image.assign(bytes, bytes + size);
    return true;
}

tinygltf::Model parse(const std::string& path, std::vector<std::string>& warnings) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) throw InputError(path, 0, "no such file");
    if (st.type() == fs::file_type::directory) throw InputError(path, 0, "is a directory, not a file");
    tinygltf::TinyGLTF reader;
    reader.SetImageLoader(&keepEncodedImage, nullptr);
    tinygltf::Model model;
    std::string error, warning;
    const bool ok = lowerExtension(path) == ".glb" ? reader.LoadBinaryFromFile(&model, &error, &warning, path)
                                                   : reader.LoadASCIIFromFile(&model, &error, &warning, path);
    if (!ok) throw InputError(path, 0, "tinygltf: " + firstLine(error));
    if (!warning.empty()) warnings.push_back(path + ": tinygltf: " + firstLine(warning));
    return model;
}

// Extensions this loader reads, or warns about where they are used.
const std::set<std::string> kKnownExtensions = {"KHR_materials_emissive_strength", "KHR_texture_transform",
                                                "KHR_lights_punctual"};

void checkExtensions(const tinygltf::Model& model, const std::string& path, std::vector<std::string>& warnings) {
    for (const std::string& e : model.extensionsRequired)
        if (e != "KHR_materials_emissive_strength")
            throw InputError(path, 0, "requires extension " + e + ", which is not supported");
    for (const std::string& e : model.extensionsUsed) {
        if (!kKnownExtensions.count(e))
            warnings.push_back(path + ": extension " + e + " is not supported; ignored");
    }
    if (!model.skins.empty()) warnings.push_back(path + ": skins are not supported; meshes are in their bind pose");
    if (!model.animations.empty()) warnings.push_back(path + ": animations are not supported; ignored");
}

glm::dmat4 localTransform(const tinygltf::Node& node, const std::string& where) {
    const auto finite = [&](const std::vector<double>& v, size_t n, const char* name) {
        if (v.empty()) return false;
        if (v.size() != n) throw InputError(where + ": " + name + " must have " + std::to_string(n) + " numbers");
        for (const double x : v)
            if (!std::isfinite(x)) throw InputError(where + ": " + name + " is not finite");
        return true;
    };
    if (finite(node.matrix, 16, "matrix")) {
        if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty())
            throw InputError(where + ": has both a matrix and translation, rotation or scale");
        return glm::make_mat4(node.matrix.data());  // column-major, as glTF stores it
    }
    glm::dmat4 m(1.0);
    if (finite(node.translation, 3, "translation"))
        m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (finite(node.rotation, 4, "rotation")) {
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        const double length = glm::length(q);
        if (!(length > 0.0)) throw InputError(where + ": rotation is a zero quaternion");
        m = m * glm::mat4_cast(q / length);
    }
    if (finite(node.scale, 3, "scale")) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

// Walks the default scene's node forest and appends what its nodes hold.
class GltfReader {
public:
    GltfReader(const tinygltf::Model& model, const std::string& path, Scene& scene, std::vector<std::string>& warnings,
               const ObjOptions& options)
        : model_(model), path_(path), scene_(scene), warnings_(warnings), options_(options),
          materials_(model, path, scene, warnings, options.material) {}

    void read() {
        if (model_.scenes.empty()) throw InputError("the file has no scenes");
        const int sceneIndex = model_.defaultScene < 0 ? 0 : model_.defaultScene;
        if (size_t(sceneIndex) >= model_.scenes.size())
            throw InputError("scene " + std::to_string(sceneIndex) + " out of range (the file has " +
                             std::to_string(model_.scenes.size()) + ")");
        const std::vector<int> parents = parentsOf();
        struct Pending {
            int node;
            glm::dmat4 parent;
        };
        std::vector<Pending> stack;
        const std::vector<int>& roots = model_.scenes[size_t(sceneIndex)].nodes;
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
            const std::string where = element("scenes", size_t(sceneIndex)) + ".nodes";
            if (*it < 0 || size_t(*it) >= model_.nodes.size())
                throw InputError(where + ": node " + std::to_string(*it) + " out of range");
            if (parents[size_t(*it)] >= 0)
                throw InputError(where + ": node " + std::to_string(*it) + " is a child of nodes[" +
                                 std::to_string(parents[size_t(*it)]) + "], not a root");
            stack.push_back({*it, glm::dmat4(options_.transform)});
        }
        // Depth first in file order; every node has at most one parent, so each is met once.
        std::vector<bool> seen(model_.nodes.size(), false);
        while (!stack.empty()) {
            const Pending p = stack.back();
            stack.pop_back();
            if (seen[size_t(p.node)]) throw InputError(element("nodes", size_t(p.node)) + ": is listed twice in the scene");
            seen[size_t(p.node)] = true;
            const tinygltf::Node& node = model_.nodes[size_t(p.node)];
            const std::string where = element("nodes", size_t(p.node));
            const glm::dmat4 world = p.parent * localTransform(node, where);
            if (node.mesh >= 0) mesh(node.mesh, world, where);
            if (node.camera >= 0) camera(node.camera, world, where);
            const auto light = node.extensions.find("KHR_lights_punctual");
            if (light != node.extensions.end()) punctualLight(light->second, world, where);
            for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, world});
        }
    }

    std::optional<Camera> takeCamera() { return camera_; }

private:
    // Each node's parent (-1: none); checks children are in range and have one parent.
    std::vector<int> parentsOf() const {
        std::vector<int> parent(model_.nodes.size(), -1);
        for (size_t i = 0; i < model_.nodes.size(); ++i)
            for (const int child : model_.nodes[i].children) {
                if (child < 0 || size_t(child) >= model_.nodes.size())
                    throw InputError(element("nodes", i) + ": child " + std::to_string(child) + " out of range");
                if (parent[size_t(child)] >= 0 || size_t(child) == i)
                    throw InputError(element("nodes", i) + ": child " + std::to_string(child) +
                                     " already has a parent (the nodes must form trees)");
                parent[size_t(child)] = int(i);
            }
        return parent;
    }

    void warnOnce(const std::string& what) {
        if (warned_.insert(what).second) warnings_.push_back(path_ + ": " + what);
    }

    void mesh(int index, const glm::dmat4& world, const std::string& nodeWhere) {
        if (size_t(index) >= model_.meshes.size())
            throw InputError(nodeWhere + ": mesh " + std::to_string(index) + " out of range (the file has " +
                             std::to_string(model_.meshes.size()) + ")");
        const glm::mat4 transform(world);
        const float det = glm::determinant(glm::mat3(transform));
        if (det == 0.0f || !std::isfinite(det)) throw InputError(nodeWhere + ": the transform is singular");
        const tinygltf::Mesh& m = model_.meshes[size_t(index)];
        if (!m.weights.empty()) warnOnce("morph targets are not supported; meshes are in their base shape");
        for (size_t p = 0; p < m.primitives.size(); ++p)
            primitive(m.primitives[p], transform, det < 0.0f,
                      element("meshes", size_t(index)) + "." + element("primitives", p));
    }

    void primitive(const tinygltf::Primitive& prim, const glm::mat4& transform, bool mirrored, const std::string& where) {
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES) {
            warnOnce("primitives of mode " + std::to_string(mode) + " (not TRIANGLES, 4) are skipped");
            return;
        }
        const auto attribute = [&](const char* name) {
            const auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        if (attribute("POSITION") < 0) throw InputError(where + ": no POSITION attribute");
        if (!prim.targets.empty()) warnOnce("morph targets are not supported; meshes are in their base shape");
        if (prim.material < -1 || prim.material >= int(model_.materials.size()))
            throw InputError(where + ": material " + std::to_string(prim.material) + " out of range (the file has " +
                             std::to_string(model_.materials.size()) + ")");
        const GltfMaterial material = materials_(prim.material);
        if (material.hidden) {
            warnOnce("primitives whose alphaMode MASK material has a constant alpha below 0.5 are all cut out; skipped");
            return;
        }
        const std::vector<Vec3> positions = readVec3Accessor(model_, attribute("POSITION"), where + ".POSITION");
        const size_t n = positions.size();
        std::vector<Vec3> normals;
        if (attribute("NORMAL") >= 0) normals = readVec3Accessor(model_, attribute("NORMAL"), where + ".NORMAL");
        std::vector<Vec2> uvs;
        if (material.textured) {
            if (attribute("TEXCOORD_0") >= 0) uvs = readUvAccessor(model_, attribute("TEXCOORD_0"), where + ".TEXCOORD_0");
            else warnOnce("a textured material's primitive has no TEXCOORD_0; its textures are read at uv 0");
        }
        if (!normals.empty() && normals.size() != n)
            throw InputError(where + ": NORMAL has " + std::to_string(normals.size()) + " elements, POSITION " +
                             std::to_string(n));
        if (!uvs.empty() && uvs.size() != n)
            throw InputError(where + ": TEXCOORD_0 has " + std::to_string(uvs.size()) + " elements, POSITION " +
                             std::to_string(n));
        std::vector<uint32_t> indices;
        if (prim.indices >= 0) {
            indices = readIndexAccessor(model_, prim.indices, where + ".indices", n);
        } else {
            indices.resize(n);
            for (size_t i = 0; i < n; ++i) indices[i] = uint32_t(i);
        }
        if (indices.size() % 3 != 0)
            throw InputError(where + ": " + std::to_string(indices.size()) + " vertices are not whole triangles");

        const auto vertexBase = uint32_t(scene_.positions.size());
        for (const Vec3& p : positions) scene_.positions.emplace_back(transform * glm::vec4(p, 1.0f));
        const auto normalBase = uint32_t(scene_.normals.size());
        std::vector<bool> usable;
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(transform)));
        for (const Vec3& normal : normals) {
            const Vec3 v = normalMatrix * normal;
            const float length = glm::length(v);
            usable.push_back(length > 0.0f && std::isfinite(length));
            scene_.normals.push_back(packNormal(usable.back() ? v / length : Vec3(0.0f, 0.0f, 1.0f)));
        }
        const auto uvBase = uint32_t(scene_.uvs.size());
        // glTF's v runs down the image from its top; ours up from its bottom.
        for (const Vec2& uv : uvs) scene_.uvs.emplace_back(uv.x, 1.0f - uv.y);

        for (size_t t = 0; t < indices.size(); t += 3) {
            Triangle tri;
            tri.material = material.index;
            NormalIndices nIdx = kFlatNormals;
            UvIndices uvIdx = kNoUvs;
            bool haveNormals = !normals.empty();
            for (size_t j = 0; j < 3; ++j) {
                const uint32_t i = indices[t + j];
                tri.v[j] = vertexBase + i;
                if (!normals.empty()) {
                    nIdx[j] = normalBase + i;
                    haveNormals = haveNormals && usable[i];
                }
                if (!uvs.empty()) uvIdx[j] = uvBase + i;
            }
            if (!haveNormals) nIdx = kFlatNormals;
            if (mirrored) {
                std::swap(tri.v[1], tri.v[2]);
                std::swap(nIdx[1], nIdx[2]);
                std::swap(uvIdx[1], uvIdx[2]);
            }
            scene_.addTriangle(tri, nIdx, uvIdx);
        }
    }

    void camera(int index, const glm::dmat4& world, const std::string& nodeWhere) {
        if (size_t(index) >= model_.cameras.size())
            throw InputError(nodeWhere + ": camera " + std::to_string(index) + " out of range (the file has " +
                             std::to_string(model_.cameras.size()) + ")");
        if (camera_) return;
        const tinygltf::Camera& c = model_.cameras[size_t(index)];
        const std::string where = element("cameras", size_t(index));
        if (c.type != "perspective") {
            warnOnce("cameras of type " + c.type + " are not supported; ignored");
            return;
        }
        const tinygltf::PerspectiveCamera& p = c.perspective;
        if (!(p.yfov > 0.0 && p.yfov < double(kPi))) throw InputError(where + ": yfov must be in (0, pi) radians");
        if (!(p.aspectRatio >= 0.0 && p.aspectRatio <= 1.0e4))
            throw InputError(where + ": aspectRatio must be a number in (0, 10000]");
        Camera cam = scene_.camera;
        const glm::mat4 m(world);
        cam.eye = Vec3(m * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
        cam.forward = glm::mat3(m) * Vec3(0.0f, 0.0f, -1.0f);
        cam.up = glm::mat3(m) * Vec3(0.0f, 1.0f, 0.0f);
        if (!isFinite(cam.eye) || !(glm::length(cam.forward) > 0.0f) || !(glm::length(glm::cross(cam.forward, cam.up)) > 0.0f))
            throw InputError(nodeWhere + ": the camera's transform is singular");
        cam.vfovDegrees = float(p.yfov * 180.0 / double(kPi));
        if (p.aspectRatio > 0.0) cam.width = std::max(1, int(std::lround(double(cam.height) * p.aspectRatio)));
        camera_ = cam;
    }

    // KHR_lights_punctual: a point light at the node's origin of intensity color x intensity
    // (candela: W/sr-like), or a directional one down the node's -z of irradiance color x
    // intensity (lux: W/m^2-like); a spot light is read as a point light.
    void punctualLight(const tinygltf::Value& ext, const glm::dmat4& world, const std::string& nodeWhere) {
        const int index = ext.Has("light") && ext.Get("light").IsInt() ? ext.Get("light").GetNumberAsInt() : -1;
        if (index < 0 || size_t(index) >= model_.lights.size())
            throw InputError(nodeWhere + ": KHR_lights_punctual light " + std::to_string(index) +
                             " out of range (the file has " + std::to_string(model_.lights.size()) + ")");
        const tinygltf::Light& l = model_.lights[size_t(index)];
        const std::string where = "KHR_lights_punctual.lights[" + std::to_string(index) + "]";
        const std::vector<double> colour = l.color.empty() ? std::vector<double>(3, 1.0) : l.color;
        if (colour.size() != 3 || !(colour[0] >= 0.0 && colour[1] >= 0.0 && colour[2] >= 0.0 && colour[0] <= 1.0 &&
                                    colour[1] <= 1.0 && colour[2] <= 1.0))
            throw InputError(where + ": color must be 3 numbers in [0, 1]");
        if (!(l.intensity >= 0.0 && l.intensity <= 3.0e38))
            throw InputError(where + ": intensity must be a finite number >= 0");
        if (l.range > 0.0) warnOnce("light ranges are not supported; lights fall off with the inverse square only");
        const Spectrum power = float(l.intensity) * Spectrum(float(colour[0]), float(colour[1]), float(colour[2]));
        if (isBlack(power)) return;
        const glm::mat4 m(world);
        if (l.type == "directional") {
            DirectionalLight d;
            d.direction = glm::mat3(m) * Vec3(0.0f, 0.0f, -1.0f);
            const float length = glm::length(d.direction);
            if (!(length > 0.0f) || !std::isfinite(length)) throw InputError(nodeWhere + ": the light's transform is singular");
            d.direction /= length;
            d.irradiance = power;
            scene_.directionalLights.push_back(d);
            return;
        }
        if (l.type == "spot") warnOnce("spot lights are read as point lights (their cone is not supported)");
        else if (l.type != "point") throw InputError(where + ": type " + inQuotes(l.type) + " is not point, spot or directional");
        PointLight p;
        p.position = Vec3(m * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
        if (!isFinite(p.position)) throw InputError(nodeWhere + ": the light's position is not finite");
        p.intensity = power;
        scene_.pointLights.push_back(p);
    }

    const tinygltf::Model& model_;
    const std::string& path_;
    Scene& scene_;
    std::vector<std::string>& warnings_;
    const ObjOptions& options_;
    GltfMaterials materials_;
    std::optional<Camera> camera_;
    std::set<std::string> warned_;
};

}  // namespace

bool isGltfPath(const std::string& path) {
    const std::string ext = lowerExtension(path);
    return ext == ".gltf" || ext == ".glb";
}

std::optional<Camera> loadGltf(const std::string& path, Scene& scene, std::vector<std::string>& warnings,
                               const ObjOptions& options) {
    const tinygltf::Model model = parse(path, warnings);
    checkExtensions(model, path, warnings);
    const size_t before = scene.triangles.size() + scene.degenerateSkipped;
    GltfReader reader(model, path, scene, warnings, options);
    try {
        reader.read();
    } catch (const InputError& e) {
        throw InputError(path, 0, e.what());
    }
    if (scene.triangles.size() + scene.degenerateSkipped == before) throw InputError(path, 0, "no triangles");
    // Normals no triangle refers to are not kept (a flat-shaded mesh stores none).
    if (!scene.smoothShaded()) {
        scene.normals.clear();
        scene.normals.shrink_to_fit();
    }
    return reader.takeCamera();
}

}  // namespace rt
