// The scene description every loader fills and every later stage reads.
// Units are whatever the scene uses; radiance is linear RGB in W/(sr m^2)-like
// units, intensities in W/sr-like units, irradiance in W/m^2-like units.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/packed_normal.h"
#include "scene/environment.h"
#include "scene/instance.h"
#include "scene/texture.h"

namespace rt {

// The material model of the small Cornell test set (and of OBJ/MTL): components add up.
//   diffuse  kd / pi
//   Phong    ks (n+2)/(2 pi) cos^n(angle to the mirror direction)   (energy conserving)
//   mirror   km, ideal reflection (ior <= 0: no Fresnel)
//   glass    ior > 0: smooth dielectric with exact Fresnel, reflection F*km, transmission (1-F)*km
//   emission ke from the front side (by winding / outward normal), both sides if twoSidedEmission
// kd + ks + km must not exceed 1 per channel (checked by the loaders).
// Rough surfaces (GGX microfacets, material/microfacet_bsdf.h), with roughness r in [0, 1] and
// GGX alpha = r^2 (the glTF / Disney convention; r = 0 is exactly the smooth lobe):
//   rough mirror  km, ior <= 0, r > 0: a conductor reflecting km (no Fresnel, as the mirror)
//   rough glass   km, ior > 0, r > 0: Walter et al. 2007, reflection F*km, transmission (1-F)*km
//   metallic-roughness (metallic >= 0): glTF 2.0's model (spec appendix B) with base colour kd,
//                 mix(dielectric, metal, metallic): (1-metallic) kd/pi (1-F) under a GGX layer
//                 with Schlick's F, F0 = mix(0.04, kd, metallic); ks and km are 0, ior unused.
// Only the path tracers (pt-*) render the GGX lobes; the other methods see a rough km as
// smooth and a metallic-roughness material as its diffuse kd.
struct Material {
    std::string name;
    Spectrum kd{0.0f};
    Spectrum ks{0.0f};
    float ns = 1.0f;
    Spectrum km{0.0f};
    float ior = -1.0f;
    Spectrum ke{0.0f};
    bool twoSidedEmission = false;
    float roughness = 0.0f;
    float metallic = -1.0f;  // < 0: not a metallic-roughness material
    MaterialTextures textures{};  // none unless an MTL map names one (scene/texture.h)

    bool emits() const { return !isBlack(ke); }
    // A black metallic-roughness base still reflects: its Fresnel goes to 1 at grazing.
    bool reflects() const { return !isBlack(kd) || !isBlack(ks) || !isBlack(km) || metallicRoughness(); }
    bool metallicRoughness() const { return metallic >= 0.0f; }
    // Glass of index 1 bends nothing, rough or not: it stays the smooth lobe (a rough one's
    // density would be a delta, Walter et al.'s half vector 0).
    bool roughSpecular() const { return roughness > 0.0f && !isBlack(km) && ior != 1.0f; }
    // Whether the material has GGX lobes (material/microfacet_bsdf.h).
    bool microfacet() const { return metallicRoughness() || roughSpecular(); }
};

// Vertex indices into Scene::positions.
struct Triangle {
    std::array<uint32_t, 3> v;
    uint32_t material = 0;
};

// A triangle's normal indices into Scene::normals, or kNoNormal (flat shading with the
// geometric normal).
constexpr uint32_t kNoNormal = 0xffffffffu;
using NormalIndices = std::array<uint32_t, 3>;
constexpr NormalIndices kFlatNormals{kNoNormal, kNoNormal, kNoNormal};

// A triangle's texture-coordinate indices into Scene::uvs, or kNoUvs (uv 0 everywhere).
constexpr uint32_t kNoUv = 0xffffffffu;
using UvIndices = std::array<uint32_t, 3>;
constexpr UvIndices kNoUvs{kNoUv, kNoUv, kNoUv};

struct Sphere {
    Vec3 center;
    float radius = 1.0f;
    uint32_t material = 0;
};

struct PointLight {
    Vec3 position;
    Spectrum intensity;  // radiant intensity I; irradiance at distance d is I cos / d^2
};

struct DirectionalLight {
    Vec3 direction;      // unit, the direction the light travels
    Spectrum irradiance; // E normal to the beam
};

// Pinhole (aperture 0) or thin-lens camera. Vertical field of view; square pixels.
struct Camera {
    Vec3 eye{0.0f, 0.0f, 0.0f};
    Vec3 forward{0.0f, 0.0f, 1.0f};  // need not be unit; normalised when rays are made
    Vec3 up{0.0f, 1.0f, 0.0f};       // up hint
    float vfovDegrees = 45.0f;
    float lensRadius = 0.0f;
    float focusDistance = 1.0f;
    int width = 512;
    int height = 512;
};

struct Scene {
    std::string name;
    std::vector<Material> materials;
    std::vector<Vec3> positions;
    std::vector<PackedNormal> normals;  // unit vertex normals, 4 bytes each
    std::vector<Triangle> triangles;
    // Empty while every triangle is flat-shaded, so flat meshes store no normal indices;
    // from the first smooth triangle on, one entry per triangle.
    std::vector<NormalIndices> triangleNormals;
    // Set by indexNormalsByVertex: normals[v] is vertex v's normal (kNoPackedNormal on the
    // vertices of flat triangles), triangleNormals is empty.
    bool normalsByVertex = false;
    // Texture coordinates and the images, only where some material has a texture (the
    // loaders store no uvs otherwise). triangleUvs is empty until the first triangle with
    // uvs, then has one entry per triangle.
    std::vector<Vec2> uvs;
    std::vector<UvIndices> triangleUvs;
    // Set by indexUvsByVertex: uvs[v] is vertex v's uv, triangleUvs is empty.
    bool uvsByVertex = false;
    std::vector<Texture> textures;
    std::vector<Sphere> spheres;
    std::vector<PointLight> pointLights;
    std::vector<DirectionalLight> directionalLights;
    Spectrum background{0.0f};  // constant radiance of rays that escape, unless there is an environment map
    EnvironmentMap environment;  // empty unless the scene names one (then background is black)
    Camera camera;
    bool cameraSet = false;        // false: a loader may frame the geometry itself
    size_t degenerateSkipped = 0;  // zero-area or non-finite triangles left out
    // Instanced meshes (scene/instance.h): each prototype's geometry once, placed by the
    // instances. Both empty unless the scene has `instance` lines; then the accel is two
    // levels (accel/instance_accel.h) and hits on instances carry Hit::instance.
    std::vector<std::shared_ptr<const Scene>> prototypes;
    std::vector<Instance> instances;
    size_t instancesFlattened = 0;  // emitting instances made the scene's own triangles

    // Adds a triangle unless it is degenerate (zero area, or non-finite), in which
    // case it is counted in degenerateSkipped. Returns whether it was added.
    bool addTriangle(const Triangle& tri, const NormalIndices& normalIndices = kFlatNormals,
                     const UvIndices& uvIndices = kNoUvs);
    uint32_t addMaterial(const Material& m);
    // The texture of file `path` read for `use`, or kNoTexture: one image per file and use.
    uint32_t findTexture(const std::string& path, TextureUse use) const;

    const NormalIndices& normalIndices(size_t triangle) const {
        if (normalsByVertex)
            return normals[triangles[triangle].v[0]] == kNoPackedNormal ? kFlatNormals : triangles[triangle].v;
        return triangleNormals.empty() ? kFlatNormals : triangleNormals[triangle];
    }
    bool smoothShaded() const { return normalsByVertex || !triangleNormals.empty(); }
    bool hasUvs(size_t triangle) const {
        return uvsByVertex || (triangle < triangleUvs.size() && triangleUvs[triangle][0] != kNoUv);
    }
    // Where hasUvs(triangle).
    const UvIndices& uvIndices(size_t triangle) const {
        return uvsByVertex ? triangles[triangle].v : triangleUvs[triangle];
    }
    // Once loading is done (no triangle is added after): where each vertex has one normal
    // in all of its triangles (normals computed per vertex, as scanned and subdivided
    // meshes have them) or belongs to flat triangles only, reorders the normals by vertex
    // and drops the per-triangle indices, 12 bytes a triangle, if that is smaller. Same
    // shading.
    void indexNormalsByVertex();
    // The same for texture coordinates, once loading is done: where each vertex has one uv
    // in all of its triangles that have uvs (and every textured triangle has them), keeps
    // one uv per vertex and drops the per-triangle indices, 12 bytes a triangle, if that
    // is smaller. Same uvs.
    void indexUvsByVertex();
    // Frees the arrays' spare capacity (loaders grow them by doubling), once loading is done.
    void shrinkToFit();

    size_t primitiveCount() const { return triangles.size() + spheres.size(); }
    // The radiance of a ray that escapes in direction dir (unit).
    Spectrum escapedRadiance(const Vec3& dir) const {
        return environment.empty() ? background : environment.radiance(dir);
    }
};

// Bytes the scene's arrays hold (capacity), by category, for render --stats.
struct SceneBytes {
    size_t geometry = 0;   // positions, triangles, spheres, point and directional lights
    size_t normals = 0;    // vertex normals and per-triangle normal indices
    size_t materials = 0;  // materials with their names
    size_t environment = 0;  // the environment map's texels
    size_t textures = 0;     // texture images with their mip levels, uvs and per-triangle uv indices
};
// Prototypes' arrays count in their categories, instance records in geometry.
SceneBytes sceneBytes(const Scene& scene);

}  // namespace rt
