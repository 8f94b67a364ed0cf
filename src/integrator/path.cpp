#include "integrator/path.h"

#include <algorithm>

#include "core/spawn.h"
#include "integrator/mis.h"
#include "material/bsdf.h"
#include "scene/surface.h"

namespace rt {

namespace {

constexpr float kShadowEpsilon = 1e-4f;

class PathIntegrator final : public Integrator {
public:
    PathIntegrator(LightStrategy strategy, const SceneView& view, const IntegratorSettings& settings)
        : strategy_(strategy), view_(view), settings_(settings),
          maxSegments_(settings.maxDepth > 0 ? std::min(settings.maxDepth, kMaxPathSegments)
                                             : kMaxPathSegments) {}

    Spectrum Li(const Ray& cameraRay, Sampler& sampler, PathCounters& counters) const override {
        const Scene& scene = view_.scene;
        Spectrum L(0.0f);
        Spectrum beta(1.0f);
        Ray ray = cameraRay;
        // How the current ray was made: by a delta lobe (or the camera), which no light
        // sample can reproduce, or with density prevPdfW (roulette included).
        bool prevDelta = true;
        float prevPdfW = 0.0f;

        for (int segments = 1;; ++segments) {
            Hit hit;
            ++counters.rays;
            if (!view_.accel.intersect(ray, hit)) {
                if (!isBlack(scene.background))
                    L += beta * scene.background *
                         emissionWeight(prevDelta, prevPdfW, view_.lights.pdfBackground());
                break;
            }
            const SurfacePoint sp = surfaceAt(scene, ray, hit);
            const Material& material = scene.materials[sp.material];
            const Vec3 wo = -ray.dir;
            if (material.emits()) {
                const Spectrum Le = emittedRadiance(material, sp.ng, wo);
                if (!isBlack(Le))
                    L += beta * Le *
                         emissionWeight(prevDelta, prevPdfW,
                                        view_.lights.pdfArea(sp.prim, ray.org, sp.p, sp.ng));
            }
            if (segments >= maxSegments_) {
                if (segments == kMaxPathSegments) ++counters.lengthCapped;
                break;
            }

            const Bsdf bsdf(material, sp.ng, sp.ns, wo);
            if (bsdf.isBlack()) break;
            const float q = bsdf.continuationProbability();
            if (strategy_ != LightStrategy::BsdfOnly && bsdf.hasNonDelta())
                L += beta * directLight(sp, bsdf, q, sampler, counters);

            // Russian roulette, lecture sec. 5: survive with the reflectance.
            if (!(sampler.next1D() < q)) break;
            BsdfSample bs;
            const float uLobe = sampler.next1D();
            const Vec2 u = sampler.next2D();
            if (!bsdf.sample(uLobe, u, bs)) break;
            beta *= bs.weight / q;
            if (isBlack(beta)) break;
            prevDelta = bs.delta;
            prevPdfW = q * bs.pdfW;
            ray.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, bs.wi);
            ray.dir = bs.wi;
            ray.tMax = kInfinity;
        }
        return L;
    }

private:
    // Weight of emission found by a BSDF-sampled ray, against light sampling.
    float emissionWeight(bool prevDelta, float pdfBsdfW, float pdfLightW) const {
        switch (strategy_) {
        case LightStrategy::BsdfOnly: return 1.0f;
        case LightStrategy::LightOnly: return prevDelta ? 1.0f : 0.0f;
        case LightStrategy::Mis: return prevDelta ? 1.0f : misWeight(settings_.mis, pdfBsdfW, pdfLightW);
        }
        return 0.0f;
    }

    // Next-event estimation: one shadow ray to a point on one light picked by power.
    Spectrum directLight(const SurfacePoint& sp, const Bsdf& bsdf, float q, Sampler& sampler,
                         PathCounters& counters) const {
        LightSample ls;
        const float uSelect = sampler.next1D();
        const Vec2 u = sampler.next2D();
        if (!view_.lights.sample(sp.p, uSelect, u, ls)) return Spectrum(0.0f);
        float pdfBsdfW = 0.0f;
        const Spectrum f = bsdf.eval(ls.wi, &pdfBsdfW);
        if (isBlack(f)) return Spectrum(0.0f);

        Ray shadow;
        shadow.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, ls.wi);
        if (ls.finite) {
            // Both ends are already off their surfaces; the relative margin absorbs the
            // rounding of the distance itself (pbrt's ShadowEpsilon, scale-free).
            const Vec3 d = ls.target - shadow.org;
            const float dist = glm::length(d);
            shadow.dir = d / dist;
            shadow.tMax = dist * (1.0f - kShadowEpsilon);
        } else {
            shadow.dir = ls.wi;
            shadow.tMax = kInfinity;
        }
        ++counters.rays;
        if (view_.accel.occluded(shadow)) return Spectrum(0.0f);
        // The BSDF technique would have reached this direction with density q * pdf.
        const float w = (strategy_ == LightStrategy::Mis && !ls.delta)
                            ? misWeight(settings_.mis, ls.pdf, q * pdfBsdfW)
                            : 1.0f;
        return f * ls.emitted * (w / ls.pdf);
    }

    const LightStrategy strategy_;
    const SceneView view_;
    const IntegratorSettings settings_;
    const int maxSegments_;
};

}  // namespace

std::unique_ptr<Integrator> makePathIntegrator(LightStrategy strategy, const SceneView& view,
                                               const IntegratorSettings& settings) {
    return std::make_unique<PathIntegrator>(strategy, view, settings);
}

}  // namespace rt
