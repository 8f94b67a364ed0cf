#include "scene/features.h"

#include <initializer_list>
#include <utility>

#include "light/light_set.h"
#include "scene/surface.h"

namespace rt {

namespace {

void addLobes(const Material& m, Features& f) {
    // A metal's kd is its specular colour (unless a map makes it less metallic somewhere).
    const bool metal = m.metallicRoughness() && m.metallic >= 1.0f && !m.textures.metallic.present();
    f.diffuse = f.diffuse || (!isBlack(m.kd) && !metal);
    f.glossy = f.glossy || !isBlack(m.ks);
    f.textures = f.textures || m.textures.any();
    f.cutouts = f.cutouts || m.textures.alpha.present();
    if (!isBlack(m.km)) (m.ior > 0.0f ? f.dielectric : f.mirror) = true;
    f.microfacet = f.microfacet || m.microfacet();
}

// The names whose flag is set, comma-separated; "none" if no flag is.
std::string namesOf(std::initializer_list<std::pair<bool, const char*>> flags) {
    std::string out;
    for (const auto& [set, name] : flags)
        if (set) out += (out.empty() ? "" : ", ") + std::string(name);
    return out.empty() ? "none" : out;
}

}  // namespace

Features detectFeatures(const Scene& scene, const LightSet& lights) {
    Features f;
    f.triangles = scene.triangles.size();
    f.spheres = scene.spheres.size();
    f.thinLens = scene.camera.lensRadius > 0.0f;
    f.smoothNormals = scene.smoothShaded();
    f.normalsByVertex = scene.normalsByVertex;
    f.textureImages = scene.textures.size();
    f.uvsByVertex = scene.uvsByVertex;
    // Only materials some primitive uses count: an MTL library may define many more.
    std::vector<bool> used(scene.materials.size(), false);
    const uint32_t primCount = static_cast<uint32_t>(scene.primitiveCount());
    for (uint32_t prim = 0; prim < primCount; ++prim) {
        const uint32_t mat = prim < f.triangles ? scene.triangles[prim].material
                                                : scene.spheres[prim - f.triangles].material;
        used[mat] = true;
        // The light set's test for an area light (light/light_set.cpp).
        if (areaLightPower(scene.materials[mat], primitiveArea(scene, prim)) > 0.0)
            (prim < f.triangles ? f.areaTriangles : f.areaSpheres) = true;
    }
    for (const Instance& instance : scene.instances) {
        const Scene& proto = *scene.prototypes[instance.prototype];
        for (const Triangle& tri : proto.triangles) used[instance.materialOf(tri)] = true;
        f.smoothNormals = f.smoothNormals || proto.smoothShaded();
    }
    f.instances = scene.instances.size();
    f.instancedTriangles = instancedTriangleCount(scene);
    f.instancesFlattened = scene.instancesFlattened;
    for (size_t m = 0; m < used.size(); ++m)
        if (used[m]) addLobes(scene.materials[m], f);
    for (const PointLight& l : scene.pointLights) f.pointLights = f.pointLights || average(l.intensity) > 0.0f;
    for (const DirectionalLight& l : scene.directionalLights)
        f.directionalLights = f.directionalLights || average(l.irradiance) > 0.0f;
    f.background = scene.environment.empty() && average(scene.background) > 0.0f;
    f.environment = lights.hasEnvironment();
    f.environmentSampling = environmentSamplingName(lights.environmentSampling());
    f.lightCount = lights.size();
    f.lightTable = lights.size() > 1 && lights.selection() == LightSelection::Power;
    f.lightSelection = lightSelectionName(lights.selection());
    f.lightTreeNodes = lights.treeNodes();
    return f;
}

std::vector<Omission> storageOmissions(const Features& f) {
    std::vector<Omission> out;
    if (!f.smoothNormals)
        out.push_back({"per-vertex normals and per-triangle normal indices",
                       "every triangle is flat-shaded (the faces name no vertex normals)"});
    else if (f.normalsByVertex)
        out.push_back({"per-triangle normal indices", "every vertex has one normal: normals are indexed by vertex"});
    if (!f.textures) out.push_back({"texture coordinates and images", "no material has a texture map"});
    else if (f.uvsByVertex)
        out.push_back({"per-triangle uv indices", "every vertex has one uv: uvs are indexed by vertex"});
    if (!f.environment)
        out.push_back({"environment map and its sampling distribution", "the scene has no environment map"});
    else if (std::string(f.environmentSampling) == "uniform")
        out.push_back({"environment sampling distribution",
                       "the environment is sampled uniformly (--environment-sampling)"});
    if (f.spheres == 0) out.push_back({"sphere arrays (scene and BVH)", "the scene has no spheres"});
    if (f.triangles == 0 && f.instancedTriangles == 0) out.push_back({"triangle arrays (scene and BVH)", "the scene has no triangles"});
    if (!f.lightTable)
        out.push_back({"light-selection table (CDF)",
                       f.lightCount <= 1                              ? "the scene has at most one light"
                       : std::string(f.lightSelection) == "tree" ? "lights are chosen by the light tree"
                                                                      : "lights are not chosen by power"});
    return out;
}

std::string bsdfKindsText(const Features& f) {
    return namesOf({{f.diffuse, "diffuse"}, {f.glossy, "glossy"}, {f.mirror, "mirror"}, {f.dielectric, "dielectric"},
                    {f.microfacet, "microfacet"}});
}

std::string lightKindsText(const Features& f) {
    return namesOf({{f.areaTriangles, "area triangles"},
                    {f.areaSpheres, "area spheres"},
                    {f.pointLights, "point"},
                    {f.directionalLights, "directional"},
                    {f.background, "background"},
                    {f.environment, "environment"}});
}

}  // namespace rt
