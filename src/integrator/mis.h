// Multiple importance sampling weights (Veach & Guibas 1995): the weight of a
// sample drawn by technique a when technique b could also have produced it.
// Written as ratios so that huge densities (tiny lights) neither overflow nor
// produce inf/inf.
#pragma once
#include "integrator/integrator.h"

namespace rt {

// Balance heuristic pa / (pa + pb) (eq. 9 of the paper), or power heuristic with
// beta = 2, pa^2 / (pa^2 + pb^2).
inline float misWeight(MisHeuristic h, float pdfA, float pdfB) {
    if (!(pdfA > 0.0f)) return 0.0f;
    const float r = pdfB / pdfA;
    return h == MisHeuristic::Balance ? 1.0f / (1.0f + r) : 1.0f / (1.0f + r * r);
}

}  // namespace rt
