#include "scene/texture_shading.h"

#include "core/trig.h"

namespace rt {

namespace {

Spectrum lookup(const Scene& scene, const TextureRef& ref, Vec2 uv, float width) {
    // -s stretches the uv footprint as it stretches the coordinates (by its mean).
    const float scale = 0.5f * (std::fabs(ref.scale.x) + std::fabs(ref.scale.y));
    return scene.textures[ref.texture].lookup(ref.apply(uv), width * scale, ref.clamp);
}

// The prototype an instanced hit is on.
const Scene& prototypeOf(const Scene& scene, const Hit& hit) {
    return *scene.prototypes[scene.instances[hit.instanceIndex()].prototype];
}

}  // namespace

float pixelSpreadAngle(const Camera& camera) {
    return 2.0f * tanUpToHalfPi(0.5f * camera.vfovDegrees * (kPi / 180.0f)) / float(camera.height);
}

Vec2 uvAt(const Scene& scene, uint32_t prim, float b1, float b2) {
    if (prim >= scene.triangles.size() || !scene.hasUvs(prim)) return Vec2(0.0f);
    const UvIndices& t = scene.uvIndices(prim);
    return (1.0f - b1 - b2) * scene.uvs[t[0]] + b1 * scene.uvs[t[1]] + b2 * scene.uvs[t[2]];
}

Vec2 uvAt(const Scene& scene, const Hit& hit) {
    return uvAt(hit.onInstance() ? prototypeOf(scene, hit) : scene, hit.prim, hit.u, hit.v);
}

float uvFootprint(const Scene& scene, const Hit& hit, const Vec3& dir, float coneWidth) {
    const Scene& mesh = hit.onInstance() ? prototypeOf(scene, hit) : scene;
    const uint32_t prim = hit.prim;
    if (prim >= mesh.triangles.size() || !mesh.hasUvs(prim)) return 0.0f;
    const Triangle& tri = mesh.triangles[prim];
    Vec3 p[3];
    for (size_t j = 0; j < 3; ++j) p[j] = mesh.positions[tri.v[j]];
    if (hit.onInstance())  // the footprint is in world units
        for (Vec3& q : p) q = scene.instances[hit.instanceIndex()].toWorld.point(q);
    const Vec3 cross = glm::cross(p[1] - p[0], p[2] - p[0]);
    const float area2 = glm::length(cross);
    const UvIndices& t = mesh.uvIndices(prim);
    const Vec2 e1 = mesh.uvs[t[1]] - mesh.uvs[t[0]], e2 = mesh.uvs[t[2]] - mesh.uvs[t[0]];
    const float uvArea2 = std::fabs(e1.x * e2.y - e1.y * e2.x);
    const float cosine = std::fabs(glm::dot(cross, dir)) / area2;
    // Grazing hits: the footprint's long axis grows without bound; 1/64 caps its blur.
    return coneWidth / maxOf(cosine, 1.0f / 64.0f) * std::sqrt(uvArea2 / area2);
}

bool cutOutAt(const Scene& scene, const Material& m, Vec2 uv) {
    return m.textures.alpha.present() && lookup(scene, m.textures.alpha, uv, 0.0f).x < kAlphaCutoff;
}

// Material's fields as applyTextures copies them: a field added to Material changes its
// size, and must be copied there too.
struct MaterialFields {
    std::string name;
    Spectrum kd, ks;
    float ns;
    Spectrum km;
    float ior;
    Spectrum ke;
    bool twoSidedEmission;
    float roughness, metallic;
    MaterialTextures textures;
};
static_assert(sizeof(Material) == sizeof(MaterialFields), "Material changed: copy its new fields in applyTextures");

void applyTextures(const Scene& scene, const Material& base, Vec2 uv, float uvWidth, float emissionWidth,
                   Material& out) {
    const MaterialTextures& t = base.textures;
    out.kd = t.kd.present() ? base.kd * lookup(scene, t.kd, uv, uvWidth) : base.kd;
    out.ks = t.ks.present() ? base.ks * lookup(scene, t.ks, uv, uvWidth) : base.ks;
    out.ns = t.ns.present() ? base.ns * lookup(scene, t.ns, uv, uvWidth).x : base.ns;
    out.km = base.km;
    out.ior = base.ior;
    out.ke = t.ke.present() ? base.ke * lookup(scene, t.ke, uv, emissionWidth) : base.ke;
    out.twoSidedEmission = base.twoSidedEmission;
    out.roughness = base.roughness;
    out.metallic = base.metallic;
    out.textures = base.textures;
}

Spectrum emissionTextureAt(const Scene& scene, uint32_t prim, const Vec3& p) {
    if (prim >= scene.triangles.size()) return Spectrum(1.0f);
    const Triangle& tri = scene.triangles[prim];
    const TextureRef& ref = scene.materials[tri.material].textures.ke;
    if (!ref.present()) return Spectrum(1.0f);
    // Barycentrics of p (on the triangle) by the sub-triangles' areas along the normal.
    const Vec3& p0 = scene.positions[tri.v[0]];
    const Vec3 e1 = scene.positions[tri.v[1]] - p0, e2 = scene.positions[tri.v[2]] - p0, d = p - p0;
    const Vec3 n = glm::cross(e1, e2);
    const float inv = 1.0f / glm::dot(n, n);
    const float b1 = glm::dot(glm::cross(d, e2), n) * inv;
    const float b2 = glm::dot(glm::cross(e1, d), n) * inv;
    return lookup(scene, ref, uvAt(scene, prim, b1, b2), 0.0f);
}

}  // namespace rt
