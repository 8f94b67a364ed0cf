#include "scene/scene.h"

namespace rt {

bool Scene::addTriangle(const Triangle& tri, const NormalIndices& normalIndices, const UvIndices& uvIndices) {
    const Vec3& a = positions[tri.v[0]];
    const Vec3& b = positions[tri.v[1]];
    const Vec3& c = positions[tri.v[2]];
    const Vec3 cross = glm::cross(b - a, c - a);
    const float area2 = glm::length(cross);
    if (!(area2 > 0.0f) || !std::isfinite(area2)) {
        ++degenerateSkipped;
        return false;
    }
    if (normalIndices != kFlatNormals || smoothShaded()) {
        triangleNormals.resize(triangles.size(), kFlatNormals);  // the flat ones so far
        triangleNormals.push_back(normalIndices);
    }
    if (uvIndices != kNoUvs || !triangleUvs.empty()) {
        triangleUvs.resize(triangles.size(), kNoUvs);  // those without uvs so far
        triangleUvs.push_back(uvIndices);
    }
    triangles.push_back(tri);
    return true;
}

namespace {

template <class T>
size_t arrayBytes(const std::vector<T>& v) { return v.capacity() * sizeof(T); }

}  // namespace

SceneBytes sceneBytes(const Scene& s) {
    SceneBytes b;
    b.geometry = arrayBytes(s.positions) + arrayBytes(s.triangles) + arrayBytes(s.spheres) +
                 arrayBytes(s.pointLights) + arrayBytes(s.directionalLights);
    b.normals = arrayBytes(s.normals) + arrayBytes(s.triangleNormals);
    b.geometry += arrayBytes(s.prototypes) + arrayBytes(s.instances);
    for (const std::shared_ptr<const Scene>& prototype : s.prototypes) {
        const SceneBytes p = sceneBytes(*prototype);
        b.geometry += sizeof(Scene) + p.geometry;
        b.normals += p.normals;
        b.textures += p.textures;  // their uvs (the images are the scene's)
    }
    b.materials = arrayBytes(s.materials);
    for (const Material& m : s.materials) b.materials += m.name.capacity();
    b.environment = s.environment.bytes();
    b.textures += arrayBytes(s.uvs) + arrayBytes(s.triangleUvs) + arrayBytes(s.textures);
    for (const Texture& t : s.textures) b.textures += t.bytes();
    return b;
}

void Scene::indexNormalsByVertex() {
    if (triangleNormals.empty()) return;
    // Each vertex's normal index, or kFlat where flat triangles use it.
    constexpr uint32_t kUnused = kNoNormal, kFlat = kNoNormal - 1;
    std::vector<uint32_t> normalOf(positions.size(), kUnused);
    for (size_t t = 0; t < triangles.size(); ++t)
        for (size_t j = 0; j < 3; ++j) {
            const uint32_t n = triangleNormals[t][j] == kNoNormal ? kFlat : triangleNormals[t][j];
            uint32_t& mine = normalOf[triangles[t].v[j]];
            if (mine != kUnused && mine != n && (mine == kFlat || n == kFlat || !(normals[mine] == normals[n])))
                return;  // two normals, or a normal and none, at one vertex
            mine = n;
        }
    const size_t bytesNow = normals.size() * sizeof(PackedNormal) + triangleNormals.size() * sizeof(NormalIndices);
    if (positions.size() * sizeof(PackedNormal) >= bytesNow) return;
    std::vector<PackedNormal> byVertex(positions.size(), kNoPackedNormal);
    for (size_t v = 0; v < positions.size(); ++v)
        if (normalOf[v] < kFlat) byVertex[v] = normals[normalOf[v]];
    normals = std::move(byVertex);
    triangleNormals = {};
    normalsByVertex = true;
}

uint32_t Scene::findTexture(const std::string& path, TextureUse use) const {
    for (size_t i = 0; i < textures.size(); ++i)
        if (textures[i].path() == path && textures[i].use() == use) return uint32_t(i);
    return kNoTexture;
}

void Scene::indexUvsByVertex() {
    if (triangleUvs.empty()) return;
    std::vector<uint32_t> uvOf(positions.size(), kNoUv);
    for (size_t t = 0; t < triangleUvs.size(); ++t) {
        if (triangleUvs[t] == kNoUvs) {
            if (materials[triangles[t].material].textures.any()) return;  // reads uv 0, not its vertices'
            continue;
        }
        for (size_t j = 0; j < 3; ++j) {
            const uint32_t n = triangleUvs[t][j];
            uint32_t& mine = uvOf[triangles[t].v[j]];
            if (mine != kNoUv && mine != n && uvs[mine] != uvs[n]) return;  // two uvs at one vertex
            mine = n;
        }
    }
    if (positions.size() * sizeof(Vec2) >= uvs.size() * sizeof(Vec2) + triangleUvs.size() * sizeof(UvIndices)) return;
    std::vector<Vec2> byVertex(positions.size(), Vec2(0.0f));
    for (size_t v = 0; v < positions.size(); ++v)
        if (uvOf[v] != kNoUv) byVertex[v] = uvs[uvOf[v]];
    uvs = std::move(byVertex);
    triangleUvs = {};
    uvsByVertex = true;
}

void Scene::shrinkToFit() {
    materials.shrink_to_fit();
    positions.shrink_to_fit();
    normals.shrink_to_fit();
    triangles.shrink_to_fit();
    triangleNormals.shrink_to_fit();
    uvs.shrink_to_fit();
    triangleUvs.shrink_to_fit();
    spheres.shrink_to_fit();
    pointLights.shrink_to_fit();
    directionalLights.shrink_to_fit();
}

uint32_t Scene::addMaterial(const Material& m) {
    materials.push_back(m);
    return static_cast<uint32_t>(materials.size() - 1);
}

}  // namespace rt
