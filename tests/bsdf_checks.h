// What the BSDF tests (tests/bsdf_test.cpp, tests/microfacet_test.cpp) share: their
// statistical levels, the tilted normal they work around, and small direction helpers.
#pragma once
#include <cmath>

#include "core/frame.h"
#include "core/rng.h"
#include "material/bsdf.h"

namespace rt::test {

// Statistical checks accept |estimate - expectation| <= kZ standard errors. The seeds are
// fixed, so every check is deterministic; kZ = 4.5 (two-sided normal tail 7e-6) keeps the
// chance that a correct BSDF fails one of the few hundred such checks below 1% per seed.
constexpr double kZ = 4.5;
constexpr double kAlpha = 0.01;  // for all chi-square tests of a file together (Sidak-corrected)
constexpr int kSamples = 100000;
constexpr int kConsistencySamples = 10000;  // of those, checked for weight = eval / pdf
constexpr double kPiD = 3.14159265358979323846;

// Tilted, so that nothing leans on an axis-aligned frame.
inline const Vec3 kNormal = glm::normalize(Vec3(0.3f, -0.5f, 0.8f));

// The unit direction at polar angle theta (degrees) from n, azimuth phi in Frame(n);
// theta = 0 gives n itself, bit for bit.
inline Vec3 directionAt(const Vec3& n, float thetaDeg, float phiDeg) {
    if (thetaDeg == 0.0f) return n;
    const float theta = glm::radians(thetaDeg), phi = glm::radians(phiDeg);
    return glm::normalize(Frame(n).toWorld(
        Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta))));
}

// pdf() and eval()'s pdfW run the very code sample() runs, so they agree bitwise when
// the compiler contracts no float expressions (the Makefile's -ffp-contract=off). This
// allows what fused multiply-adds chosen per call site can change: a few ulps, and a
// dot product's rounding (~2^-23) in the cosine of a near-tangent direction.
inline bool sameDensity(float a, float b) {
    return std::fabs(a - b) <= 1e-6f * std::fmax(std::fabs(a), std::fabs(b)) + 1e-7f;
}

inline Vec2 next2D(Rng& rng) {
    const float x = rng.next1D();
    return Vec2(x, rng.next1D());
}

// For a non-delta sample s of bsdf: pdf() and eval()'s pdfW are s.pdfW (sameDensity), and
// s.weight is eval / pdf; counts the mismatches and keeps the largest relative weight error.
struct SampleConsistency {
    int pdfMismatches = 0;
    double worstWeightError = 0.0;

    template <class AnyBsdf>
    void check(const AnyBsdf& bsdf, const BsdfSample& s) {
        float evalPdfW;
        const Spectrum value = bsdf.eval(s.wi, &evalPdfW);
        if (!sameDensity(evalPdfW, s.pdfW) || !sameDensity(bsdf.pdf(s.wi), s.pdfW)) ++pdfMismatches;
        const Spectrum expected = value / evalPdfW;
        worstWeightError = std::fmax(worstWeightError, maxComponent(glm::abs(s.weight - expected)) /
                                                           std::fmax(maxComponent(expected), 1e-30f));
    }
};

}  // namespace rt::test
