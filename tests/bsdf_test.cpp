// The Bsdf (material/bsdf.h) against its own pdf, the closed forms of the model and
// numeric quadrature: chi-square of sample() against pdf(), normalisation of pdf(),
// weight = eval / pdf, reciprocity, directional albedo, Fresnel and Snell, and a sweep
// for NaN and Inf.
#include <doctest/doctest.h>

#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "material/bsdf.h"
#include "material/fresnel.h"
#include "tests/bsdf_checks.h"
#include "tests/chi_square.h"

using namespace rt;
using namespace rt::test;

namespace {

constexpr float kLargestBelowOne = 0x1.fffffep-1f;  // the largest value Rng::next1D returns

Material makeMaterial(const char* name, Spectrum kd, Spectrum ks, float ns, Spectrum km, float ior) {
    Material m;
    m.name = name;
    m.kd = kd;
    m.ks = ks;
    m.ns = ns;
    m.km = km;
    m.ior = ior;
    return m;
}

// Lobe selection probabilities the model prescribes (bsdf.h), for the checks.
struct LobeProbabilities {
    double diffuse, phong, specular;
};
LobeProbabilities lobeProbabilities(const Material& m) {
    const double d = maxComponent(m.kd), p = maxComponent(m.ks), s = maxComponent(m.km);
    const double total = d + p + s;
    return {d / total, p / total, s / total};
}

// Model facts the tests compute on their own: the normals flipped to wo's side, R.
struct Sides {
    Vec3 geometric, shading, mirror;
    bool outside;
};
Sides sidesOf(const Vec3& ng, const Vec3& ns, const Vec3& wo) {
    Sides s;
    s.outside = glm::dot(wo, ng) >= 0.0f;
    s.geometric = s.outside ? ng : -ng;
    s.shading = glm::dot(ns, s.geometric) < 0.0f ? -ns : ns;
    s.mirror = glm::normalize(reflect(wo, s.shading));
    return s;
}

// Power-cosine density in double, from the chord |axis - w| (accurate near the axis).
double powerCosineDensity(const Vec3& axis, const Vec3& w, double n) {
    const DVec3 chord = DVec3(axis) - DVec3(w);
    const double oneMinusCos = 0.5 * glm::dot(chord, chord);
    if (oneMinusCos >= 1.0) return 0.0;
    return (n + 1.0) / (2.0 * kPiD) * std::exp(n * std::log1p(-oneMinusCos));
}

// Directional albedo of the Phong lobe with ks = 1 for R at thetaR from the (geometric =
// shading) normal: (n+2)/(n+1) E[cos theta_i] under the lobe's own density, with the cuts
// cos(R, wi) > 1e-3 and cos theta_i > 1e-6. At normal incidence it is exactly 1 less the
// cut's (1e-3)^(n+2). Midpoint rule in (s, phi) with t = s^4, where t = cos^(n+1)(alpha) is
// uniform under the lobe: the substitution smooths cos(alpha) = t^(1/(n+1)) at t = 0, and
// the integrand's only kink is at the horizon, so the error is O(h^2) ~ 1e-5.
double phongAlbedo(double n, double thetaR) {
    constexpr int kS = 512, kPhi = 256;  // phi over [0, pi], by symmetry
    double sum = 0.0;
    for (int i = 0; i < kS; ++i) {
        const double s = (i + 0.5) / kS;
        const double logCosA = 4.0 * std::log(s) / (n + 1.0);
        const double cosA = std::exp(logCosA);
        if (cosA <= 1e-3) continue;
        const double sinA = std::sqrt(-std::expm1(2.0 * logCosA));
        double ring = 0.0;
        for (int j = 0; j < kPhi; ++j) {
            const double phi = (j + 0.5) / kPhi * kPiD;
            const double cosI = cosA * std::cos(thetaR) + sinA * std::sin(thetaR) * std::cos(phi);
            if (cosI > 1e-6) ring += cosI;
        }
        sum += ring * 4.0 * s * s * s;  // dt = 4 s^3 ds
    }
    return (n + 2.0) / (n + 1.0) * sum / (double(kS) * kPhi);
}

struct MaterialCase {
    const char* name;
    Material material;
};

const Spectrum kZero(0.0f);
const MaterialCase kNonDeltaCases[] = {
    {"diffuse", makeMaterial("diffuse", Spectrum(0.8f, 0.5f, 0.3f), kZero, 1.0f, kZero, -1.0f)},
    {"phong n=1", makeMaterial("phong1", kZero, Spectrum(0.9f), 1.0f, kZero, -1.0f)},
    {"phong n=10", makeMaterial("phong10", kZero, Spectrum(0.9f, 0.6f, 0.3f), 10.0f, kZero, -1.0f)},
    {"phong n=90", makeMaterial("phong90", kZero, Spectrum(0.9f), 90.0f, kZero, -1.0f)},
    {"phong n=1000", makeMaterial("phong1000", kZero, Spectrum(0.9f), 1000.0f, kZero, -1.0f)},
    {"phong n=1e5", makeMaterial("phong1e5", kZero, Spectrum(0.9f), 1e5f, kZero, -1.0f)},
    {"glossy floor", makeMaterial("floor", Spectrum(0.1f), Spectrum(0.7f), 90.0f, kZero, -1.0f)},
    {"diffuse + mirror", makeMaterial("dm", Spectrum(0.3f, 0.2f, 0.1f), kZero, 1.0f, Spectrum(0.6f), -1.0f)},
    {"diffuse + phong + mirror",
     makeMaterial("dpm", Spectrum(0.2f), Spectrum(0.3f), 10.0f, Spectrum(0.4f, 0.3f, 0.2f), -1.0f)},
    {"phong + glass", makeMaterial("pg", kZero, Spectrum(0.3f), 20.0f, Spectrum(0.6f), 1.6f)},
};
// wo at these angles from the geometric normal: exactly normal, oblique, near grazing, and
// seen from behind (135 = 45 from the other side; for glass that is inside).
const float kWoThetas[] = {0.0f, 45.0f, 88.0f, 135.0f};
// Without a shading normal, and with one 25 degrees off the geometric normal.
const Vec3 kShadingNormals[] = {kNormal, directionAt(kNormal, 25.0f, 60.0f)};

}  // namespace

namespace {

using ChiSquares = std::vector<std::pair<std::string, ChiSquareResult>>;

// Monte Carlo estimate of the integral of bsdf.pdf over the sphere and the variance of one
// sample of it, with the defensive mixture q = (uniform sphere + power-cosine lobe about
// axis) / 2, so that pdf / q stays bounded.
std::pair<double, double> pdfIntegral(const Bsdf& bsdf, const Vec3& axis, double n, uint64_t stream) {
    constexpr int kIntegrationSamples = 50000;
    Rng rng(19, stream, 0);
    const Frame lobe(axis);
    double s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < kIntegrationSamples; ++i) {
        const bool uniform = rng.next1D() < 0.5f;
        const Vec2 u = next2D(rng);
        const Vec3 w = uniform ? sampleUniformSphere(u) : lobe.toWorld(samplePowerCosine(u, float(n)));
        const double ratio = bsdf.pdf(w) / (0.5 / (4.0 * kPiD) + 0.5 * powerCosineDensity(axis, w, n));
        s1 += ratio;
        s2 += ratio * ratio;
    }
    const double mean = s1 / kIntegrationSamples;
    return {mean, std::fmax(0.0, s2 / kIntegrationSamples - mean * mean) / kIntegrationSamples};
}

// E[weight] without a shading normal: diffuse kd (its cut at cos 1e-6 removes 1e-12),
// Phong by quadrature, mirror km, glass km (F + (1 - F) / eta^2).
DVec3 flatAlbedo(const Material& m, const Vec3& wo, const Sides& side) {
    const double cosO = glm::dot(wo, side.geometric);
    double specular = 1.0;
    if (m.ior > 0.0f) {
        const float eta = side.outside ? m.ior : 1.0f / m.ior;
        float cosT;
        const double f = fresnelDielectric(float(cosO), eta, cosT);
        specular = f + (1.0 - f) / sqr(eta);
    }
    const double phong = isBlack(m.ks) ? 0.0 : phongAlbedo(m.ns, std::acos(std::fmin(1.0, cosO)));
    return DVec3(m.kd) + DVec3(m.ks) * phong + DVec3(m.km) * specular;
}

// One material, shading normal and wo: kSamples samples checked against pdf(), eval(),
// the delta lobes' rules and the albedo; the chi-square results go to chiSquares, to be
// judged together.
void checkSampling(const MaterialCase& mc, const Vec3& ns, float theta, uint64_t stream, ChiSquares& chiSquares) {
    const Material& m = mc.material;
    const LobeProbabilities prob = lobeProbabilities(m);
    const bool hasPhong = maxComponent(m.ks) > 0.0f;
    const bool flat = ns == kNormal;
    const std::string label =
        std::string(mc.name) + (flat ? "" : ", shading normal") + ", wo at " + std::to_string(int(theta)) + " deg";
    INFO(label);
    const Vec3 wo = directionAt(kNormal, theta, 200.0f);
    const Bsdf bsdf(m, kNormal, ns, wo);
    const Sides side = sidesOf(kNormal, ns, wo);

    // Binned about the geometric normal (the horizon is a cell edge) unless the lobe is
    // too sharp for those cells, and for sharp lobes about R, in a cap holding all but
    // e^-16 of the lobe.
    std::optional<SphericalHistogram> aroundNormal, aroundMirror;
    if (!hasPhong || m.ns < 1000.0f) aroundNormal.emplace(Frame(side.geometric), 16, 32);
    if (hasPhong && m.ns >= 90.0f) aroundMirror.emplace(Frame(side.mirror), 16, 32, 16.0 / (m.ns + 1.0));
    auto add = [&](const Vec3* w) {
        for (std::optional<SphericalHistogram>* h : {&aroundNormal, &aroundMirror}) {
            if (!*h) continue;
            if (w)
                (*h)->add(*w);
            else
                (*h)->addOther();
        }
    };

    Rng rng(17, stream, 0);
    int nonDelta = 0, delta = 0, badDeltas = 0;
    SampleConsistency consistency;
    DVec3 sum(0.0), sumSq(0.0);
    for (int i = 0; i < kSamples; ++i) {
        const float uLobe = rng.next1D();
        BsdfSample s;
        const bool scattered = bsdf.sample(uLobe, next2D(rng), s);
        if (!scattered || s.delta) add(nullptr);
        if (!scattered) continue;
        sum += DVec3(s.weight);
        sumSq += DVec3(s.weight) * DVec3(s.weight);
        if (s.delta) {
            ++delta;
            // Mirror: wi = reflect(wo), weight km / P_spec. Glass: reflect with
            // probability F, else refract with the (eta_wo / eta_wi)^2 factor.
            const bool reflected = glm::dot(s.wi, side.geometric) > 0.0f;
            float choice = 1.0f, scale = 1.0f;
            if (m.ior > 0.0f) {
                const float eta = side.outside ? m.ior : 1.0f / m.ior;
                float cosT;
                const float f = fresnelDielectric(glm::dot(wo, side.shading), eta, cosT);
                choice = reflected ? f : 1.0f - f;
                scale = reflected ? 1.0f : 1.0f / (eta * eta);
            }
            const bool ok = (!reflected || glm::length(s.wi - reflect(wo, side.shading)) < 1e-6f) &&
                            sameDensity(s.pdfW, float(prob.specular) * choice) &&
                            maxComponent(glm::abs(s.weight - m.km * scale / float(prob.specular))) <=
                                1e-6f * maxComponent(s.weight);
            if (!ok) ++badDeltas;
            continue;
        }
        ++nonDelta;
        add(&s.wi);
        if (nonDelta <= kConsistencySamples) consistency.check(bsdf, s);
    }
    CHECK(consistency.pdfMismatches == 0);
    CHECK(consistency.worstWeightError <= 1e-6);
    CHECK(badDeltas == 0);

    const auto pdfW = [&](const Vec3& w) { return bsdf.pdf(w); };
    if (aroundNormal) chiSquares.emplace_back(label + ", cells about n", aroundNormal->test(pdfW));
    if (aroundMirror) chiSquares.emplace_back(label + ", cells about R", aroundMirror->test(pdfW));

    // Without a shading normal no delta sample is lost: the specular lobe is chosen with
    // its probability.
    if (flat) {
        const double p = prob.specular;
        CHECK(std::fabs(double(delta) / kSamples - p) <= kZ * std::sqrt(p * (1.0 - p) / kSamples) + 1e-12);
    }

    // The pdf integrates to the probability that sample() returns a non-delta direction;
    // the binomial variance at the larger of the two estimates (the observed fraction is 0
    // where p ~ 1e-9).
    const auto [integral, integralVar] =
        pdfIntegral(bsdf, hasPhong ? side.mirror : side.shading, hasPhong ? m.ns : 1.0, stream);
    const double fraction = double(nonDelta) / kSamples;
    const double p = std::fmin(1.0, std::fmax(fraction, integral));
    CHECK(std::fabs(integral - fraction) <= kZ * std::sqrt(integralVar + p * (1.0 - p) / kSamples));
    // Exactly normal incidence without a shading normal: no lobe reaches below the
    // horizon, so the pdf integrates to the non-delta selection probability (less the
    // cuts' (1e-3)^(n+1) < 1e-6).
    if (flat && theta == 0.0f)
        CHECK(std::fabs(integral - (prob.diffuse + prob.phong)) <= kZ * std::sqrt(integralVar) + 1e-6);

    // Directional albedo E[weight]: at most kd + ks + km (+ noise), except inside glass,
    // where refraction concentrates radiance by up to ior^2.
    const DVec3 mean = sum / double(kSamples);
    const DVec3 stdError = glm::sqrt(glm::max(sumSq / double(kSamples) - mean * mean, 0.0) / double(kSamples));
    const bool insideGlass = m.ior > 0.0f && !side.outside;
    const DVec3 bound = DVec3(m.kd + m.ks) + DVec3(m.km) * (insideGlass ? double(sqr(m.ior)) : 1.0);
    for (int c = 0; c < 3; ++c) CHECK(mean[c] <= bound[c] + kZ * stdError[c] + 1e-6);
    if (flat) {
        const DVec3 expected = flatAlbedo(m, wo, side);
        for (int c = 0; c < 3; ++c) CHECK(std::fabs(mean[c] - expected[c]) <= kZ * stdError[c] + 2e-5);
    }
    // Pure diffuse: every kept sample weighs exactly kd.
    if (!hasPhong && isBlack(m.km))
        for (int c = 0; c < 3; ++c)
            CHECK(mean[c] == doctest::Approx(m.kd[c] * double(nonDelta) / kSamples).epsilon(1e-6));
}

}  // namespace

TEST_CASE("bsdf: sample() matches pdf(), eval() and the albedo for every non-delta material") {
    ChiSquares chiSquares;
    uint64_t stream = 0;
    for (const MaterialCase& mc : kNonDeltaCases)
        for (const Vec3& ns : kShadingNormals)
            for (float theta : kWoThetas) checkSampling(mc, ns, theta, ++stream, chiSquares);
    const double alpha = sidakAlpha(kAlpha, int(chiSquares.size()));
    for (const auto& labelled : chiSquares) {
        INFO(labelled.first);
        CHECK_MESSAGE(labelled.second.passes(alpha), labelled.second.describe());
    }
}

TEST_CASE("bsdf: Phong albedo at normal incidence is ks; the quadrature agrees") {
    // Albedo at normal incidence (R = n): ks (n+2)/(2 pi) int cos^(n+1) dw = ks exactly,
    // the (n+2)/(2 pi) normalisation of the energy-conserving lobe (Lafortune & Willems 1994).
    for (double n : {1.0, 10.0, 90.0, 1000.0, 1e5}) {
        CAPTURE(n);
        CHECK(phongAlbedo(n, 0.0) == doctest::Approx(1.0).epsilon(1e-5));
        // Tilting R loses the part of the lobe below the horizon (and its cosine).
        CHECK(phongAlbedo(n, 1.2) < 1.0);
    }
}

TEST_CASE("bsdf: reciprocity of f, and what holds for the Phong pdf") {
    // f(wi, wo) = eval_wo(wi) / |cos theta_i|. The Phong lobe is reciprocal although R is
    // built from wo: reflection about n is symmetric and orthogonal, so
    // dot(reflect(wo), wi) = dot(wo, reflect(wi)). Its sampling density is symmetric for the
    // same reason, but a mixture with diffuse is not: the diffuse part is P_d cos(theta_i)/pi.
    Rng rng(23, 0, 0);
    const Frame frame(kNormal);
    for (const MaterialCase& mc : kNonDeltaCases) {
        const Material& m = mc.material;
        if (!isBlack(m.km)) continue;  // delta lobes have no f to compare
        const LobeProbabilities prob = lobeProbabilities(m);
        const bool hasPhong = maxComponent(m.ks) > 0.0f;
        INFO(std::string(mc.name));
        int checked = 0, badF = 0, badPdf = 0;
        for (int k = 0; k < 4000; ++k) {
            const Vec3 wo = frame.toWorld(sampleUniformHemisphere(next2D(rng)));
            const Bsdf forward(m, kNormal, kNormal, wo);
            // wi from the lobe itself, so that sharp lobes are probed where they are not 0.
            BsdfSample s;
            const float uLobe = rng.next1D();
            if (!forward.sample(uLobe, next2D(rng), s)) continue;
            const Vec3 wi = s.wi;
            const Bsdf backward(m, kNormal, kNormal, wi);
            const float cosI = glm::dot(wi, kNormal), cosO = glm::dot(wo, kNormal);
            if (cosI <= 1e-6f || cosO <= 1e-6f) continue;
            // cos(R, wi) in float: half an ulp near 1 plus the chord's rounding; cos^n
            // amplifies its relative error n times. Pairs at the lobe's 1e-3 cut may land on
            // either side of it. Dividing eval's |cos| by the test's own cos costs 2^-22 / cos
            // (a dot product's error) per side.
            const Vec3 chord = glm::normalize(reflect(wo, kNormal)) - wi;
            const float cosR = 1.0f - 0.5f * glm::dot(chord, chord);
            if (hasPhong && std::fabs(cosR - 1e-3f) < 1e-5f) continue;
            const double phongTolerance =
                hasPhong && cosR > 1e-3f
                    ? 2.0 * m.ns * (0x1p-24 + 0x1p-20 * std::sqrt(glm::dot(chord, chord))) / cosR
                    : 0.0;
            const double tolerance = 1e-5 + phongTolerance + 0x1p-21 * (1.0 / cosI + 1.0 / cosO);
            float pdfForward, pdfBackward;
            const double fForward = maxComponent(forward.eval(wi, &pdfForward)) / cosI;
            const double fBackward = maxComponent(backward.eval(wo, &pdfBackward)) / cosO;
            ++checked;
            if (std::fabs(fForward - fBackward) > tolerance * std::fmax(fForward, fBackward)) ++badF;
            // pdf_wo(wi) - pdf_wi(wo) = P_d (cos theta_i - cos theta_o) / pi; the Phong parts cancel.
            const double diffuseAsymmetry = prob.diffuse * (cosI - cosO) / kPiD;
            if (std::fabs(double(pdfForward) - pdfBackward - diffuseAsymmetry) >
                tolerance * std::fmax(pdfForward, pdfBackward))
                ++badPdf;
        }
        CHECK(checked > 2000);
        CHECK(badF == 0);
        CHECK(badPdf == 0);
    }
}

TEST_CASE("fresnel: known values, the angle form of Born & Wolf, and symmetry") {
    const float ior = 1.6f;
    float cosT;
    // Normal incidence: ((n-1)/(n+1))^2 = 0.0532544, from either side.
    CHECK(fresnelDielectric(1.0f, ior, cosT) == doctest::Approx(sqr(0.6 / 2.6)).epsilon(1e-6));
    CHECK(cosT == 1.0f);
    CHECK(fresnelDielectric(1.0f, 1.0f / ior, cosT) == doctest::Approx(sqr(0.6 / 2.6)).epsilon(1e-6));
    // Grazing incidence reflects everything, also at exactly 0 (no 0/0).
    CHECK(fresnelDielectric(0.0f, ior, cosT) == 1.0f);
    CHECK(fresnelDielectric(0.0f, 1.0f / ior, cosT) == 1.0f);
    CHECK(fresnelDielectric(0.0f, 1.0f, cosT) == 1.0f);
    // Brewster's angle, tan(theta_B) = ior: p-polarised reflection vanishes, F = Rs / 2.
    const double thetaB = std::atan(double(ior)), thetaBt = kPiD / 2.0 - thetaB;
    const double rsBrewster = std::sin(thetaB - thetaBt) / std::sin(thetaB + thetaBt);
    CHECK(fresnelDielectric(float(std::cos(thetaB)), ior, cosT) ==
          doctest::Approx(0.5 * rsBrewster * rsBrewster).epsilon(1e-5));
    // Total internal reflection beyond the critical angle asin(1/ior) = 38.68 degrees.
    const double critical = std::asin(1.0 / ior);
    CHECK(fresnelDielectric(float(std::cos(critical + 1e-4)), 1.0f / ior, cosT) == 1.0f);
    CHECK(cosT == 0.0f);
    CHECK(fresnelDielectric(float(std::cos(critical - 1e-3)), 1.0f / ior, cosT) < 1.0f);

    // Against F = (sin^2(i-t)/sin^2(i+t) + tan^2(i-t)/tan^2(i+t)) / 2 in double, both sides,
    // and F(i, eta) = F(t, 1/eta) (the same interface crossed the other way).
    for (int k = 1; k < 90; ++k) {
        for (double eta : {double(ior), 1.0 / ior}) {
            const double i = k * kPiD / 180.0;
            const double sinT = std::sin(i) / eta;
            if (sinT >= 1.0) continue;
            const double t = std::asin(sinT);
            const double rs = std::sin(i - t) / std::sin(i + t), rp = std::tan(i - t) / std::tan(i + t);
            CAPTURE(k);
            CAPTURE(eta);
            CHECK(fresnelDielectric(float(std::cos(i)), float(eta), cosT) == doctest::Approx(0.5 * (rs * rs + rp * rp)).epsilon(2e-5));
            CHECK(cosT == doctest::Approx(std::cos(t)).epsilon(1e-6));
            float cosBack;
            CHECK(fresnelDielectric(cosT, float(1.0 / eta), cosBack) ==
                  doctest::Approx(fresnelDielectric(float(std::cos(i)), float(eta), cosT)).epsilon(2e-5));
        }
    }
}

TEST_CASE("glass: reflection with probability F, Snell's law, and the energy of the weights") {
    // Seen from outside, E[weight] = km (F + (1 - F) / ior^2) < 1; from inside,
    // km (F + (1 - F) ior^2), above 1 unless totally reflected. Both are right for camera
    // paths: radiance (not flux) crossing into a denser medium is compressed into a smaller
    // solid angle by (eta_wo / eta_wi)^2 (Veach 1997 sec. 5.2), and the flux F + (1 - F) = 1
    // is conserved.
    const Material glass = makeMaterial("glass", kZero, kZero, 1.0f, Spectrum(1.0f), 1.6f);
    Rng rng(29, 0, 0);
    for (float theta : {0.0f, 30.0f, 60.0f, 85.0f, 89.9f, 135.0f, 150.0f, 180.0f, 141.0f, 130.0f, 91.0f}) {
        CAPTURE(theta);
        const Vec3 wo = directionAt(kNormal, theta, 33.0f);
        const Bsdf bsdf(glass, kNormal, kNormal, wo);
        const Sides side = sidesOf(kNormal, kNormal, wo);
        const float etaWo = side.outside ? 1.0f : glass.ior, etaWi = side.outside ? glass.ior : 1.0f;
        float cosT;
        const float cosO = glm::dot(wo, side.geometric);
        const double f = fresnelDielectric(cosO, etaWi / etaWo, cosT);
        CHECK(!bsdf.hasNonDelta());
        constexpr int kGlassSamples = 20000;
        int reflected = 0, wrong = 0;
        double sumWeight = 0.0;
        for (int i = 0; i < kGlassSamples; ++i) {
            BsdfSample s;
            const float uLobe = rng.next1D();
            REQUIRE(bsdf.sample(uLobe, next2D(rng), s));
            sumWeight += s.weight.x;
            const float cosI = glm::dot(s.wi, side.geometric);
            bool ok = s.delta && std::fabs(glm::length(s.wi) - 1.0f) < 1e-6f;
            if (cosI > 0.0f) {
                ++reflected;
                ok = ok && glm::length(s.wi - reflect(wo, side.geometric)) < 1e-6f && sameDensity(s.pdfW, float(f)) &&
                     s.weight == Spectrum(1.0f);
            } else {
                // Snell: eta_wo sin(theta_o) = eta_wi sin(theta_i), in the plane of incidence.
                const float sinO = glm::length(glm::cross(wo, side.geometric));
                const float sinI = glm::length(glm::cross(s.wi, side.geometric));
                const float coplanar = glm::dot(glm::cross(wo, side.geometric), s.wi);
                ok = ok && std::fabs(etaWo * sinO - etaWi * sinI) < 2e-6f && std::fabs(coplanar) < 2e-6f &&
                     std::fabs(cosI + cosT) < 2e-6f && sameDensity(s.pdfW, float(1.0 - f)) &&
                     s.weight.x == doctest::Approx(sqr(etaWo / etaWi)).epsilon(1e-6);
            }
            if (!ok) ++wrong;
        }
        CHECK(wrong == 0);
        CHECK(std::fabs(double(reflected) / kGlassSamples - f) <= kZ * std::sqrt(f * (1.0 - f) / kGlassSamples));
        // The weight is 1 or (eta_wo/eta_wi)^2, with probabilities F and 1 - F.
        const double scale = sqr(etaWo / etaWi);
        const double expected = f + (1.0 - f) * scale;
        const double sigma = std::sqrt(f * (1.0 - f) / kGlassSamples) * std::fabs(1.0 - scale);
        CHECK(std::fabs(sumWeight / kGlassSamples - expected) <= kZ * sigma + 1e-6);
        if (side.outside) CHECK(expected <= 1.0);
    }
}

TEST_CASE("glass: total internal reflection returns the reflection only") {
    // Inside ior 1.6 beyond asin(1/1.6) = 38.68 degrees from the normal, for every u.
    const Material glass = makeMaterial("glass", kZero, kZero, 1.0f, Spectrum(1.0f), 1.6f);
    for (float fromNormal : {38.8f, 45.0f, 60.0f, 89.0f, 89.99f}) {
        const Vec3 wo = directionAt(-kNormal, fromNormal, 10.0f);
        const Bsdf bsdf(glass, kNormal, kNormal, wo);
        for (float uLobe : {0.0f, 0.5f, 0.999f, kLargestBelowOne}) {
            CAPTURE(fromNormal);
            CAPTURE(uLobe);
            BsdfSample s;
            REQUIRE(bsdf.sample(uLobe, Vec2(0.5f), s));
            CHECK(s.delta);
            CHECK(s.pdfW == 1.0f);
            CHECK(s.weight == Spectrum(1.0f));
            CHECK(glm::dot(s.wi, kNormal) < 0.0f);  // stays inside
            CHECK(glm::length(s.wi - reflect(wo, -kNormal)) < 1e-6f);
        }
    }
}

TEST_CASE("mirror: ideal reflection weighted km from both sides, no Fresnel") {
    const Material mirror = makeMaterial("mirror", kZero, kZero, 1.0f, Spectrum(0.9f, 0.8f, 0.7f), -1.0f);
    for (float theta : {0.0f, 30.0f, 89.0f, 120.0f, 180.0f}) {
        CAPTURE(theta);
        const Vec3 wo = directionAt(kNormal, theta, 70.0f);
        const Bsdf bsdf(mirror, kNormal, kNormal, wo);
        const Sides side = sidesOf(kNormal, kNormal, wo);
        BsdfSample s;
        REQUIRE(bsdf.sample(0.3f, Vec2(0.1f, 0.9f), s));
        CHECK(s.delta);
        CHECK(s.pdfW == 1.0f);
        CHECK(s.weight == mirror.km);
        CHECK(glm::length(s.wi - reflect(wo, side.geometric)) < 1e-6f);
        CHECK(!bsdf.hasNonDelta());
        CHECK(isBlack(bsdf.eval(s.wi)));
        CHECK(bsdf.pdf(s.wi) == 0.0f);
    }
    // A shading normal can tilt the mirror direction under the surface: absorbed, not leaked.
    const Vec3 tilted = directionAt(kNormal, 50.0f, 0.0f);
    const Vec3 wo = directionAt(kNormal, 80.0f, 180.0f);
    const Bsdf bsdf(mirror, kNormal, tilted, wo);
    REQUIRE(glm::dot(reflect(wo, tilted), kNormal) < 0.0f);
    BsdfSample s;
    CHECK(!bsdf.sample(0.5f, Vec2(0.5f), s));
}

TEST_CASE("bsdf: the Phong lobe is centred on wo mirrored about the shading normal, cut at 1e-3") {
    const Material sharp = kNonDeltaCases[5].material;  // n = 1e5: half-width ~0.2 degrees
    const Vec3 ns = kShadingNormals[1];
    const Vec3 wo = directionAt(kNormal, 30.0f, 200.0f);
    const Bsdf bsdf(sharp, kNormal, ns, wo);
    const Vec3 aboutShading = glm::normalize(reflect(wo, ns));
    REQUIRE(glm::dot(aboutShading, kNormal) > 0.1f);
    CHECK(maxComponent(bsdf.eval(aboutShading)) > 1000.0f);
    CHECK(isBlack(bsdf.eval(glm::normalize(reflect(wo, kNormal)))));

    // f = 0 and pdf = 0 at and below cos(R, wi) = 1e-3 (SmallVCM's EPS_PHONG), not above.
    const Material broad = kNonDeltaCases[1].material;  // n = 1
    const Vec3 woSteep = directionAt(kNormal, 20.0f, 0.0f);
    const Bsdf lobe(broad, kNormal, kNormal, woSteep);
    const Vec3 mirror = glm::normalize(reflect(woSteep, kNormal));
    const Vec3 across = glm::normalize(glm::cross(mirror, glm::cross(kNormal, mirror)));  // toward n
    for (float cosR : {0.9e-3f, 1.1e-3f}) {
        CAPTURE(cosR);
        const Vec3 wi = glm::normalize(cosR * mirror + std::sqrt(1.0f - cosR * cosR) * across);
        REQUIRE(glm::dot(wi, kNormal) > 0.1f);
        const bool inside = cosR > 1e-3f;
        CHECK(isBlack(lobe.eval(wi)) != inside);
        CHECK((lobe.pdf(wi) > 0.0f) == inside);
    }
}

TEST_CASE("bsdf: shading normals never send a sample to the wrong side of the surface") {
    // Reflections (mirror, glass, diffuse, Phong) stay on wo's side of the geometric
    // normal and refractions cross it; a direction a tilted shading normal would send the
    // other way is absorbed instead.
    const Material materials[] = {makeMaterial("glass", kZero, kZero, 1.0f, Spectrum(1.0f), 1.6f),
                                  kNonDeltaCases[8].material, kNonDeltaCases[9].material};
    Rng rng(37, 0, 0);
    int leaks = 0, absorbed = 0;
    for (int k = 0; k < 20000; ++k) {
        const Material& m = materials[k % std::size(materials)];
        const Vec3 ns = directionAt(kNormal, 70.0f, 360.0f * rng.next1D());
        const Vec3 wo = sampleUniformSphere(next2D(rng));
        const Sides side = sidesOf(kNormal, ns, wo);
        const Bsdf bsdf(m, kNormal, ns, wo);
        const float uLobe = rng.next1D();
        BsdfSample s;
        if (!bsdf.sample(uLobe, next2D(rng), s)) {
            ++absorbed;
            continue;
        }
        const bool sameSide = glm::dot(s.wi, side.geometric) > 0.0f;
        const bool reflection = !s.delta || glm::length(s.wi - reflect(wo, side.shading)) < 1e-5f;
        if (sameSide != reflection) ++leaks;
    }
    CHECK(leaks == 0);
    CHECK(absorbed > 1000);  // the tilt is strong enough to matter
}

TEST_CASE("bsdf: lobe probabilities, grazing wo, black materials, continuation") {
    const Material floor = kNonDeltaCases[6].material;
    const Bsdf atFloor(floor, kNormal, kNormal, directionAt(kNormal, 30.0f, 0.0f));
    CHECK(atFloor.continuationProbability() == doctest::Approx(0.8f));
    CHECK(atFloor.hasNonDelta());
    CHECK(!atFloor.isBlack());

    const Material glass = makeMaterial("glass", kZero, kZero, 1.0f, Spectrum(1.0f), 1.6f);
    CHECK(Bsdf(glass, kNormal, kNormal, kNormal).continuationProbability() == 1.0f);

    // Emitters and other black materials scatter nothing and never sample.
    const Material black = makeMaterial("emitter", kZero, kZero, 1.0f, kZero, -1.0f);
    const Bsdf none(black, kNormal, kNormal, kNormal);
    BsdfSample s;
    CHECK(none.isBlack());
    CHECK(!none.hasNonDelta());
    CHECK(none.continuationProbability() == 0.0f);
    CHECK(!none.sample(0.5f, Vec2(0.5f), s));
    CHECK(isBlack(none.eval(kNormal)));

    // wo within 1e-6 of the tangent plane: diffuse and Phong are off, the mirror is not.
    const Material diffuseMirror = kNonDeltaCases[7].material;
    const Vec3 tangent = Frame(kNormal).s;
    const Vec3 grazing = glm::normalize(tangent + 5e-7f * kNormal);
    const Bsdf atGrazing(diffuseMirror, kNormal, kNormal, grazing);
    CHECK(!atGrazing.hasNonDelta());
    CHECK(!atGrazing.isBlack());
    CHECK(atGrazing.pdf(kNormal) == 0.0f);
    CHECK(atGrazing.sample(0.1f, Vec2(0.5f), s));
    CHECK(s.delta);
}

TEST_CASE("bsdf: no NaN or Inf for 1e5 random and edge (wo, wi, u), n up to 1e5") {
    std::vector<Material> materials;
    for (const MaterialCase& mc : kNonDeltaCases) materials.push_back(mc.material);
    materials.push_back(makeMaterial("mirror", kZero, kZero, 1.0f, Spectrum(1.0f), -1.0f));
    materials.push_back(makeMaterial("glass", kZero, kZero, 1.0f, Spectrum(1.0f), 1.6f));
    materials.push_back(makeMaterial("index 1", kZero, kZero, 1.0f, Spectrum(1.0f), 1.0f));
    materials.push_back(makeMaterial("black", kZero, kZero, 1.0f, kZero, -1.0f));
    materials.push_back(makeMaterial("all lobes", Spectrum(0.2f), Spectrum(0.3f), 1e5f, Spectrum(0.5f), 1.6f));

    const Vec3 tangent = Frame(kNormal).s;
    const Vec3 shadingNormals[] = {kNormal, directionAt(kNormal, 25.0f, 60.0f), directionAt(kNormal, 89.9f, 10.0f),
                                   -kNormal, tangent};
    std::vector<Vec3> edges = {kNormal, -kNormal, tangent, -tangent, shadingNormals[1], shadingNormals[2]};
    for (float c : {1e-7f, 1e-6f, 2e-6f, 1e-3f}) {
        edges.push_back(glm::normalize(tangent + c * kNormal));
        edges.push_back(glm::normalize(tangent - c * kNormal));
    }
    const float edgeU[] = {0.0f, 0.5f, kLargestBelowOne};

    Rng rng(31, 0, 0);
    auto pickDirection = [&](const Vec3& wo) {
        switch (rng.nextU32() % 4) {
            case 0: return edges[rng.nextU32() % edges.size()];
            case 1: {
                const Vec3 related[] = {wo, -wo, reflect(wo, kNormal), glm::normalize(reflect(wo, kNormal) + 1e-4f * tangent)};
                return related[rng.nextU32() % std::size(related)];
            }
            default: return sampleUniformSphere(next2D(rng));
        }
    };
    auto pickU = [&] { return rng.nextU32() % 4 == 0 ? edgeU[rng.nextU32() % std::size(edgeU)] : rng.next1D(); };

    int bad = 0;
    std::string firstBad;
    for (int k = 0; k < 100000; ++k) {
        const Material& m = materials[size_t(k) % materials.size()];
        const Vec3& ns = shadingNormals[rng.nextU32() % std::size(shadingNormals)];
        const Vec3 wo = rng.nextU32() % 2 ? edges[rng.nextU32() % edges.size()] : sampleUniformSphere(next2D(rng));
        const Vec3 wi = pickDirection(wo);
        const Bsdf bsdf(m, kNormal, ns, wo);
        float pdfW;
        const Spectrum value = bsdf.eval(wi, &pdfW);
        bool ok = isFinite(value) && value.x >= 0.0f && value.y >= 0.0f && value.z >= 0.0f &&
                  std::isfinite(pdfW) && pdfW >= 0.0f && sameDensity(bsdf.pdf(wi), pdfW) &&
                  bsdf.continuationProbability() >= 0.0f && bsdf.continuationProbability() <= 1.0f;
        BsdfSample s;
        const float uLobe = pickU();
        const float ux = pickU();
        const Vec2 u(ux, pickU());
        if (bsdf.sample(uLobe, u, s)) {
            ok = ok && isFinite(s.wi) && std::fabs(glm::length(s.wi) - 1.0f) < 1e-5f && isFinite(s.weight) &&
                 s.weight.x >= 0.0f && s.weight.y >= 0.0f && s.weight.z >= 0.0f && std::isfinite(s.pdfW) &&
                 s.pdfW > 0.0f;
        }
        if (!ok && bad++ == 0) {
            firstBad = "material " + m.name + ", k = " + std::to_string(k);
        }
    }
    CHECK_MESSAGE(bad == 0, firstBad);
}
