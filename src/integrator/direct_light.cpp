#include "integrator/direct_light.h"

#include "core/spawn.h"
#include "integrator/shadow_ray.h"

namespace rt {

bool unoccluded(const SceneView& view, const SurfacePoint& sp, const LightSample& ls, PathCounters& counters) {
    ++counters.rays;
    return !view.accel.occluded(shadowRay(sp, ls, ls.finite));
}

PointLights::PointLights(const Scene& scene, AreaLights areaLights) {
    if (areaLights == AreaLights::Skip) return;
    for (uint32_t prim = 0; prim < scene.primitiveCount(); ++prim) {
        AreaCentre c;
        c.prim = prim;
        c.sphere = prim >= scene.triangles.size();
        if (c.sphere) {
            const Sphere& s = scene.spheres[prim - scene.triangles.size()];
            c.material = s.material;
            c.centre = s.center;
            c.centreError = Vec3(0.0f);
            c.normal = Vec3(0.0f);
            c.size = s.radius;
        } else {
            const Triangle& tri = scene.triangles[prim];
            const Vec3& p0 = scene.positions[tri.v[0]];
            const Vec3& p1 = scene.positions[tri.v[1]];
            const Vec3& p2 = scene.positions[tri.v[2]];
            c.centre = (p0 + p1 + p2) / 3.0f;
            c.centreError = errorGamma(4) * (glm::abs(p0) + glm::abs(p1) + glm::abs(p2));
            c.normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
            c.material = tri.material;
            c.size = primitiveArea(scene, prim);
        }
        if (scene.materials[c.material].emits()) areaCentres_.push_back(c);
    }
}

bool PointLights::sampleCentre(const Scene& scene, const AreaCentre& light, const SurfacePoint& sp,
                               LightSample& out) const {
    const Vec3 d = light.centre - sp.p;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f)) return false;
    const float dist = std::sqrt(dist2);
    out.wi = d / dist;
    out.finite = true;
    const Material& m = scene.materials[light.material];
    if (light.sphere) {
        if (!(dist > light.size)) return false;  // inside the sphere
        const Vec3 n = -out.wi;                  // the near side faces sp
        const Vec3 q = light.centre + light.size * n;
        const Vec3 qError = errorGamma(5) * (glm::abs(q - light.centre) + glm::abs(light.centre));
        out.target = offsetRayOrigin(q, qError, n, n);
        out.emitted = emittedRadiance(m, n, n) * (kPi * sqr(light.size) / dist2);
    } else {
        const float cosLight = std::fabs(glm::dot(light.normal, out.wi));
        out.target = offsetRayOrigin(light.centre, light.centreError, light.normal, -out.wi);
        out.emitted = emittedRadiance(m, light.normal, -out.wi) * (light.size * cosLight / dist2);
    }
    return !isBlack(out.emitted);
}

Spectrum PointLights::directLight(const SceneView& view, const SurfacePoint& sp, const Bsdf& bsdf, bool shadows,
                                  PathCounters& counters) const {
    Spectrum sum(0.0f);
    const auto add = [&](const LightSample& ls) {
        const Spectrum f = bsdf.eval(ls.wi);
        if (isBlack(f) || (shadows && !unoccluded(view, sp, ls, counters))) return;
        sum += f * ls.emitted;
    };
    const Scene& scene = view.scene;
    for (const PointLight& light : scene.pointLights) {
        const Vec3 d = light.position - sp.p;
        const float dist2 = glm::dot(d, d);
        if (!(dist2 > 0.0f)) continue;
        LightSample ls;
        ls.wi = d / std::sqrt(dist2);
        ls.target = light.position;
        ls.emitted = light.intensity / dist2;
        add(ls);
    }
    for (const DirectionalLight& light : scene.directionalLights) {
        LightSample ls;
        ls.wi = -light.direction;
        ls.finite = false;
        ls.emitted = light.irradiance;
        add(ls);
    }
    for (const AreaCentre& light : areaCentres_) {
        LightSample ls;
        if (light.prim != sp.prim && sampleCentre(scene, light, sp, ls)) add(ls);
    }
    return sum;
}

std::vector<Material> materialsWithLobes(const Scene& scene, unsigned mask) {
    std::vector<Material> out;
    out.reserve(scene.materials.size());
    for (const Material& m : scene.materials) {
        Material cut;
        cut.name = m.name;
        if (mask & kDiffuseLobe) cut.kd = m.kd;
        if (mask & kPhongLobe) {
            cut.ks = m.ks;
            cut.ns = m.ns;
        }
        if (mask & kIdealLobe) {
            cut.km = m.km;
            cut.ior = m.ior;
        }
        out.push_back(cut);
    }
    return out;
}

}  // namespace rt
