#include "light/light_set.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <set>

#include "core/spawn.h"
#include "core/warp.h"
#include "scene/surface.h"

namespace rt {

namespace {

// Radius of a sphere around the scene's geometry (for the power of lights at infinity).
float sceneRadius(const Scene& scene) {
    Vec3 lo(kInfinity), hi(-kInfinity);
    for (const Vec3& p : scene.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    for (const Sphere& s : scene.spheres) {
        lo = glm::min(lo, s.center - Vec3(s.radius));
        hi = glm::max(hi, s.center + Vec3(s.radius));
    }
    if (!(lo.x <= hi.x)) return 1.0f;
    return 0.5f * glm::length(hi - lo);
}

// The bits of an emitting primitive's geometry: a triangle's corners from its smallest
// one on, in winding order (the same triangle listed from another corner gives the same
// key; the reversed winding, which emits to the other side, does not), or a sphere's
// centre and radius.
using GeometryKey = std::array<uint32_t, 10>;

uint32_t bitsOf(float x) {
    uint32_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

GeometryKey geometryKey(const Scene& scene, uint32_t prim) {
    GeometryKey key{};
    if (prim < scene.triangles.size()) {
        std::array<std::array<uint32_t, 3>, 3> corners;
        for (int i = 0; i < 3; ++i) {
            const Vec3& p = scene.positions[scene.triangles[prim].v[i]];
            corners[i] = {bitsOf(p.x), bitsOf(p.y), bitsOf(p.z)};
        }
        const int first = int(std::min_element(corners.begin(), corners.end()) - corners.begin());
        for (int i = 0; i < 9; ++i) key[i] = corners[(first + i / 3) % 3][i % 3];
    } else {
        const Sphere& s = scene.spheres[prim - scene.triangles.size()];
        key = {bitsOf(s.center.x), bitsOf(s.center.y), bitsOf(s.center.z), bitsOf(s.radius), 0, 0, 0, 0, 0, 1};
    }
    return key;
}

}  // namespace

double areaLightPower(const Material& m, float area) {
    return kPi * double(average(m.ke)) * area * (m.twoSidedEmission ? 2.0 : 1.0);
}

LightSet::LightSet(const Scene& scene, LightSelection selection) : scene_(scene), selection_(selection) {
    std::vector<double> power;
    // An exact duplicate of an emitter already listed (the same corners in the same
    // winding, or the same sphere) is not a second light: rays see one surface there,
    // emitting once, but two lights would count that emission twice under light
    // sampling, since a shadow ray stops short of its target and never meets the
    // coincident copy (bench/stability: a furnace with duplicated faces was 23% too
    // bright under pt-mis, right under pt-bsdf). A hit on either copy gets the same
    // density: selectionProbability recomputes it from the primitive's own power, which
    // the copies share.
    std::set<GeometryKey> emitters;
    const uint32_t primCount = static_cast<uint32_t>(scene.primitiveCount());
    for (uint32_t prim = 0; prim < primCount; ++prim) {
        const uint32_t mat = prim < scene.triangles.size()
                                 ? scene.triangles[prim].material
                                 : scene.spheres[prim - scene.triangles.size()].material;
        const double phi = areaLightPower(scene.materials[mat], primitiveArea(scene, prim));
        if (phi > 0.0 && emitters.insert(geometryKey(scene, prim)).second) {
            lights_.push_back({Kind::Area, prim});
            power.push_back(phi);
        }
    }
    for (uint32_t i = 0; i < scene.pointLights.size(); ++i) {
        const double phi = 4.0 * kPi * average(scene.pointLights[i].intensity);
        if (phi > 0.0) {
            lights_.push_back({Kind::Point, i});
            power.push_back(phi);
        }
    }
    const float r = sceneRadius(scene);
    for (uint32_t i = 0; i < scene.directionalLights.size(); ++i) {
        const double phi = kPi * double(r) * r * average(scene.directionalLights[i].irradiance);
        if (phi > 0.0) {
            lights_.push_back({Kind::Directional, i});
            power.push_back(phi);
        }
    }
    if (average(scene.background) > 0.0f) {
        lights_.push_back({Kind::Background, 0});
        power.push_back(4.0 * kPi * kPi * double(r) * r * average(scene.background));
    }
    for (double phi : power) totalPower_ += phi;
    if (lights_.size() > 1 && selection_ == LightSelection::Power) select_ = Distribution1D(power);
    for (size_t i = 0; i < lights_.size(); ++i)
        if (lights_[i].kind == Kind::Background) backgroundPdf_ = pickProbability(i) * uniformSpherePdfW();
}

float LightSet::pickProbability(size_t i) const {
    if (lights_.size() == 1 || selection_ == LightSelection::All) return 1.0f;
    if (selection_ == LightSelection::Uniform) return 1.0f / float(lights_.size());
    return select_.pmf(i);
}

float LightSet::selectionProbability(uint32_t prim) const {
    if (lights_.size() == 1 || selection_ == LightSelection::All) return 1.0f;
    if (selection_ == LightSelection::Uniform) return 1.0f / float(lights_.size());
    const uint32_t mat = prim < scene_.triangles.size()
                             ? scene_.triangles[prim].material
                             : scene_.spheres[prim - scene_.triangles.size()].material;
    // Recomputed from the primitive itself (as the constructor did), so no
    // primitive-to-light table is needed.
    return static_cast<float>(areaLightPower(scene_.materials[mat], primitiveArea(scene_, prim)) / totalPower_);
}

bool LightSet::sample(const Vec3& p, float uSelect, Vec2 u, LightSample& out) const {
    if (lights_.empty()) return false;
    size_t pick = 0;
    if (lights_.size() > 1) {
        pick = selection_ == LightSelection::Power
                   ? select_.sample(uSelect)
                   : std::min(size_t(uSelect * float(lights_.size())), lights_.size() - 1);
    }
    if (!sampleLight(pick, p, u, out)) return false;
    out.pdf *= pickProbability(pick);
    return true;
}

bool LightSet::sampleLight(size_t i, const Vec3& p, Vec2 u, LightSample& out) const {
    const Light& light = lights_[i];
    switch (light.kind) {
    case Kind::Area:
        return sampleArea(light, p, u, out);
    case Kind::Point: {
        const PointLight& pl = scene_.pointLights[light.index];
        const Vec3 d = pl.position - p;
        const float dist2 = glm::dot(d, d);
        if (!(dist2 > 0.0f)) return false;
        out.wi = d / std::sqrt(dist2);
        out.target = pl.position;
        out.finite = true;
        out.emitted = pl.intensity / dist2;
        out.pdf = 1.0f;
        out.delta = true;
        return true;
    }
    case Kind::Directional: {
        const DirectionalLight& dl = scene_.directionalLights[light.index];
        out.wi = -dl.direction;
        out.finite = false;
        out.emitted = dl.irradiance;
        out.pdf = 1.0f;
        out.delta = true;
        return true;
    }
    case Kind::Background:
        out.wi = sampleUniformSphere(u);
        out.finite = false;
        out.emitted = scene_.background;
        out.pdf = uniformSpherePdfW();
        out.delta = false;
        return true;
    }
    return false;
}

bool LightSet::sampleArea(const Light& light, const Vec3& p, Vec2 u, LightSample& out) const {
    Vec3 q, qError, n;
    uint32_t mat;
    if (light.index < scene_.triangles.size()) {
        const Triangle& tri = scene_.triangles[light.index];
        const Vec3& p0 = scene_.positions[tri.v[0]];
        const Vec3& p1 = scene_.positions[tri.v[1]];
        const Vec3& p2 = scene_.positions[tri.v[2]];
        const Vec2 b = sampleUniformTriangle(u);
        const float b0 = 1.0f - b.x - b.y;
        q = b0 * p0 + b.x * p1 + b.y * p2;
        qError = errorGamma(6) * (glm::abs(b0 * p0) + glm::abs(b.x * p1) + glm::abs(b.y * p2));
        n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
        mat = tri.material;
    } else {
        const Sphere& s = scene_.spheres[light.index - scene_.triangles.size()];
        n = sampleUniformSphere(u);
        q = s.center + s.radius * n;
        qError = errorGamma(5) * (glm::abs(q - s.center) + glm::abs(s.center));
        mat = s.material;
    }
    const Material& m = scene_.materials[mat];
    const Vec3 d = q - p;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f)) return false;
    const float dist = std::sqrt(dist2);
    out.wi = d / dist;
    out.emitted = emittedRadiance(m, n, -out.wi);
    const float cosLight = std::fabs(glm::dot(n, out.wi));
    if (isBlack(out.emitted) || !(cosLight > 0.0f)) return false;
    out.target = offsetRayOrigin(q, qError, n, -out.wi);
    out.finite = true;
    out.pdf = dist2 / (cosLight * primitiveArea(scene_, light.index));
    out.delta = false;
    return true;
}

float LightSet::pdfArea(uint32_t prim, const Vec3& from, const Vec3& pLight, const Vec3& nLight) const {
    const Vec3 d = pLight - from;
    const float dist2 = glm::dot(d, d);
    const float cosLight = std::fabs(glm::dot(nLight, d)) / std::sqrt(dist2);
    if (!(cosLight > 0.0f)) return 0.0f;
    return selectionProbability(prim) * dist2 / (cosLight * primitiveArea(scene_, prim));
}

}  // namespace rt
