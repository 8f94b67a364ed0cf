// What a loaded scene actually contains, worked out once after loading: the kinds of
// scattering, light and geometry its primitives use. The renderer picks the smallest
// path-tracing kernel that covers them (integrator/kernel.h) and reports what it left
// out and why (render --explain, the stats JSON).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rt {

class LightSet;

struct Features {
    // Lobes of the materials that some primitive uses (scene/scene.h's model).
    bool diffuse = false;     // kd
    bool glossy = false;      // ks, the Phong lobe
    bool mirror = false;      // km with ior <= 0
    bool dielectric = false;  // km with ior > 0 (Fresnel, refraction)
    bool microfacet = false;  // GGX lobes: a rough km, or a metallic-roughness material
    // Lights, as the light set counts them (power > 0, duplicate emitters once).
    bool areaTriangles = false;
    bool areaSpheres = false;
    bool pointLights = false;
    bool directionalLights = false;
    bool background = false;   // a constant one
    bool environment = false;  // an environment map (of non-zero radiance somewhere)
    const char* environmentSampling = "importance";  // how the light set samples it
    size_t lightCount = 0;
    bool lightTable = false;  // the light set keeps a selection CDF (several lights, chosen by power)
    const char* lightSelection = "power";  // the light set's selection (lightSelectionName)
    size_t lightTreeNodes = 0;             // nodes of its light tree, if it has one
    // Geometry and camera.
    size_t triangles = 0;
    size_t spheres = 0;
    bool smoothNormals = false;  // some triangle interpolates vertex normals
    bool normalsByVertex = false;  // ... indexed by vertex (Scene::indexNormalsByVertex)
    bool thinLens = false;       // lens radius > 0 (else pinhole)
    // Instancing (scene/instance.h).
    size_t instances = 0;           // meshes placed by instance lines, each mesh stored once
    size_t instancedTriangles = 0;  // the triangles they place
    size_t instancesFlattened = 0;  // emitting instances made the scene's own triangles, for the light set
    // Textures of the materials some primitive uses (scene/texture.h).
    bool textures = false;  // any map
    bool cutouts = false;   // a map_d: rays pass the holes
    bool uvsByVertex = false;  // uvs indexed by vertex (Scene::indexUvsByVertex)
    size_t textureImages = 0;

    bool deltaLights() const { return pointLights || directionalLights; }
    bool specular() const { return mirror || dielectric; }
};

// lights must be the light set built from scene.
Features detectFeatures(const Scene& scene, const LightSet& lights);

// One thing the scene's storage or its light set does without, and why.
struct Omission {
    std::string what;
    std::string why;
};

// What the scene and its light set leave out (data that is not stored or not built).
std::vector<Omission> storageOmissions(const Features& features);

// Short lists for people and JSON: "diffuse, glossy", "area triangles, point", ...
std::string bsdfKindsText(const Features& features);
std::string lightKindsText(const Features& features);

}  // namespace rt
