// Path tracing (Kajiya 1986) as the lecture builds it (sec. 5-6): one secondary ray
// per vertex, BSDF importance sampling, Russian roulette with the reflectance as
// survival probability, and three ways to count light arriving at a vertex:
//   BsdfOnly  - implicit: only when a path hits an emitter (pt-bsdf);
//   LightOnly - explicit: a shadow ray to one light picked by power for direct light,
//               emitters hit by the path count only after a delta bounce (pt-nee);
//   Mis       - both, weighted by the balance or power heuristic, with the roulette
//               and light-selection probabilities inside the densities (pt-mis).
#pragma once
#include "integrator/integrator.h"
#include "scene/features.h"

namespace rt {

enum class LightStrategy { BsdfOnly, LightOnly, Mis };

// Hard cap on path length: a safety net only, counted when hit. The bias it causes
// on a furnace of albedo rho is at most rho^cap of the answer (rho = 0.999: e^-65).
constexpr int kMaxPathSegments = 1 << 16;

// The kernel (integrator/kernel.h) makePathIntegrator runs for a scene of these
// features: the generic one (the build's, kernel.h) under settings.forceGeneric, else the
// smallest that covers them. makePathIntegrator returns nullptr when the build has no such kernel.
unsigned pathKernel(const Features& features, const IntegratorSettings& settings);

std::unique_ptr<Integrator> makePathIntegrator(LightStrategy strategy, const SceneView& view,
                                               const IntegratorSettings& settings);

}  // namespace rt
