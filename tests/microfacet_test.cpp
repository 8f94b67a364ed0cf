// MicrofacetBsdf (material/microfacet_bsdf.h) and the GGX distribution (material/ggx.h),
// verified as pbrt-v4 and Mitsuba verify theirs: chi-square of every sampling routine
// against its pdf, the pdf's integral, weight = eval / pdf, f against the closed forms
// written out again in double, reciprocity, white-furnace energy with the bounds single
// scattering must obey, roughness 0 as the smooth lobes bit for bit, and a NaN sweep.
#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/warp.h"
#include "material/fresnel.h"
#include "material/microfacet_bsdf.h"
#include "tests/bsdf_checks.h"
#include "tests/chi_square.h"

using namespace rt;
using namespace rt::test;

namespace {

Material roughMirror(Spectrum km, float roughness) {
    Material m;
    m.km = km;
    m.roughness = roughness;
    return m;
}
Material roughGlass(float ior, float roughness) {
    Material m;
    m.km = Spectrum(1.0f);
    m.ior = ior;
    m.roughness = roughness;
    return m;
}
Material metallicRoughness(Spectrum base, float metallic, float roughness) {
    Material m;
    m.kd = base;
    m.metallic = metallic;
    m.roughness = roughness;
    return m;
}
Material diffuseUnderRoughMirror(float roughness) {
    Material m;
    m.kd = Spectrum(0.3f, 0.2f, 0.1f);
    m.km = Spectrum(0.6f);
    m.roughness = roughness;
    return m;
}

struct Case {
    std::string name;
    Material material;
};

std::vector<Case> samplingCases() {
    std::vector<Case> cases;
    for (float r : {0.05f, 0.3f, 0.6f, 1.0f}) {
        const std::string rough = " r=" + std::to_string(r).substr(0, 4);
        cases.push_back({"rough mirror" + rough, roughMirror(Spectrum(0.9f, 0.7f, 0.5f), r)});
        cases.push_back({"rough glass" + rough, roughGlass(1.5f, r)});
        cases.push_back({"metal" + rough, metallicRoughness(Spectrum(0.9f, 0.6f, 0.3f), 1.0f, r)});
        cases.push_back({"plastic" + rough, metallicRoughness(Spectrum(0.2f, 0.5f, 0.8f), 0.0f, r)});
        cases.push_back({"half metal" + rough, metallicRoughness(Spectrum(0.7f), 0.5f, r)});
        cases.push_back({"diffuse + rough mirror" + rough, diffuseUnderRoughMirror(r)});
    }
    return cases;
}

// wo from the geometric normal: normal, oblique, grazing, and from behind (inside glass).
const float kWoThetas[] = {0.0f, 45.0f, 85.0f, 135.0f};

using ChiSquares = std::vector<std::pair<std::string, ChiSquareResult>>;

// The cap about a lobe's axis, in 1 - cos, that holds it resolved: 50 alpha^2 is an
// angle of 10 alpha (the GGX lobe's half width in wi is about 2 alpha); a GGX half vector
// leaves it with probability about 1 / (1 + 25) = 4% (P(tan theta_h > t) = alpha^2 /
// (alpha^2 + t^2)), which the histogram's rest-of-sphere cell then counts.
double capFor(float alpha) { return 50.0 * double(alpha) * alpha; }

// A cap histogram tests the density inside its cap only: every other direction counts as
// "other" (with what is absorbed), so that the cubature never has to integrate the
// material's broad lobes (a diffuse base, the other event of glass) over the coarse cells
// of the rest of the sphere, cut by the horizon, where it errs by 1e-3 of their mass. The
// test is SphericalHistogram::add's.
struct CapTest {
    DVec3 axis;
    double cap;
    bool upper;  // which side of n the cap tests
    bool contains(const Vec3& w, const Vec3& n) const {
        if ((glm::dot(w, n) > 0.0f) != upper) return false;
        const DVec3 chord = glm::normalize(DVec3(w)) - axis;
        return 0.5 * glm::dot(chord, chord) < cap;
    }
};

void checkSampling(const Case& c, float theta, uint64_t stream, ChiSquares& chiSquares) {
    const Material& m = c.material;
    const std::string label = c.name + ", wo at " + std::to_string(int(theta)) + " deg";
    INFO(label);
    const Vec3 wo = directionAt(kNormal, theta, 200.0f);
    const MicrofacetBsdf bsdf(m, kNormal, kNormal, wo);
    const bool outside = glm::dot(wo, kNormal) > 0.0f;
    const Vec3 n = outside ? kNormal : -kNormal;
    const float alpha = ggxAlpha(m.roughness);
    const bool glass = m.ior > 0.0f;
    const float eta = outside ? m.ior : 1.0f / m.ior;
    const float cosO = glm::dot(wo, n);

    // Cells about n for lobes the 16 x 32 grid resolves; about the mirror and the refracted
    // direction (each histogram with its side of the surface only) for sharp ones.
    // Refraction into glass narrows the lobe (by about (eta - 1) / eta at normal incidence),
    // so glass needs a wider one for the cells about n.
    std::optional<SphericalHistogram> aroundNormal, aroundMirror, aroundRefracted;
    std::optional<CapTest> mirrorCap, refractedCap;
    if (alpha >= (glass ? 0.2f : 0.05f)) aroundNormal.emplace(Frame(n), 16, 32);
    if (capFor(alpha) < 1.0) {
        const Vec3 mirror = reflect(wo, n);
        aroundMirror.emplace(Frame(mirror), 16, 32, capFor(alpha));
        mirrorCap = CapTest{glm::normalize(DVec3(mirror)), capFor(alpha), true};
        float cosT;
        if (glass && fresnelDielectric(cosO, eta, cosT) < 1.0f) {
            const Vec3 refracted = glm::normalize(refract(wo, n, eta, cosO, cosT));
            aroundRefracted.emplace(Frame(refracted), 16, 32, capFor(alpha));
            refractedCap = CapTest{glm::normalize(DVec3(refracted)), capFor(alpha), false};
        }
    }

    Rng rng(29, stream, 0);
    int scattered = 0;
    SampleConsistency consistency;
    for (int i = 0; i < kSamples; ++i) {
        BsdfSample s;
        const float uLobe = rng.next1D();
        const bool ok = bsdf.sample(uLobe, next2D(rng), s);
        if (aroundNormal) ok ? aroundNormal->add(s.wi) : aroundNormal->addOther();
        if (aroundMirror) ok && mirrorCap->contains(s.wi, n) ? aroundMirror->add(s.wi) : aroundMirror->addOther();
        if (aroundRefracted)
            ok && refractedCap->contains(s.wi, n) ? aroundRefracted->add(s.wi) : aroundRefracted->addOther();
        if (!ok) continue;
        CHECK_FALSE(s.delta);
        ++scattered;
        if (scattered <= kConsistencySamples) consistency.check(bsdf, s);
    }
    CHECK(consistency.pdfMismatches == 0);
    CHECK(consistency.worstWeightError <= 1e-6);

    const auto pdfW = [&](const Vec3& w) { return bsdf.pdf(w); };
    const auto inCap = [&](const CapTest& cap) {
        return [&bsdf, &n, cap](const Vec3& w) { return cap.contains(w, n) ? bsdf.pdf(w) : 0.0f; };
    };
    if (aroundMirror) chiSquares.emplace_back(label + ", cells about R", aroundMirror->test(inCap(*mirrorCap)));
    if (aroundRefracted)
        chiSquares.emplace_back(label + ", cells about T", aroundRefracted->test(inCap(*refractedCap)));
    if (!aroundNormal) return;
    double integral;
    chiSquares.emplace_back(label + ", cells about n", aroundNormal->test(pdfW, &integral));
    // The pdf integrates to the probability that sample() returns a direction, at most 1:
    // binomial noise plus the cubature's 2e-3 (chi_square.h).
    const double fraction = double(scattered) / kSamples;
    const double p = std::fmin(1.0, std::fmax(fraction, integral));
    CHECK(std::fabs(integral - fraction) <= kZ * std::sqrt(p * (1.0 - p) / kSamples) + 3e-3);
    CHECK(integral <= 1.0 + 3e-3);
}

}  // namespace

TEST_CASE("microfacet: sample() matches pdf() and eval() (chi-square), the pdf integrates to at most 1") {
    ChiSquares chiSquares;
    uint64_t stream = 0;
    for (const Case& c : samplingCases())
        for (float theta : kWoThetas) checkSampling(c, theta, ++stream, chiSquares);
    const double alpha = sidakAlpha(kAlpha, int(chiSquares.size()));
    for (const auto& labelled : chiSquares) {
        INFO(labelled.first);
        CHECK_MESSAGE(labelled.second.passes(alpha), labelled.second.describe());
    }
}

namespace {

// The model's closed forms, written out again in double from angles (tan^2 and cos^4, as
// the papers give them), independently of ggx.h's component forms.
struct Closed {
    double alpha;
    double d(double cosH) const {
        if (cosH <= 0.0) return 0.0;
        const double c2 = cosH * cosH, tan2 = (1.0 - c2) / c2, a2 = alpha * alpha;
        return 1.0 / (kPiD * a2 * c2 * c2 * sqr(1.0 + tan2 / a2));
    }
    double lambda(double cosW) const {
        const double c2 = cosW * cosW;
        return 0.5 * (-1.0 + std::sqrt(1.0 + alpha * alpha * (1.0 - c2) / c2));
    }
    double g1(double cosW) const { return 1.0 / (1.0 + lambda(cosW)); }
    double g2(double cosO, double cosI) const { return 1.0 / (1.0 + lambda(cosO) + lambda(cosI)); }
    static double sqr(double x) { return x * x; }
};

double schlick(double f0, double cosTheta) { return f0 + (1.0 - f0) * std::pow(1.0 - cosTheta, 5.0); }

// f(wo, wi) (without the cosine) of the model in scene/scene.h, per channel, in double.
// Flat surface (normal n), wo on n's side.
DVec3 closedF(const Material& m, const DVec3& n, const DVec3& wo, const DVec3& wi) {
    const Closed ggx{double(ggxAlpha(m.roughness))};
    const double cosO = glm::dot(wo, n), cosI = glm::dot(wi, n);
    if (cosI > 0.0) {
        const DVec3 h = glm::normalize(wo + wi);
        const double vh = glm::dot(wo, h);
        const double specular = ggx.d(glm::dot(h, n)) * ggx.g2(cosO, cosI) / (4.0 * cosO * cosI);
        if (m.metallicRoughness()) {
            // glTF 2.0 spec, appendix B, literally: mix(dielectric_brdf, metal_brdf, metallic).
            DVec3 f;
            for (int c = 0; c < 3; ++c) {
                const double base = m.kd[c], fd = schlick(0.04, vh);
                const double dielectric = (1.0 - fd) * base / kPiD + fd * specular;
                const double metal = schlick(base, vh) * specular;
                f[c] = (1.0 - m.metallic) * dielectric + m.metallic * metal;
            }
            return f;
        }
        double fresnel = 1.0;
        if (m.ior > 0.0f) {
            float cosT;
            fresnel = fresnelDielectric(float(vh), m.ior, cosT);
        }
        return DVec3(m.km) * (fresnel * specular);
    }
    if (!(m.ior > 0.0f)) return DVec3(0.0);
    // Walter et al. 2007 eq. 21 for radiance: eta_o = 1 (wo's side), eta_i = ior, with the
    // (eta_o / eta_i)^2 of radiance, and h = -(eta_i wi + eta_o wo) normalised to n's side.
    const double etaI = m.ior, etaO = 1.0;
    DVec3 h = glm::normalize(-(etaI * wi + etaO * wo));
    if (glm::dot(h, n) < 0.0) h = -h;
    const double ih = glm::dot(wi, h), oh = glm::dot(wo, h);
    if (oh <= 0.0 || ih >= 0.0) return DVec3(0.0);
    float cosT;
    const double fresnel = fresnelDielectric(float(oh), m.ior, cosT);
    const double ft = std::fabs(ih) * oh * etaO * etaO * (1.0 - fresnel) * ggx.g2(cosO, std::fabs(cosI)) *
                      ggx.d(glm::dot(h, n)) / (cosO * std::fabs(cosI) * Closed::sqr(etaI * ih + etaO * oh));
    return DVec3(m.km) * ft;
}

std::vector<Case> closedFormCases() {
    std::vector<Case> cases;
    for (float r : {0.3f, 0.6f, 1.0f}) {
        cases.push_back({"rough mirror", roughMirror(Spectrum(0.9f, 0.7f, 0.5f), r)});
        cases.push_back({"rough glass", roughGlass(1.5f, r)});
        cases.push_back({"metal", metallicRoughness(Spectrum(0.9f, 0.6f, 0.3f), 1.0f, r)});
        cases.push_back({"plastic", metallicRoughness(Spectrum(0.2f, 0.5f, 0.8f), 0.0f, r)});
        cases.push_back({"half metal", metallicRoughness(Spectrum(0.7f, 0.4f, 0.1f), 0.5f, r)});
    }
    return cases;
}

}  // namespace

TEST_CASE("microfacet: eval is f |cos_i| of the closed forms (Walter 2007, Heitz 2014, glTF appendix B)") {
    Rng rng(31, 0, 0);
    const Frame frame(kNormal);
    for (const Case& c : closedFormCases()) {
        INFO(c.name << " r=" << c.material.roughness);
        int checked = 0, bad = 0;
        for (int k = 0; k < 4000; ++k) {
            const Vec3 wo = frame.toWorld(sampleUniformHemisphere(next2D(rng)));
            if (glm::dot(wo, kNormal) < 0.02f) continue;
            const MicrofacetBsdf bsdf(c.material, kNormal, kNormal, wo);
            // Half the directions from the lobe itself, half uniform on the sphere.
            BsdfSample s;
            Vec3 wi = sampleUniformSphere(next2D(rng));
            const float uLobe = rng.next1D();
            if (k % 2 && bsdf.sample(uLobe, next2D(rng), s)) wi = s.wi;
            const double cosI = glm::dot(DVec3(wi), DVec3(kNormal));
            if (std::fabs(cosI) < 0.02) continue;
            const DVec3 expected = closedF(c.material, DVec3(kNormal), DVec3(wo), DVec3(wi)) * std::fabs(cosI);
            const DVec3 value(bsdf.eval(wi));
            ++checked;
            // Float against double: a few ulps per operation, and the half vector's rounding
            // (~1e-7 rad) through D's slope.
            for (int ch = 0; ch < 3; ++ch)
                if (std::fabs(value[ch] - expected[ch]) > 1e-4 * std::fabs(expected[ch]) + 1e-7) ++bad;
        }
        CHECK(checked > 2500);
        CHECK(bad == 0);
    }
}

TEST_CASE("microfacet: reciprocity of f, with (eta_o / eta_i)^2 across the dielectric") {
    // f(wo -> wi) = f(wi -> wo) for reflection; for radiance through an interface
    // f(wo -> wi) / eta_wo^2 = f(wi -> wo) / eta_wi^2 (Veach 1997 eq. 5.14).
    Rng rng(37, 0, 0);
    const Frame frame(kNormal);
    std::vector<Case> cases = closedFormCases();
    cases.push_back({"diffuse + rough mirror", diffuseUnderRoughMirror(0.4f)});
    cases.push_back({"rough glass r=0.05", roughGlass(1.5f, 0.05f)});
    cases.push_back({"metal r=0.05", metallicRoughness(Spectrum(0.9f, 0.6f, 0.3f), 1.0f, 0.05f)});
    for (const Case& c : cases) {
        INFO(c.name << " r=" << c.material.roughness);
        int checked = 0, bad = 0;
        for (int k = 0; k < 4000; ++k) {
            const Vec3 wo = frame.toWorld(sampleUniformHemisphere(next2D(rng)));
            const MicrofacetBsdf forward(c.material, kNormal, kNormal, wo);
            BsdfSample s;
            const float uLobe = rng.next1D();
            if (!forward.sample(uLobe, next2D(rng), s)) continue;
            const Vec3 wi = s.wi;
            const float cosO = glm::dot(wo, kNormal), cosI = glm::dot(wi, kNormal);
            if (std::fabs(cosI) <= 1e-2f || cosO <= 1e-2f) continue;
            const MicrofacetBsdf backward(c.material, kNormal, kNormal, wi);
            const bool through = cosI < 0.0f;
            const double etaO = 1.0, etaI = through ? c.material.ior : 1.0;
            const double fForward = maxComponent(forward.eval(wi)) / std::fabs(cosI) / (etaO * etaO);
            const double fBackward = maxComponent(backward.eval(wo)) / cosO / (etaI * etaI);
            // Float rounding: a few ulps per operation; the half vector built in float on
            // each side differs by ~2e-7 rad, which D's slope (up to 2 / alpha) amplifies;
            // and 1 - F near the critical angle: seen from inside, cos(wo, h) comes from
            // cos(wi, h) (error ~1.3e-7 = sin * 2e-7 rad) times d cos_o / d cos_i =
            // eta^2 cos_i / cos_o, and 1 - F ~ cos_o there: a relative error of about
            // 2.2e-7 / cos_o^2, allowed twice over.
            const DVec3 h = glm::normalize(DVec3(wo) + (through ? etaI : 1.0) * DVec3(wi));
            const double oh = std::fabs(glm::dot(h, DVec3(wo)));
            const double tolerance =
                1e-4 + 1e-6 / ggxAlpha(c.material.roughness) + (through ? 5e-7 / (oh * oh) : 0.0);
            ++checked;
            if (std::fabs(fForward - fBackward) > tolerance * std::fmax(fForward, fBackward) + 1e-7) ++bad;
        }
        CHECK(checked > 2000);
        CHECK(bad == 0);
    }
}

namespace {

// Midpoint rule in (1 - cos theta_i, phi) over the sphere about n of closedF |cos_i|,
// scaled by eta_i^2 / eta_o^2 on the far side of glass: the energy that leaves.
double closedAlbedo(const Material& m, const DVec3& n, const DVec3& wo) {
    constexpr int kU = 3000, kPhi = 384;
    const Frame frame{Vec3(n)};
    const DVec3 s(frame.s), t(frame.t);
    double sum = 0.0;
    for (int i = 0; i < kU; ++i) {
        const double u = (i + 0.5) * 2.0 / kU, cosI = 1.0 - u;
        const double sinI = std::sqrt(std::fmax(0.0, 1.0 - cosI * cosI));
        const double scale = cosI < 0.0 ? sqr(double(m.ior)) : 1.0;
        for (int j = 0; j < kPhi; ++j) {
            const double phi = (j + 0.5) * 2.0 * kPiD / kPhi;
            const DVec3 wi = sinI * (std::cos(phi) * s + std::sin(phi) * t) + cosI * n;
            sum += closedF(m, n, wo, wi).x * std::fabs(cosI) * scale;
        }
    }
    return sum * (2.0 / kU) * (2.0 * kPiD / kPhi);
}

}  // namespace

TEST_CASE("microfacet: white furnace, single scattering's energy against its bounds") {
    // With F = 1 (a rough mirror with km = 1, a metal of base colour 1) and for the rough
    // dielectric counting what it transmits as energy (times eta_wi^2 / eta_wo^2, undoing
    // radiance's scaling), the VNDF sample's weight is G2(wo, wi) / G1(wo) (Heitz 2018
    // sec. 2), and for the height-correlated G2 = 1 / (1 + L_o + L_i):
    //   G1(wo) G1(wi) = 1 / ((1 + L_o)(1 + L_i)) <= G2 <= 1 / (1 + L_o) = G1(wo),
    // so every weight lies in [G1(wi), 1], and the directional albedo E(wo) in
    // [E[G1(wi)], 1]: single scattering never creates energy, and loses at most what
    // masking of the outgoing direction hides. The loss (1 - E) is what light scattered
    // more than once between microfacets would carry; scenes/README.md gives it.
    const Frame frame(kNormal);
    const std::vector<std::pair<std::string, Material>> materials = {
        {"rough mirror km=1", roughMirror(Spectrum(1.0f), 0.0f)},
        {"metal base 1", metallicRoughness(Spectrum(1.0f), 1.0f, 0.0f)},
        {"rough glass 1.5", roughGlass(1.5f, 0.0f)},
    };
    for (const auto& [name, base] : materials) {
        for (float r : {0.05f, 0.3f, 0.6f, 1.0f}) {
            Material m = base;
            m.roughness = r;
            const Closed closed{double(ggxAlpha(r))};
            std::string row = name + " r=" + std::to_string(r).substr(0, 4) + ": E =";
            for (float theta : {0.0f, 45.0f, 80.0f, 135.0f}) {
                if (theta > 90.0f && !(m.ior > 0.0f)) continue;
                INFO(name << " r=" << r << " wo at " << theta);
                const Vec3 wo = directionAt(kNormal, theta, 200.0f);
                const MicrofacetBsdf bsdf(m, kNormal, kNormal, wo);
                const bool outside = glm::dot(wo, kNormal) > 0.0f;
                const Vec3 n = outside ? kNormal : -kNormal;
                const double eta = m.ior > 0.0f ? (outside ? m.ior : 1.0 / m.ior) : 1.0;
                Rng rng(41, uint64_t(theta * 10 + r * 1000), 0);
                double sum = 0.0, sumSq = 0.0;
                int outOfBounds = 0;
                for (int i = 0; i < kSamples; ++i) {
                    BsdfSample s;
                    const float uLobe = rng.next1D();
                    if (!bsdf.sample(uLobe, next2D(rng), s)) continue;
                    const double cosI = glm::dot(DVec3(s.wi), DVec3(n));
                    const double w = s.weight.x * (cosI < 0.0 ? eta * eta : 1.0);
                    sum += w;
                    sumSq += w * w;
                    if (w > 1.0 + 1e-5 || w < closed.g1(std::fabs(cosI)) * (1.0 - 1e-4) - 1e-6) ++outOfBounds;
                }
                CHECK(outOfBounds == 0);
                const double mean = sum / kSamples;
                const double stdError = std::sqrt(std::fmax(0.0, sumSq / kSamples - mean * mean) / kSamples);
                CHECK(mean <= 1.0 + kZ * stdError + 1e-6);
                // alpha = 1 at normal incidence: D = 1 / pi everywhere, G1(wo) = 1 and
                // G2 = G1(wi) = 2 cos / (1 + cos), so E = (1 / 4 pi) int G2 dw = int_0^1 mu / (1 + mu)
                // dmu = 1 - ln 2 = 0.307: two thirds of the energy are lost.
                if (r == 1.0f && theta == 0.0f && !(m.ior > 0.0f))
                    CHECK(std::fabs(mean - (1.0 - std::log(2.0))) <= kZ * stdError);
                // Against the closed form's own quadrature (error ~1e-3 where the grid of 1/3000
                // in cos resolves the lobe: alpha >= 0.09 reflected, >= 0.36 refracted).
                if (outside && r >= (m.ior > 0.0f ? 0.6f : 0.3f))
                    CHECK(std::fabs(mean - closedAlbedo(m, DVec3(n), DVec3(wo))) <= kZ * stdError + 2e-3);
                char text[32];
                std::snprintf(text, sizeof text, " %.4f (%g deg)", mean, double(theta));
                row += text;
            }
            MESSAGE(row);
        }
    }
}

TEST_CASE("microfacet: roughness 0 and smooth materials are Bsdf's results bit for bit") {
    // Scenes without GGX lobes keep their images when a scene beside them has some (the
    // microfacet kernel runs every material through MicrofacetBsdf).
    Material phongGlass;
    phongGlass.ks = Spectrum(0.3f);
    phongGlass.ns = 20.0f;
    phongGlass.km = Spectrum(0.6f);
    phongGlass.ior = 1.6f;
    Material diffuseMirror;
    diffuseMirror.kd = Spectrum(0.3f, 0.2f, 0.1f);
    diffuseMirror.km = Spectrum(0.6f);
    // Glass of index 1 bends nothing and stays smooth whatever its roughness (scene.h).
    const Material materials[] = {roughMirror(Spectrum(0.9f), 0.0f), roughGlass(1.5f, 0.0f), roughGlass(1.0f, 0.5f),
                                  phongGlass, diffuseMirror};
    const Vec3 shading = directionAt(kNormal, 25.0f, 60.0f);
    Rng rng(43, 0, 0);
    for (const Material& m : materials) {
        REQUIRE_FALSE(m.microfacet());
        int differences = 0;
        for (int k = 0; k < 20000; ++k) {
            const Vec3 wo = sampleUniformSphere(next2D(rng)), wi = sampleUniformSphere(next2D(rng));
            const Bsdf smooth(m, kNormal, shading, wo);
            const MicrofacetBsdf micro(m, kNormal, shading, wo);
            float pdfA, pdfB;
            const Spectrum a = smooth.eval(wi, &pdfA), b = micro.eval(wi, &pdfB);
            const float uLobe = rng.next1D();
            const Vec2 u = next2D(rng);
            BsdfSample sa, sb;
            const bool okA = smooth.sample(uLobe, u, sa), okB = micro.sample(uLobe, u, sb);
            const bool same = a == b && floatToBits(pdfA) == floatToBits(pdfB) && okA == okB &&
                              (!okA || (sa.wi == sb.wi && sa.weight == sb.weight &&
                                        floatToBits(sa.pdfW) == floatToBits(sb.pdfW) && sa.delta == sb.delta)) &&
                              smooth.continuationProbability() == micro.continuationProbability() &&
                              smooth.hasNonDelta() == micro.hasNonDelta() && smooth.isBlack() == micro.isBlack();
            if (!same) ++differences;
        }
        CHECK(differences == 0);
    }
}

TEST_CASE("microfacet: no NaN or Inf for random and edge (wo, wi, u), roughness down to the float limit") {
    std::vector<Material> materials;
    for (float r : {0.0f, 0.005f, 0.01f, 0.05f, 0.5f, 1.0f}) {
        materials.push_back(roughMirror(Spectrum(0.9f), r));
        materials.push_back(roughGlass(1.5f, r));
        materials.push_back(roughGlass(1.0001f, r));  // nearly index matched: Walter's half vector nears 0
        for (float metallic : {0.0f, 0.5f, 1.0f}) materials.push_back(metallicRoughness(Spectrum(0.8f), metallic, r));
        materials.push_back(metallicRoughness(Spectrum(0.0f), 0.0f, r));
    }
    const Vec3 shading = directionAt(kNormal, 25.0f, 60.0f);
    const Frame frame(kNormal);
    // Edge directions: the normal itself, the tangent plane, just above and below it.
    const Vec3 edges[] = {kNormal, -kNormal, frame.s, frame.toWorld(glm::normalize(Vec3(1.0f, 0.0f, 1e-7f))),
                          frame.toWorld(glm::normalize(Vec3(1.0f, 0.0f, -1e-7f)))};
    Rng rng(47, 0, 0);
    int bad = 0;
    for (const Material& m : materials) {
        for (int k = 0; k < 4000; ++k) {
            const Vec3 wo = k < 5 ? edges[k] : sampleUniformSphere(next2D(rng));
            const Vec3 wi = k % 7 < 5 ? edges[k % 7] : sampleUniformSphere(next2D(rng));
            for (const Vec3& ns : {kNormal, shading}) {
                const MicrofacetBsdf bsdf(m, kNormal, ns, wo);
                float pdfW;
                const Spectrum f = bsdf.eval(wi, &pdfW);
                if (!isFinite(f) || !std::isfinite(pdfW) || pdfW < 0.0f || f.x < 0.0f) ++bad;
                const float uLobe = k % 3 == 0 ? 0x1.fffffep-1f : rng.next1D();
                const Vec2 u = k % 5 == 0 ? Vec2(0.0f, 0x1.fffffep-1f) : next2D(rng);
                BsdfSample s;
                if (bsdf.sample(uLobe, u, s) && (!isFinite(s.weight) || !(s.pdfW > 0.0f) || !isFinite(s.wi)))
                    ++bad;
                if (!std::isfinite(bsdf.continuationProbability())) ++bad;
            }
        }
    }
    CHECK(bad == 0);
}
