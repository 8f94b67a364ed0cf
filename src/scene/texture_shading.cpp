#include "scene/texture_shading.h"

#include "core/trig.h"

namespace rt {

namespace {

Spectrum lookup(const Scene& scene, const TextureRef& ref, Vec2 uv, float width) {
    // -s stretches the uv footprint as it stretches the coordinates (by its mean).
    const float scale = 0.5f * (std::fabs(ref.scale.x) + std::fabs(ref.scale.y));
    return scene.textures[ref.texture].lookup(ref.apply(uv), width * scale, ref.clamp);
}

// A one-number map's value: its channel of the lookup.
float scalarLookup(const Scene& scene, const TextureRef& ref, Vec2 uv, float width) {
    return lookup(scene, ref, uv, width)[ref.channel];
}

// The prototype an instanced hit is on.
const Scene& prototypeOf(const Scene& scene, const Hit& hit) {
    return *scene.prototypes[scene.instances[hit.instanceIndex()].prototype];
}

// The positions (world space) and uvs of hit's triangle; false where it has no uvs.
struct UvTriangle {
    Vec3 p[3];
    Vec2 uv[3];
};
bool uvTriangleAt(const Scene& scene, const Hit& hit, UvTriangle& out) {
    const Scene& mesh = hit.onInstance() ? prototypeOf(scene, hit) : scene;
    const uint32_t prim = hit.prim;
    if (prim >= mesh.triangles.size() || !mesh.hasUvs(prim)) return false;
    const Triangle& tri = mesh.triangles[prim];
    const UvIndices& t = mesh.uvIndices(prim);
    for (size_t j = 0; j < 3; ++j) {
        out.p[j] = mesh.positions[tri.v[j]];
        out.uv[j] = mesh.uvs[t[j]];
    }
    if (hit.onInstance())
        for (Vec3& q : out.p) q = scene.instances[hit.instanceIndex()].toWorld.point(q);
    return true;
}

// dp/du and dp/dv of hit's triangle (pbrt-v4's Triangle::InteractionFromIntersection);
// false without uvs or where they are degenerate.
bool uvDerivatives(const Scene& scene, const Hit& hit, Vec3& dpdu, Vec3& dpdv) {
    UvTriangle t;
    if (!uvTriangleAt(scene, hit, t)) return false;
    const Vec2 duv02 = t.uv[0] - t.uv[2], duv12 = t.uv[1] - t.uv[2];
    const Vec3 dp02 = t.p[0] - t.p[2], dp12 = t.p[1] - t.p[2];
    const float det = duv02.x * duv12.y - duv02.y * duv12.x;
    if (!(std::fabs(det) > 1e-12f)) return false;
    const float inv = 1.0f / det;
    dpdu = (duv12.y * dp02 - duv02.y * dp12) * inv;
    dpdv = (duv02.x * dp12 - duv12.x * dp02) * inv;
    return isFinite(dpdu) && isFinite(dpdv);
}

// v without its component along unit n.
Vec3 tangentPart(const Vec3& v, const Vec3& n) { return v - n * glm::dot(n, v); }

// The normal map's normal (not normalised) in the frame of ns and the uv derivatives;
// ns where they give no tangent.
Vec3 normalMapped(const Scene& scene, const MaterialTextures& maps, Vec2 uv, float width, const Vec3& ns, Vec3 dpdu,
                  Vec3 dpdv) {
    const TextureRef& ref = maps.normal;
    // -s with a negative factor mirrors the map along that axis.
    if (ref.scale.x < 0.0f) dpdu = -dpdu;
    if (ref.scale.y < 0.0f) dpdv = -dpdv;
    const Vec3 tangent = tangentPart(dpdu, ns);
    const float len = glm::length(tangent);
    if (!(len > 0.0f)) return ns;
    const Vec3 t = tangent / len;
    const Vec3 b = glm::dot(glm::cross(ns, t), dpdv) < 0.0f ? -glm::cross(ns, t) : glm::cross(ns, t);
    const Spectrum c = 2.0f * lookup(scene, ref, uv, width) - Spectrum(1.0f);
    return maps.normalScale * (c.x * t + c.y * b) + c.z * ns;
}

// The bump map's normal (not normalised) over the surface of ns and the uv derivatives.
Vec3 bumped(const Scene& scene, const MaterialTextures& maps, Vec2 uv, float width, const Vec3& ns, const Vec3& dpdu,
            const Vec3& dpdv) {
    const TextureRef& ref = maps.bump;
    const Texture& image = scene.textures[ref.texture];
    const float du = width > 0.0f ? 0.5f * width : 1.0f / (float(image.width()) * std::fabs(ref.scale.x));
    const float dv = width > 0.0f ? 0.5f * width : 1.0f / (float(image.height()) * std::fabs(ref.scale.y));
    const float bm = maps.bumpMultiplier;
    const float h = bm * lookup(scene, ref, uv, width).x;
    const float hu = bm * lookup(scene, ref, uv + Vec2(du, 0.0f), width).x;
    const float hv = bm * lookup(scene, ref, uv + Vec2(0.0f, dv), width).x;
    const Vec3 su = tangentPart(dpdu, ns), sv = tangentPart(dpdv, ns);
    const float side = glm::dot(glm::cross(su, sv), ns);
    if (!(std::fabs(side) > 0.0f) || !(std::isfinite(du) && std::isfinite(dv))) return ns;
    const Vec3 n = glm::cross(su + ((hu - h) / du) * ns, sv + ((hv - h) / dv) * ns);
    return side < 0.0f ? -n : n;
}

// n normalised, or fallback where it has no length.
Vec3 unitOr(const Vec3& n, const Vec3& fallback) {
    const float len = glm::length(n);
    return len > 0.0f && std::isfinite(len) ? n / len : fallback;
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
    UvTriangle t;  // in world units, as the cone
    if (!uvTriangleAt(scene, hit, t)) return 0.0f;
    const Vec3* p = t.p;
    const Vec3 cross = glm::cross(p[1] - p[0], p[2] - p[0]);
    const float area2 = glm::length(cross);
    const Vec2 e1 = t.uv[1] - t.uv[0], e2 = t.uv[2] - t.uv[0];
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
    out.ns = t.ns.present() ? base.ns * scalarLookup(scene, t.ns, uv, uvWidth) : base.ns;
    out.km = base.km;
    out.ior = base.ior;
    out.ke = t.ke.present() ? base.ke * lookup(scene, t.ke, uv, emissionWidth) : base.ke;
    out.twoSidedEmission = base.twoSidedEmission;
    // Float images may exceed 1: roughness and metallic stay in [0, 1] as the loaders keep them.
    out.roughness = t.roughness.present()
                        ? minOf(1.0f, base.roughness * scalarLookup(scene, t.roughness, uv, uvWidth))
                        : base.roughness;
    out.metallic = t.metallic.present() ? minOf(1.0f, base.metallic * scalarLookup(scene, t.metallic, uv, uvWidth))
                                        : base.metallic;
    out.textures = base.textures;
}

Vec3 perturbedNormal(const Scene& scene, const Hit& hit, const SurfacePoint& sp, const Material& m, Vec2 uv,
                     float uvWidth) {
    const MaterialTextures& maps = m.textures;
    Vec3 dpdu, dpdv;
    if (!maps.perturbsNormal() || !uvDerivatives(scene, hit, dpdu, dpdv)) return sp.ns;
    Vec3 ns = sp.ns;
    if (maps.normal.present()) ns = unitOr(normalMapped(scene, maps, uv, uvWidth, ns, dpdu, dpdv), ns);
    if (maps.bump.present()) ns = unitOr(bumped(scene, maps, uv, uvWidth, ns, dpdu, dpdv), ns);
    // As surfaceAt keeps an interpolated normal.
    return glm::dot(ns, sp.ng) < 0.0f ? -ns : ns;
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
