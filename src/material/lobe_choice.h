// Picking one of a BSDF's lobes with one random number, as Bsdf and MicrofacetBsdf do:
// by their selection probabilities, the rest of the number reused within the lobe.
#pragma once
#include "core/math.h"

namespace rt {

// The largest float below one: a remapped random number must stay in [0, 1).
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// The lobe uLobe in [0, 1) picks: the first whose cumulative probability exceeds it, the
// last with a non-zero probability taking whatever rounding leaves between the sum of
// the probabilities and one. start receives the cumulative probability below the lobe.
// Returns N when every probability is zero.
template <int N>
int chooseLobe(const float (&prob)[N], float uLobe, float& start) {
    int lobe = N;
    start = 0.0f;
    float cdf = 0.0f;
    for (int l = 0; l < N; ++l) {
        if (prob[l] <= 0.0f) continue;
        lobe = l;
        start = cdf;
        cdf += prob[l];
        if (uLobe < cdf) break;
    }
    return lobe;
}

// uLobe rescaled to [0, 1) within the chosen lobe's interval [start, start + prob).
inline float withinLobe(float uLobe, float start, float prob) {
    return minOf((uLobe - start) / prob, kOneMinusEpsilon);
}

}  // namespace rt
