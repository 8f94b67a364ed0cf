// Pieces the baseline methods of the lecture (sec. 3: local, whitted, distributed,
// pt-uniform) share: the shadow-ray test, lights taken as points so that direct light
// is a sum instead of an integral, and materials cut down to some of their lobes.
#pragma once
#include <vector>

#include "integrator/integrator.h"
#include "material/bsdf.h"
#include "scene/surface.h"

namespace rt {

// Whether nothing blocks the shadow ray from sp toward ls (to ls.target, or to infinity
// when !ls.finite). Counts the ray.
bool unoccluded(const SceneView& view, const SurfacePoint& sp, const LightSample& ls, PathCounters& counters);

// The lights of a scene as point sources (Whitted 1980): point and directional lights as
// they are and, with AreaLights::AtCentre, every emitting primitive as one point light at
// its centre, one shadow ray each (no soft shadows):
//   triangle of area A: intensity Le A |cos theta_light| toward each side that emits;
//   sphere of radius r: intensity Le pi r^2 toward every direction (exact irradiance for a
//   sphere wholly above the horizon), nothing inside it; the shadow ray aims at its near side.
// With AreaLights::Skip, only the delta lights, which no BSDF-sampled ray can find.
class PointLights {
public:
    enum class AreaLights { Skip, AtCentre };
    PointLights(const Scene& scene, AreaLights areaLights);

    // Direct light sum_lights f cos E at sp (the non-delta lobes of bsdf), each term
    // times its visibility when shadows is set.
    Spectrum directLight(const SceneView& view, const SurfacePoint& sp, const Bsdf& bsdf, bool shadows,
                         PathCounters& counters) const;

private:
    struct AreaCentre {
        uint32_t prim;
        uint32_t material;
        Vec3 centre;
        Vec3 centreError;  // triangles: absolute error bound of centre
        Vec3 normal;       // triangles: unit geometric normal
        float size;        // triangles: area A; spheres: radius r
        bool sphere;
    };
    // The direction, shadow-ray target and irradiance E (normal to wi) of one centre;
    // false when it sends no light toward sp.
    bool sampleCentre(const Scene& scene, const AreaCentre& light, const SurfacePoint& sp, LightSample& out) const;

    std::vector<AreaCentre> areaCentres_;
};

// Lobes of the material model (scene/scene.h), for methods that treat them apart.
enum LobeMask : unsigned { kDiffuseLobe = 1, kPhongLobe = 2, kIdealLobe = 4 };

// Each of the scene's materials with only the lobes in mask and no emission, indexed
// like scene.materials (a Bsdf keeps a reference: the table must outlive it).
std::vector<Material> materialsWithLobes(const Scene& scene, unsigned mask);

}  // namespace rt
