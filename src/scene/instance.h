// Instancing: a mesh stored once (a prototype) and placed many times, each placement
// (an instance) an affine transform and an optional material. Rays are traced in the
// prototype's object space (accel/instance_accel.h) and hits moved back to world space
// (scene/surface.cpp), so an instance costs bytes, not a copy of the mesh.
//
// A prototype is a Scene that holds only positions, normals and triangles; its
// triangles' materials index the owning scene's materials. Instances whose triangles
// emit are flattened into the owning scene's own triangles when loading ends
// (flattenEmissiveInstances), so the light set, which knows only those, sees every
// emitter, and an instanced hit is never on a light.
#pragma once
#include <cstddef>
#include <cstdint>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "core/math.h"

namespace rt {

struct Scene;
struct Triangle;

// x -> linear x + translation.
struct Affine {
    glm::mat3 linear{1.0f};
    Vec3 translation{0.0f};

    // The affine part of a 4x4 matrix whose last row is (0 0 0 1).
    static Affine fromMatrix(const glm::mat4& m);

    // The products and sums of glm's matrix times (p, 1), in its order, so a placed
    // vertex is bit for bit the one loadObj makes with the same matrix: an instance
    // flattened, or placed by a `mesh` line, has the same triangles.
    Vec3 point(const Vec3& p) const {
        return (linear[0] * p.x + linear[1] * p.y) + (linear[2] * p.z + translation);
    }
    Vec3 vector(const Vec3& v) const { return (linear[0] * v.x + linear[1] * v.y) + linear[2] * v.z; }
    float determinant() const;
    // Computed in double and rounded once per entry. linear must be invertible.
    Affine inverse() const;
    // |linear| entry by entry: the error bounds' multiplier.
    glm::mat3 absLinear() const;
};

constexpr uint32_t kPrototypeMaterial = 0xffffffffu;

struct Instance {
    uint32_t prototype = 0;  // index into Scene::prototypes
    Affine toWorld;
    Affine toObject;  // toWorld.inverse()
    uint32_t material = kPrototypeMaterial;  // every triangle's material, or the prototype's own

    uint32_t materialOf(const Triangle& tri) const;
    bool mirrors() const { return toWorld.determinant() < 0.0f; }
};

// toWorld must be invertible (a finite, non-zero determinant: the loaders check it).
Instance makeInstance(uint32_t prototype, const Affine& toWorld, uint32_t material = kPrototypeMaterial);

// The triangles all instances place (each prototype's count times its instances).
size_t instancedTriangleCount(const Scene& scene);

// Whether some triangle of the instance has an emitting material.
bool instanceEmits(const Scene& scene, const Instance& instance);

// Appends the instance's triangles, transformed, to the scene's own triangles: the
// scene then holds them twice over until the instance is removed. A mirroring
// transform has their winding flipped back, as loadObj does, so front sides stay
// front; normals go by the inverse transpose, uvs along. Called before
// Scene::indexNormalsByVertex and Scene::indexUvsByVertex.
void appendFlattened(Scene& scene, const Instance& instance);

// Flattens every emitting instance, in order, and removes it from scene.instances;
// returns how many (also added to scene.instancesFlattened). Prototypes stay, used or
// not, so prototype indices stay valid.
size_t flattenEmissiveInstances(Scene& scene);

}  // namespace rt
