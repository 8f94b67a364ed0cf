// The table of methods selectable with --integrator.
#include "integrator/baselines.h"
#include "integrator/integrator.h"
#include "integrator/path.h"
#include "integrator/radiosity.h"

namespace rt {

const std::vector<IntegratorInfo>& integrators() {
    static const std::vector<IntegratorInfo> list = {
        {"pt-mis", "path tracing, light and BSDF sampling combined by MIS (default)", true},
        {"pt-nee", "path tracing, light sampling for direct light, no MIS", true},
        {"pt-bsdf", "path tracing, BSDF sampling only: light counted when a path hits it", true, false},
        {"pt-uniform", "path tracing v0: Le + 2 pi fr cos Li, uniform hemisphere directions, roulette on the "
                       "reflectance; mirror/glass by their delta lobe, point/directional lights by shadow rays; "
                       "unbiased, very noisy"},
        {"distributed", "Cook 1984: emission, direct light from --light-samples N samples per hit (soft shadows), "
                        "glossy and mirror/glass rays; diffuse lobes get direct light only: no diffuse "
                        "interreflection, no caustics"},
        {"whitted", "Whitted 1980: emission, point lights and area-light centres with shadow rays on "
                    "diffuse/Phong, both mirror and glass rays to depth 10 (or --max-depth); no diffuse or "
                    "glossy indirect light, no soft shadows"},
        {"local", "local illumination (OpenGL-style): emission, point lights and area-light centres on "
                  "diffuse/Phong at the first hit, shadows only with --shadows; no indirect light: mirrors "
                  "and glass are black"},
        {"radiosity", "classic radiosity (Goral 1984): the scene meshed into patches (--patch-size), form "
                      "factors by ray casting or hemicube, solved by Jacobi, Gauss-Seidel or shooting; diffuse "
                      "interreflection only (glossy/mirror/glass as their diffuse part), radiosity constant per "
                      "patch, one-sided patches: the image depends on the meshing"},
        {"radiosity-stochastic", "stochastic radiosity (Bekaert): the same patches, no form factors: power shot "
                                 "by rays in stochastic Jacobi sweeps; diffuse only, constant per patch, "
                                 "meshing-sensitive, and noisy per patch"},
    };
    return list;
}

const IntegratorInfo* findIntegrator(const std::string& name) {
    for (const IntegratorInfo& m : integrators())
        if (name == m.name) return &m;
    return nullptr;
}

void addToFingerprint(Fingerprint& fp, const IntegratorSettings& s) {
    fp.add(s.maxDepth);
    fp.add(s.minDepth);
    fp.add(int(s.mis));
    fp.add(int(s.roulette));
    fp.add(s.shadows);
    fp.add(s.lightSamples);
    fp.add(s.patchSize);
    fp.add(int(s.solver));
    fp.add(int(s.formFactors));
    fp.add(s.formFactorRays);
    fp.add(s.interpolate);
}

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const SceneView& view,
                                           const IntegratorSettings& settings) {
    if (name == "pt-mis") return makePathIntegrator(LightStrategy::Mis, view, settings);
    if (name == "pt-nee") return makePathIntegrator(LightStrategy::LightOnly, view, settings);
    if (name == "pt-bsdf") return makePathIntegrator(LightStrategy::BsdfOnly, view, settings);
    if (name == "pt-uniform") return makeUniformPathIntegrator(view, settings);
    if (name == "distributed") return makeDistributedIntegrator(view, settings);
    if (name == "whitted") return makeWhittedIntegrator(view, settings);
    if (name == "local") return makeLocalIntegrator(view, settings);
    if (name == "radiosity") return makeRadiosityIntegrator(view, settings);
    if (name == "radiosity-stochastic") return makeStochasticRadiosityIntegrator(view, settings);
    return nullptr;
}

}  // namespace rt
