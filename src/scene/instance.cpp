#include "scene/instance.h"

#include <cassert>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace rt {

Affine Affine::fromMatrix(const glm::mat4& m) {
    Affine a;
    a.linear = glm::mat3(m);
    a.translation = Vec3(m[3]);
    return a;
}

float Affine::determinant() const { return glm::determinant(linear); }

Affine Affine::inverse() const {
    const glm::dmat3 inv = glm::inverse(glm::dmat3(linear));
    Affine a;
    a.linear = glm::mat3(inv);
    a.translation = Vec3(-(inv * DVec3(translation)));
    return a;
}

glm::mat3 Affine::absLinear() const {
    glm::mat3 m;
    for (int c = 0; c < 3; ++c) m[c] = glm::abs(linear[c]);
    return m;
}

uint32_t Instance::materialOf(const Triangle& tri) const {
    return material == kPrototypeMaterial ? tri.material : material;
}

Instance makeInstance(uint32_t prototype, const Affine& toWorld, uint32_t material) {
    Instance i;
    i.prototype = prototype;
    i.toWorld = toWorld;
    i.toObject = toWorld.inverse();
    i.material = material;
    return i;
}

size_t instancedTriangleCount(const Scene& scene) {
    size_t n = 0;
    for (const Instance& i : scene.instances) n += scene.prototypes[i.prototype]->triangles.size();
    return n;
}

bool instanceEmits(const Scene& scene, const Instance& instance) {
    if (instance.material != kPrototypeMaterial) return scene.materials[instance.material].emits();
    for (const Triangle& tri : scene.prototypes[instance.prototype]->triangles)
        if (scene.materials[tri.material].emits()) return true;
    return false;
}

void appendFlattened(Scene& scene, const Instance& instance) {
    assert(!scene.normalsByVertex && !scene.uvsByVertex);
    const Scene& proto = *scene.prototypes[instance.prototype];
    const auto vertexBase = uint32_t(scene.positions.size());
    const auto normalBase = uint32_t(scene.normals.size());
    const auto uvBase = uint32_t(scene.uvs.size());
    scene.uvs.insert(scene.uvs.end(), proto.uvs.begin(), proto.uvs.end());
    for (const Vec3& p : proto.positions) scene.positions.push_back(instance.toWorld.point(p));
    // The inverse transpose takes normals along: (M^-1)^T = transpose(toObject.linear).
    const glm::mat3 normalMatrix = glm::transpose(instance.toObject.linear);
    for (const PackedNormal& n : proto.normals)
        scene.normals.push_back(n == kNoPackedNormal ? n : packNormal(glm::normalize(normalMatrix * unpackNormal(n))));
    const bool mirrored = instance.mirrors();
    for (size_t t = 0; t < proto.triangles.size(); ++t) {
        Triangle tri = proto.triangles[t];
        tri.material = instance.materialOf(tri);
        NormalIndices n = proto.normalIndices(t);
        UvIndices uv = proto.hasUvs(t) ? proto.uvIndices(t) : kNoUvs;
        for (int j = 0; j < 3; ++j) {
            tri.v[size_t(j)] += vertexBase;
            if (n[size_t(j)] != kNoNormal) n[size_t(j)] += normalBase;
            if (uv[size_t(j)] != kNoUv) uv[size_t(j)] += uvBase;
        }
        if (mirrored) {
            std::swap(tri.v[1], tri.v[2]);
            std::swap(n[1], n[2]);
            std::swap(uv[1], uv[2]);
        }
        scene.addTriangle(tri, n, uv);
    }
}

size_t flattenEmissiveInstances(Scene& scene) {
    std::vector<Instance> kept;
    for (const Instance& instance : scene.instances) {
        if (instanceEmits(scene, instance)) appendFlattened(scene, instance);
        else kept.push_back(instance);
    }
    const size_t flattened = scene.instances.size() - kept.size();
    scene.instances = std::move(kept);
    scene.instancesFlattened += flattened;
    return flattened;
}

}  // namespace rt
