// Distributed ray tracing (Cook, Porter, Carpenter 1984; lecture sec. 3): Monte Carlo
// estimates of the local integrals, with no diffuse interreflection. At every hit:
//   - emission;
//   - direct light on the diffuse and Phong lobes from N = IntegratorSettings::lightSamples
//     light samples (soft shadows from area lights, one shadow ray each);
//   - one reflected ray from the Phong and mirror/glass lobes (glossy reflection by sampling
//     the Phong lobe, ideal reflection/refraction by the Fresnel split), continued the same
//     way, with Russian roulette on the reflectance of those lobes; the diffuse lobe spawns
//     no ray.
// So it computes exactly the light paths L D? (G|S)* E of the rendering equation's
// solution (G glossy, S ideal specular, D diffuse). The Phong lobe sees emitters both
// through light samples and through its reflected ray: the two are combined by MIS (Veach
// & Guibas 1995, balance or power heuristic with N light samples against one BSDF sample,
// roulette included). Depth of field comes from the thin-lens camera. Leaves out diffuse
// interreflection and light reaching a diffuse surface through glossy or ideal reflection
// (caustics).
#include "integrator/baselines.h"

#include <algorithm>

#include "core/spawn.h"
#include "integrator/direct_light.h"
#include "integrator/mis.h"
#include "integrator/path.h"

namespace rt {

namespace {

class DistributedIntegrator final : public CameraPathIntegrator {
public:
    DistributedIntegrator(const SceneView& view, const IntegratorSettings& settings)
        : view_(view), mis_(settings.mis), lightSamples_(std::max(1, settings.lightSamples)),
          maxSegments_(settings.maxDepth > 0 ? std::min(settings.maxDepth, kMaxPathSegments) : kMaxPathSegments),
          diffuse_(materialsWithLobes(view.scene, kDiffuseLobe)),
          reflecting_(materialsWithLobes(view.scene, kPhongLobe | kIdealLobe)) {}

private:
    Spectrum trace(const Ray& cameraRay, const TracedHit* first, Sampler& sampler,
                   PathCounters& counters) const override {
        const Scene& scene = view_.scene;
        const LightSet& lights = view_.lights;
        Spectrum L(0.0f);
        Spectrum beta(1.0f);
        Ray ray = cameraRay;
        // Density of the reflected ray (roulette included); 0 for the camera and delta lobes.
        float prevPdfW = 0.0f;

        for (int segments = 1;; ++segments) {
            Hit hit;
            if (!segmentHit(view_.accel, ray, segments, first, hit, counters)) {
                if (countsEmission(segments, first))
                    L += beta * scene.escapedRadiance(ray.dir) * emissionWeight(prevPdfW, lights.pdfBackground(ray.dir));
                break;
            }
            const SurfacePoint sp = surfaceAt(scene, ray, hit);
            const Material& material = scene.materials[sp.material];
            const Vec3 wo = -ray.dir;
            if (material.emits() && countsEmission(segments, first)) {
                const Spectrum Le = emittedRadiance(material, sp.ng, wo);
                if (!isBlack(Le))
                    L += beta * Le * emissionWeight(prevPdfW, lights.pdfArea(sp.prim, ray.org, sp.p, sp.ng));
            }
            if (segments >= maxSegments_) {
                if (segments == kMaxPathSegments) ++counters.lengthCapped;
                break;
            }

            const Bsdf diffuse(diffuse_[sp.material], sp.ng, sp.ns, wo);
            const Bsdf reflecting(reflecting_[sp.material], sp.ng, sp.ns, wo);
            const float q = reflecting.continuationProbability();
            if (diffuse.hasNonDelta() || reflecting.hasNonDelta())
                L += beta * directLight(sp, diffuse, reflecting, q, sampler, counters);

            if (!(sampler.next1D() < q)) break;
            BsdfSample bs;
            const float uLobe = sampler.next1D();
            const Vec2 u = sampler.next2D();
            if (!reflecting.sample(uLobe, u, bs)) break;
            beta *= bs.weight / q;
            if (isBlack(beta)) break;
            prevPdfW = bs.delta ? 0.0f : q * bs.pdfW;
            ray.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, bs.wi);
            ray.dir = bs.wi;
            ray.tMax = kInfinity;
        }
        return L;
    }

    // Weight of emission found by the reflected ray against N light samples.
    float emissionWeight(float pdfReflectedW, float pdfLightW) const {
        return pdfReflectedW > 0.0f ? misWeight(mis_, pdfReflectedW, lightSamples_ * pdfLightW) : 1.0f;
    }

    // (1/N) sum over N light samples (one per light and sample under LightSelection::All)
    // of (f_diffuse + w f_Phong) cos Le / pdf, w the MIS weight of the light sample.
    Spectrum directLight(const SurfacePoint& sp, const Bsdf& diffuse, const Bsdf& reflecting, float q,
                         Sampler& sampler, PathCounters& counters) const {
        const LightSet& lights = view_.lights;
        Spectrum sum(0.0f);
        for (int k = 0; k < lightSamples_; ++k) {
            if (lights.selection() != LightSelection::All) {
                LightSample ls;
                const float uSelect = sampler.next1D();
                const Vec2 u = sampler.next2D();
                if (lights.sample(sp.p, uSelect, u, ls)) sum += lightContribution(sp, diffuse, reflecting, q, ls, counters);
                continue;
            }
            for (size_t i = 0; i < lights.size(); ++i) {
                LightSample ls;
                const Vec2 u = sampler.next2D();
                if (lights.sampleLight(i, sp.p, u, ls))
                    sum += lightContribution(sp, diffuse, reflecting, q, ls, counters);
            }
        }
        return sum / float(lightSamples_);
    }

    Spectrum lightContribution(const SurfacePoint& sp, const Bsdf& diffuse, const Bsdf& reflecting, float q,
                               const LightSample& ls, PathCounters& counters) const {
        float pdfReflectedW = 0.0f;
        const Spectrum fGlossy = reflecting.eval(ls.wi, &pdfReflectedW);
        const Spectrum fDiffuse = diffuse.eval(ls.wi);
        if ((isBlack(fDiffuse) && isBlack(fGlossy)) || !unoccluded(view_, sp, ls, counters)) return Spectrum(0.0f);
        const float w = ls.delta ? 1.0f : misWeight(mis_, lightSamples_ * ls.pdf, q * pdfReflectedW);
        return (fDiffuse + w * fGlossy) * ls.emitted / ls.pdf;
    }

    const SceneView view_;
    const MisHeuristic mis_;
    const int lightSamples_;
    const int maxSegments_;
    const std::vector<Material> diffuse_;     // each material's diffuse lobe
    const std::vector<Material> reflecting_;  // each material's Phong and mirror/glass lobes
};

}  // namespace

std::unique_ptr<Integrator> makeDistributedIntegrator(const SceneView& view, const IntegratorSettings& settings) {
    return std::make_unique<DistributedIntegrator>(view, settings);
}

}  // namespace rt
