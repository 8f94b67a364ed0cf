#include "integrator/path.h"

#include <algorithm>
#include <type_traits>
#include <utility>

#include "core/spawn.h"
#include "integrator/kernel.h"
#include "integrator/mis.h"
#include "integrator/shadow_ray.h"
#include "material/bsdf.h"
#include "material/diffuse_bsdf.h"
#include "material/microfacet_bsdf.h"
#include "scene/surface.h"
#include "scene/texture_shading.h"

namespace rt {

namespace {

// Adds contribution c, made by a path with `bounces` scattering events, to the
// sample's radiance and, when asked for, to its per-bounce split.
void addContribution(Spectrum& L, const Spectrum& c, int bounces, PathCounters& counters) {
    L += c;
    if (counters.bounceRadiance) counters.bounceRadiance[std::min(bounces, counters.bounceSlots - 1)] += c;
}

// Kernel: the KernelFeature bits compiled in (integrator/kernel.h). Without one, the
// code for it is left out: the branch is a compile-time constant.
template <unsigned Kernel>
class PathIntegrator final : public CameraPathIntegrator {
    static constexpr bool kFullBsdf = Kernel & kKernelFullBsdf;
    static constexpr bool kDeltaOrBackground = Kernel & kKernelDeltaOrBackground;
    static constexpr bool kLightChoice = Kernel & kKernelLightChoice;
    static constexpr bool kMicrofacet = Kernel & kKernelMicrofacet;
    using BsdfType = std::conditional_t<kMicrofacet, MicrofacetBsdf, std::conditional_t<kFullBsdf, Bsdf, DiffuseBsdf>>;
    static constexpr bool kTextures = Kernel & kKernelTextures;

public:
    PathIntegrator(LightStrategy strategy, const SceneView& view, const IntegratorSettings& settings)
        : strategy_(strategy), view_(view), settings_(settings),
          maxSegments_(settings.maxDepth > 0 ? std::min(settings.maxDepth, kMaxPathSegments)
                                             : kMaxPathSegments),
          spreadAngle_(pixelSpreadAngle(view.scene.camera)) {
        for (const Material& m : view.scene.materials) cutouts_ = cutouts_ || m.textures.alpha.present();
    }

    std::string kernel() const override { return kernelName(Kernel); }
    // Texture kernels trace camera rays one at a time: where two triangles coincide (a
    // two-sided leaf), a packet and a single ray may find either, and their texture
    // coordinates differ in the last bits, so the image would depend on the tiling.
    bool usesTracedHits() const override { return !kTextures; }

private:
    Spectrum trace(const Ray& cameraRay, const TracedHit* first, Sampler& sampler,
                   PathCounters& counters) const override {
        const Scene& scene = view_.scene;
        Spectrum L(0.0f);
        Spectrum beta(1.0f);
        Ray ray = cameraRay;
        // How the current ray was made: by a delta lobe (or the camera), which no light
        // sample can reproduce, or with density prevPdfW (roulette included).
        bool prevDelta = true;
        float prevPdfW = 0.0f;
        float pathLength = 0.0f;  // from the camera, for the ray cone's width
        Material textured;        // the hit's material with its maps applied (kept: no allocation)

        for (int segments = 1;; ++segments) {
            Hit hit;
            // The ray from the last opaque hit on: `ray` when nothing was cut out.
            Ray past = ray;
            bool found = segmentHit(view_.accel, ray, segments, first, hit, counters);
            if constexpr (kTextures) {
                while (found && cutouts_ && cutOut(hit)) {
                    past.org = pastCutOut(past, hit);
                    ++counters.rays;
                    found = view_.accel.intersect(past, hit);
                }
            }
            if (!found) {
                if (kDeltaOrBackground && countsEmission(segments, first)) {
                    const Spectrum Lb = scene.escapedRadiance(ray.dir);
                    if (!isBlack(Lb))
                        addContribution(L, beta * Lb *
                                               emissionWeight(prevDelta, prevPdfW, view_.lights.pdfBackground(ray.dir)),
                                        segments - 1, counters);
                }
                break;
            }
            SurfacePoint sp = surfaceAt(scene, past, hit);
            const Material* hitMaterial = &scene.materials[sp.material];
            if constexpr (kTextures) {
                // From the points, not hit.t: a camera packet's t may differ from a
                // single ray's in the last bits, its barycentrics do not.
                pathLength += glm::length(sp.p - ray.org);
                if (hitMaterial->textures.any()) {
                    const float width = uvFootprint(scene, hit, ray.dir, spreadAngle_ * pathLength);
                    // Emission competes with light sampling unless the ray was a delta
                    // one: then both read it at the finest level (emissionTextureAt).
                    const Vec2 uv = uvAt(scene, hit);
                    applyTextures(scene, *hitMaterial, uv, width, prevDelta ? width : 0.0f, textured);
                    hitMaterial = &textured;
                    if (textured.textures.perturbsNormal())
                        sp.ns = perturbedNormal(scene, hit, sp, textured, uv, width);
                }
            }
            const Material& material = *hitMaterial;
            const Vec3 wo = -ray.dir;
            if (material.emits() && countsEmission(segments, first)) {
                const Spectrum Le = emittedRadiance(material, sp.ng, wo);
                if (!isBlack(Le))
                    addContribution(L, beta * Le *
                                           emissionWeight(prevDelta, prevPdfW,
                                                          view_.lights.pdfArea(sp.prim, ray.org, sp.p, sp.ng)),
                                    segments - 1, counters);
            }
            if (segments >= maxSegments_) {
                if (segments == kMaxPathSegments) ++counters.lengthCapped;
                break;
            }

            const BsdfType bsdf(material, sp.ng, sp.ns, wo);
            if (bsdf.isBlack()) break;
            const Survival survival = survivalAt(segments, bsdf, beta);
            if (strategy_ != LightStrategy::BsdfOnly && bsdf.hasNonDelta())
                addContribution(L, beta * directLight(sp, bsdf, survival, sampler, counters), segments, counters);

            BsdfSample bs;
            float uLobe = 0.0f;  // a diffuse-only kernel has one lobe, nothing to choose
            if constexpr (kFullBsdf) uLobe = sampler.next1D();
            else sampler.skip1D();
            const Vec2 u = sampler.next2D();
            if (!bsdf.sample(uLobe, u, bs)) break;
            const float q = survival.probability(bs.weight);
            // Every u in [0, 1) is below q >= 1: no number needed (before min-depth).
            const bool survives = q >= 1.0f ? (sampler.skip1D(), true) : sampler.next1D() < q;
            if (!survives) break;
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

    // Russian roulette's survival probability at one vertex: fixed for the vertex,
    // or (RouletteMode::Sampled) a function of the sampled direction's weight.
    struct Survival {
        float fixed;   // < 0: depends on the direction
        float probability(const Spectrum& weight) const {
            return fixed >= 0.0f ? fixed : std::min(1.0f, maxComponent(weight));
        }
    };

    Survival survivalAt(int segments, const BsdfType& bsdf, const Spectrum& beta) const {
        if (segments < settings_.minDepth) return {1.0f};
        switch (settings_.roulette) {
        case RouletteMode::Reflectance: return {bsdf.continuationProbability()};
        case RouletteMode::Throughput: return {std::min(1.0f, maxComponent(beta))};
        case RouletteMode::Sampled: return {-1.0f};
        }
        return {1.0f};
    }

    // Weight of emission found by a BSDF-sampled ray, against light sampling.
    float emissionWeight(bool prevDelta, float pdfBsdfW, float pdfLightW) const {
        switch (strategy_) {
        case LightStrategy::BsdfOnly: return 1.0f;
        case LightStrategy::LightOnly: return prevDelta ? 1.0f : 0.0f;
        case LightStrategy::Mis: return prevDelta ? 1.0f : misWeight(settings_.mis, pdfBsdfW, pdfLightW);
        }
        return 0.0f;
    }

    // Next-event estimation: a shadow ray to a point on one light picked by the light
    // set's selection, or to every light under LightSelection::All.
    Spectrum directLight(const SurfacePoint& sp, const BsdfType& bsdf, const Survival& survival, Sampler& sampler,
                         PathCounters& counters) const {
        const LightSet& lights = view_.lights;
        if (lights.selection() != LightSelection::All) {
            LightSample ls;
            // One light: sample() would pick it and multiply by a probability of 1.
            float uSelect = 0.0f;
            if constexpr (kLightChoice) uSelect = sampler.next1D();
            else sampler.skip1D();
            const Vec2 u = sampler.next2D();
            if (!(kLightChoice ? lights.sample(sp.p, uSelect, u, ls) : lights.sampleLight(0, sp.p, u, ls)))
                return Spectrum(0.0f);
            return shadowedContribution(sp, bsdf, survival, ls, counters);
        }
        Spectrum sum(0.0f);
        for (size_t i = 0; i < lights.size(); ++i) {
            LightSample ls;
            const Vec2 u = sampler.next2D();
            if (lights.sampleLight(i, sp.p, u, ls)) sum += shadowedContribution(sp, bsdf, survival, ls, counters);
        }
        return sum;
    }

    Spectrum shadowedContribution(const SurfacePoint& sp, const BsdfType& bsdf, const Survival& survival,
                                  const LightSample& ls, PathCounters& counters) const {
        float pdfBsdfW = 0.0f;
        const Spectrum f = bsdf.eval(ls.wi, &pdfBsdfW);
        if (isBlack(f)) return Spectrum(0.0f);

        ++counters.rays;
        // Area lights are always finite.
        if (occluded(shadowRay(sp, ls, !kDeltaOrBackground || ls.finite), counters)) return Spectrum(0.0f);
        float w = 1.0f;
        if (strategy_ == LightStrategy::Mis && (!kDeltaOrBackground || !ls.delta) && pdfBsdfW > 0.0f) {
            // The BSDF technique reaches this direction with density q * pdf
            // (continuing is part of the technique, lecture sec. 6).
            const float q = survival.probability(f / pdfBsdfW);
            w = misWeight(settings_.mis, ls.pdf, q * pdfBsdfW);
        }
        if constexpr (kTextures) return f * ls.emitted * emissionTextureAt(view_.scene, ls.prim, ls.target) * (w / ls.pdf);
        return f * ls.emitted * (w / ls.pdf);
    }

    // Whether hit is in a hole of its material's map_d.
    bool cutOut(const Hit& hit) const {
        const Scene& scene = view_.scene;
        if (!hit.onInstance() && hit.prim >= scene.triangles.size()) return false;  // a sphere
        return cutOutAt(scene, scene.materials[materialAt(scene, hit)], uvAt(scene, hit));
    }

    // The origin of ray continued past a hole at hit.
    Vec3 pastCutOut(const Ray& ray, const Hit& hit) const {
        const SurfacePoint sp = surfaceAt(view_.scene, ray, hit);
        return offsetRayOrigin(sp.p, sp.pError, sp.ng, ray.dir);
    }

    // Any-hit visibility; with cut-outs, closest hits that continue through the holes.
    bool occluded(Ray shadow, PathCounters& counters) const {
        if (!kTextures || !cutouts_) return view_.accel.occluded(shadow);
        for (;;) {
            Hit hit;
            if (!view_.accel.intersect(shadow, hit)) return false;
            if (!cutOut(hit)) return true;
            const Vec3 org = pastCutOut(shadow, hit);
            shadow.tMax -= glm::dot(org - shadow.org, shadow.dir);
            shadow.org = org;
            ++counters.rays;
            if (!(shadow.tMax > 0.0f)) return false;
        }
    }

    const LightStrategy strategy_;
    const SceneView view_;
    const IntegratorSettings settings_;
    const int maxSegments_;
    const float spreadAngle_;  // the camera's pixel cone angle (texture kernels only)
    bool cutouts_ = false;     // some material has a map_d
};

}  // namespace

namespace {

// Kernel is instantiated only where this build compiles its features.
template <unsigned Kernel>
void makeIfCompiled(unsigned kernel, LightStrategy strategy, const SceneView& view, const IntegratorSettings& settings,
                    std::unique_ptr<Integrator>& made) {
    if constexpr ((Kernel & ~kCompiledKernelFeatures) == 0 && isKernel(Kernel))
        if (kernel == Kernel) made = std::make_unique<PathIntegrator<Kernel>>(strategy, view, settings);
}

template <unsigned... Kernels>
std::unique_ptr<Integrator> makeKernel(unsigned kernel, LightStrategy strategy, const SceneView& view,
                                       const IntegratorSettings& settings, std::integer_sequence<unsigned, Kernels...>) {
    std::unique_ptr<Integrator> made;
    (makeIfCompiled<Kernels>(kernel, strategy, view, settings, made), ...);
    return made;
}

}  // namespace

unsigned pathKernel(const Features& features, const IntegratorSettings& settings) {
    return settings.forceGeneric ? kCompiledKernelFeatures : kernelNeeds(features);
}

std::unique_ptr<Integrator> makePathIntegrator(LightStrategy strategy, const SceneView& view,
                                               const IntegratorSettings& settings) {
    // Every mask the build compiles is instantiated, so the smallest kernel covering the
    // scene is its own mask; nullptr when the build leaves out what the scene needs.
    const Features features = detectFeatures(view.scene, view.lights);
    if (kernelNeeds(features) & ~kCompiledKernelFeatures) return nullptr;
    return makeKernel(pathKernel(features, settings), strategy, view, settings,
                      std::make_integer_sequence<unsigned, kGenericKernel + 1>());
}

}  // namespace rt
