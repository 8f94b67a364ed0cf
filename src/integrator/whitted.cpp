// Whitted ray tracing (Whitted 1980, "An improved illumination model for shaded display";
// lecture sec. 3): at every hit the emission, direct light from point sources with shadow
// rays on the diffuse and Phong lobes (their real BSDF), and recursion only through ideal
// mirror reflection and refraction, both rays traced, weighted by the exact Fresnel split
// (the expectation of Bsdf::sample's random choice between them). Area lights count as one
// point light at their centre, one shadow ray each (PointLights). Deterministic: the
// sampler is not used. Leaves out diffuse and glossy indirect light and soft shadows.
#include "integrator/baselines.h"

#include "core/spawn.h"
#include "integrator/direct_light.h"
#include "material/fresnel.h"

namespace rt {

namespace {

// Segments from the camera when IntegratorSettings::maxDepth is 0.
constexpr int kDefaultMaxDepth = 10;

struct IdealRay {
    Vec3 dir;
    Spectrum weight;
};

// The reflected and refracted rays of the mirror/glass lobe km at sp, seen from wo, by the
// rules of Bsdf::sample: shading normal turned to wo's side of the geometric normal, eta =
// index on wi's side / index on wo's side, refracted radiance scaled by 1/eta^2, and a ray
// on the wrong side of the geometric surface absorbed. Returns how many rays there are.
int idealRays(const Material& m, const SurfacePoint& sp, const Vec3& wo, IdealRay (&out)[2]) {
    const bool outside = glm::dot(wo, sp.ng) >= 0.0f;
    const Vec3 ng = outside ? sp.ng : -sp.ng;
    const Vec3 n = glm::dot(sp.ns, ng) < 0.0f ? -sp.ns : sp.ns;
    const float cosO = maxOf(0.0f, glm::dot(wo, n));
    int count = 0;
    const auto add = [&](const Vec3& wi, const Spectrum& weight, bool refracted) {
        const float cosGeometric = glm::dot(wi, ng);
        if (!isBlack(weight) && (refracted ? cosGeometric < 0.0f : cosGeometric > 0.0f)) out[count++] = {wi, weight};
    };
    if (!(m.ior > 0.0f)) {
        add(reflect(wo, n), m.km, false);
        return count;
    }
    const float eta = outside ? m.ior : 1.0f / m.ior;
    float cosT;
    const float fresnel = fresnelDielectric(cosO, eta, cosT);
    add(reflect(wo, n), m.km * fresnel, false);
    if (fresnel < 1.0f) add(refract(wo, n, eta, cosO, cosT), m.km * ((1.0f - fresnel) / (eta * eta)), true);
    return count;
}

class WhittedIntegrator final : public Integrator {
public:
    WhittedIntegrator(const SceneView& view, const IntegratorSettings& settings)
        : view_(view), lights_(view.scene, PointLights::AreaLights::AtCentre),
          maxSegments_(settings.maxDepth > 0 ? settings.maxDepth : kDefaultMaxDepth) {}

    Spectrum Li(const Ray& ray, Sampler& /*sampler*/, PathCounters& counters) const override {
        return trace(ray, 1, counters);
    }

private:
    // Radiance along ray, the segments-th of its path (recursion depth <= maxSegments_).
    Spectrum trace(const Ray& ray, int segments, PathCounters& counters) const {
        const Scene& scene = view_.scene;
        Hit hit;
        ++counters.rays;
        if (!view_.accel.intersect(ray, hit)) return scene.escapedRadiance(ray.dir);
        const SurfacePoint sp = surfaceAt(scene, ray, hit);
        const Material& material = scene.materials[sp.material];
        const Vec3 wo = -ray.dir;
        Spectrum L = emittedRadiance(material, sp.ng, wo);
        if (segments >= maxSegments_) return L;

        const Bsdf bsdf(material, sp.ng, sp.ns, wo);
        if (bsdf.hasNonDelta()) L += lights_.directLight(view_, sp, bsdf, true, counters);
        if (isBlack(material.km)) return L;
        IdealRay rays[2];
        const int count = idealRays(material, sp, wo, rays);
        for (int i = 0; i < count; ++i) {
            Ray next;
            next.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, rays[i].dir);
            next.dir = rays[i].dir;
            L += rays[i].weight * trace(next, segments + 1, counters);
        }
        return L;
    }

    const SceneView view_;
    const PointLights lights_;
    const int maxSegments_;
};

}  // namespace

std::unique_ptr<Integrator> makeWhittedIntegrator(const SceneView& view, const IntegratorSettings& settings) {
    return std::make_unique<WhittedIntegrator>(view, settings);
}

}  // namespace rt
