// Local illumination, OpenGL-style (lecture sec. 3): at the camera hit, the emission seen
// directly plus the reflection integral for point sources, which becomes a sum,
//   L = Le + sum_lights f cos E   (shadow rays only with IntegratorSettings::shadows),
// over point and directional lights and each emitting triangle or sphere taken as a point
// at its centre (PointLights). Not a solution of the rendering equation: no indirect light
// at all, so mirrors and glass (delta lobes, no direct part) are black, the background
// lights nothing, and an area light is as sharp as a point (no soft shadows).
#include "integrator/baselines.h"

#include "integrator/direct_light.h"

namespace rt {

namespace {

class LocalIntegrator final : public Integrator {
public:
    LocalIntegrator(const SceneView& view, const IntegratorSettings& settings)
        : view_(view), shadows_(settings.shadows), lights_(view.scene, PointLights::AreaLights::AtCentre) {}

    Spectrum Li(const Ray& ray, Sampler& /*sampler*/, PathCounters& counters) const override {
        const Scene& scene = view_.scene;
        Hit hit;
        ++counters.rays;
        if (!view_.accel.intersect(ray, hit)) return scene.escapedRadiance(ray.dir);
        const SurfacePoint sp = surfaceAt(scene, ray, hit);
        const Material& material = scene.materials[sp.material];
        const Vec3 wo = -ray.dir;
        Spectrum L = emittedRadiance(material, sp.ng, wo);
        const Bsdf bsdf(material, sp.ng, sp.ns, wo);
        if (bsdf.hasNonDelta()) L += lights_.directLight(view_, sp, bsdf, shadows_, counters);
        return L;
    }

private:
    const SceneView view_;
    const bool shadows_;
    const PointLights lights_;
};

}  // namespace

std::unique_ptr<Integrator> makeLocalIntegrator(const SceneView& view, const IntegratorSettings& settings) {
    return std::make_unique<LocalIntegrator>(view, settings);
}

}  // namespace rt
