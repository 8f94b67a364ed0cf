// The baseline methods of the lecture's ladder (sec. 3 and 5), one file each; what each
// computes and leaves out is stated at the top of its file and in the registry table.
#pragma once
#include "integrator/integrator.h"

namespace rt {

std::unique_ptr<Integrator> makeLocalIntegrator(const SceneView& view, const IntegratorSettings& settings);
std::unique_ptr<Integrator> makeWhittedIntegrator(const SceneView& view, const IntegratorSettings& settings);
std::unique_ptr<Integrator> makeDistributedIntegrator(const SceneView& view, const IntegratorSettings& settings);
std::unique_ptr<Integrator> makeUniformPathIntegrator(const SceneView& view, const IntegratorSettings& settings);

}  // namespace rt
