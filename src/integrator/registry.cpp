// The table of methods selectable with --integrator.
#include "integrator/integrator.h"
#include "integrator/path.h"

namespace rt {

const std::vector<IntegratorInfo>& integrators() {
    static const std::vector<IntegratorInfo> list = {
        {"pt-mis", "path tracing, light and BSDF sampling combined by MIS (default)", true},
        {"pt-nee", "path tracing, light sampling for direct light, no MIS", true},
        {"pt-bsdf", "path tracing, BSDF sampling only: light counted when a path hits it", true},
    };
    return list;
}

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const SceneView& view,
                                           const IntegratorSettings& settings) {
    if (name == "pt-mis") return makePathIntegrator(LightStrategy::Mis, view, settings);
    if (name == "pt-nee") return makePathIntegrator(LightStrategy::LightOnly, view, settings);
    if (name == "pt-bsdf") return makePathIntegrator(LightStrategy::BsdfOnly, view, settings);
    return nullptr;
}

}  // namespace rt
