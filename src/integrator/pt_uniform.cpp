// Path tracing v0 of the lecture (sec. 5), written as a loop:
//   getLi(x, w) = Le(y, -w) + 2 pi fr(y, -w, w') cos(n, w') getLi(y, w'),  w' uniform on the hemisphere,
// with Russian roulette on the reflectance rho (survive with rho, divide by it). Light is
// counted only where a path hits it (implicit), with two additions that keep the estimator
// unbiased on every scene, since no uniform direction can ever find a delta:
//   - ideal mirror/glass lobes: with probability km / (kd + ks + km) (maxima over channels)
//     the direction comes from the delta lobe (Bsdf::sample of the material's km part,
//     Fresnel split included) instead of the hemisphere;
//   - point and directional lights: their direct light, with a shadow ray each, at every
//     vertex with a diffuse or Phong lobe (areas and background are still found by hitting).
// The hemisphere is the geometric normal's, on wo's side: that is where the diffuse and
// Phong lobes are non-zero, so no part of them is missed where shading normals tilt.
// Leaves out nothing; it is the noisiest of the unbiased methods (no importance sampling).
#include "integrator/baselines.h"

#include <algorithm>

#include "core/frame.h"
#include "core/spawn.h"
#include "core/warp.h"
#include "integrator/direct_light.h"
#include "integrator/path.h"

namespace rt {

namespace {

class UniformPathIntegrator final : public CameraPathIntegrator {
public:
    UniformPathIntegrator(const SceneView& view, const IntegratorSettings& settings)
        : view_(view), deltaLights_(view.scene, PointLights::AreaLights::Skip),
          maxSegments_(settings.maxDepth > 0 ? std::min(settings.maxDepth, kMaxPathSegments) : kMaxPathSegments),
          ideal_(materialsWithLobes(view.scene, kIdealLobe)) {}

private:
    Spectrum trace(const Ray& cameraRay, const TracedHit* first, Sampler& sampler,
                   PathCounters& counters) const override {
        const Scene& scene = view_.scene;
        Spectrum L(0.0f);
        Spectrum beta(1.0f);
        Ray ray = cameraRay;

        for (int segments = 1;; ++segments) {
            Hit hit;
            if (!segmentHit(view_.accel, ray, segments, first, hit, counters)) {
                if (countsEmission(segments, first)) L += beta * scene.escapedRadiance(ray.dir);
                break;
            }
            const SurfacePoint sp = surfaceAt(scene, ray, hit);
            const Material& material = scene.materials[sp.material];
            const Vec3 wo = -ray.dir;
            if (countsEmission(segments, first)) L += beta * emittedRadiance(material, sp.ng, wo);
            if (segments >= maxSegments_) {
                if (segments == kMaxPathSegments) ++counters.lengthCapped;
                break;
            }

            const Bsdf bsdf(material, sp.ng, sp.ns, wo);
            if (bsdf.isBlack()) break;
            if (bsdf.hasNonDelta()) L += beta * deltaLights_.directLight(view_, sp, bsdf, true, counters);

            // Russian roulette, lecture sec. 5: survive with the reflectance.
            const float q = bsdf.continuationProbability();
            if (!(sampler.next1D() < q)) break;
            const float uLobe = sampler.next1D();
            const Vec2 u = sampler.next2D();
            const float idealWeight = maxComponent(material.km);
            const float pIdeal = idealWeight / (maxComponent(material.kd) + maxComponent(material.ks) + idealWeight);
            Vec3 wi;
            if (uLobe < pIdeal) {
                const Bsdf ideal(ideal_[sp.material], sp.ng, sp.ns, wo);
                BsdfSample bs;
                if (!ideal.sample(uLobe / pIdeal, u, bs)) break;
                wi = bs.wi;
                beta *= bs.weight / (pIdeal * q);
            } else {
                const Vec3 ng = glm::dot(wo, sp.ng) >= 0.0f ? sp.ng : -sp.ng;
                wi = Frame(ng).toWorld(sampleUniformHemisphere(u));
                beta *= bsdf.eval(wi) * (2.0f * kPi / ((1.0f - pIdeal) * q));
            }
            if (isBlack(beta)) break;
            ray.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, wi);
            ray.dir = wi;
            ray.tMax = kInfinity;
        }
        return L;
    }

    const SceneView view_;
    const PointLights deltaLights_;
    const int maxSegments_;
    const std::vector<Material> ideal_;  // each material's mirror/glass lobe alone
};

}  // namespace

std::unique_ptr<Integrator> makeUniformPathIntegrator(const SceneView& view, const IntegratorSettings& settings) {
    return std::make_unique<UniformPathIntegrator>(view, settings);
}

}  // namespace rt
