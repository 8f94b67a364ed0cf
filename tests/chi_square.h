// Chi-square goodness-of-fit tests of sampling routines against their densities, the
// approach of Mitsuba's ChiSquareTest and pbrt-v4's sampling tests: histogram the samples,
// integrate the density numerically over every cell for the expected counts, pool the
// cells expected to hold fewer than 5 samples (Cochran's rule), and compare the p-value of
// Pearson's statistic with a significance level corrected for the number of tests.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "core/frame.h"

namespace rt::test {

struct ChiSquareResult {
    double statistic = 0.0;
    int dof = 0;
    double pValue = 1.0;
    std::string failure;  // set when a sample fell where the density integrates to zero

    bool passes(double alpha) const { return failure.empty() && pValue >= alpha; }
    std::string describe() const {
        char text[128];
        std::snprintf(text, sizeof text, "chi2 = %.1f, dof = %d, p = %.3g", statistic, dof, pValue);
        return failure.empty() ? std::string(text) : failure;
    }
};

// The level for each of testCount independent tests such that a correct implementation
// fails any of them with probability alpha (Sidak correction).
inline double sidakAlpha(double alpha, int testCount) {
    return 1.0 - std::pow(1.0 - alpha, 1.0 / testCount);
}

// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a); the
// chi-square p-value of statistic s with k degrees of freedom is Q(k/2, s/2).
// Numerical Recipes (3rd ed.) sec. 6.2: the series of P = 1 - Q for x < a + 1, else the
// continued fraction of Q by the modified Lentz method.
inline double regularizedGammaQ(double a, double x) {
    if (x <= 0.0) return 1.0;
    const double prefix = std::exp(a * std::log(x) - x - std::lgamma(a));
    constexpr int kMaxTerms = 100000;
    constexpr double kEps = 1e-15;
    if (x < a + 1.0) {
        double term = 1.0 / a;
        double sum = term;
        for (int n = 1; n < kMaxTerms && std::fabs(term) > std::fabs(sum) * kEps; ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return std::fmax(0.0, 1.0 - sum * prefix);
    }
    constexpr double kTiny = 1e-300;
    double b = x + 1.0 - a;
    double c = 1.0 / kTiny;
    double d = 1.0 / b;
    double h = d;
    for (int i = 1; i < kMaxTerms; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::fabs(d) < kTiny) d = kTiny;
        c = b + an / c;
        if (std::fabs(c) < kTiny) c = kTiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1.0) < kEps) break;
    }
    return prefix * h;
}

// Pearson's statistic over cells with the given observed and expected counts. Cells are
// pooled in order of increasing expectation until each pool expects at least minExpected;
// a leftover pool joins the last one. A sample in a cell that expects none fails outright.
inline ChiSquareResult chiSquare(const std::vector<double>& observed,
                                 const std::vector<double>& expected, double minExpected = 5.0) {
    ChiSquareResult result;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] <= 0.0 && observed[i] > 0.0) {
            result.failure = "cell " + std::to_string(i) + " holds " +
                             std::to_string(observed[i]) + " samples where the density is zero";
            return result;
        }
    }
    std::vector<size_t> order(observed.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });

    std::vector<double> pooledObserved, pooledExpected;
    double o = 0.0, e = 0.0;
    for (size_t i : order) {
        o += observed[i];
        e += expected[i];
        if (e >= minExpected) {
            pooledObserved.push_back(o);
            pooledExpected.push_back(e);
            o = e = 0.0;
        }
    }
    if (e > 0.0 || o > 0.0) {
        if (pooledExpected.empty()) {
            pooledObserved.push_back(o);
            pooledExpected.push_back(e);
        } else {
            pooledObserved.back() += o;
            pooledExpected.back() += e;
        }
    }
    for (size_t i = 0; i < pooledExpected.size(); ++i) {
        const double diff = pooledObserved[i] - pooledExpected[i];
        result.statistic += diff * diff / pooledExpected[i];
    }
    result.dof = int(pooledExpected.size()) - 1;
    result.pValue = result.dof > 0 ? regularizedGammaQ(0.5 * result.dof, 0.5 * result.statistic) : 1.0;
    return result;
}

// Directions binned by (1 - cos theta, phi) about the axis of a frame: thetaRes x phiRes
// equal cells over the cap 1 - cos theta < cap (cap = 2: the whole sphere; a smaller cap
// resolves a sharp lobe), then one cell for the rest of the sphere and one for outcomes
// without a direction (absorbed or delta samples), so the test also checks how often
// those happen. The solid angle is d(1 - cos theta) dphi, so cells in these coordinates
// need no Jacobian.
class SphericalHistogram {
public:
    SphericalHistogram(const Frame& axis, int thetaRes, int phiRes, double cap = 2.0)
        : thetaRes_(thetaRes), phiRes_(phiRes), cap_(std::fmin(cap, 2.0)),
          counts_(size_t(thetaRes * phiRes) + 2, 0.0) {
        // An orthonormal frame in double, so binning and cubature agree to ~1e-16.
        n_ = glm::normalize(DVec3(axis.n));
        s_ = glm::normalize(DVec3(axis.s) - glm::dot(DVec3(axis.s), n_) * n_);
        t_ = glm::cross(n_, s_);
    }

    void add(const Vec3& w) {
        const DVec3 d = glm::normalize(DVec3(w));
        const DVec3 chord = d - n_;
        const double oneMinusCos = 0.5 * glm::dot(chord, chord);  // exact near the axis
        if (oneMinusCos >= cap_) {
            counts_[restCell()] += 1.0;
            return;
        }
        double phi = std::atan2(glm::dot(d, t_), glm::dot(d, s_));
        if (phi < 0.0) phi += 2.0 * kPiD;
        const int i = std::min(int(oneMinusCos / cap_ * thetaRes_), thetaRes_ - 1);
        const int j = std::min(int(phi / (2.0 * kPiD) * phiRes_), phiRes_ - 1);
        counts_[size_t(i * phiRes_ + j)] += 1.0;
    }
    void addOther() { counts_.back() += 1.0; }
    double total() const { return std::accumulate(counts_.begin(), counts_.end(), 0.0); }

    // Probability of every cell under pdfW (per steradian, called with a float Vec3); it may
    // integrate to less than one, the other-outcome cell gets what the sphere misses.
    template <class PdfW>
    std::vector<double> cellProbabilities(const PdfW& pdfW) const {
        std::vector<double> p(counts_.size(), 0.0);
        const double dTheta = cap_ / thetaRes_, dPhi = 2.0 * kPiD / phiRes_;
        const double dRest = (2.0 - cap_) / thetaRes_;
        for (int i = 0; i < thetaRes_; ++i) {
            for (int j = 0; j < phiRes_; ++j) {
                p[size_t(i * phiRes_ + j)] = integrate(pdfW, {i * dTheta, (i + 1) * dTheta, j * dPhi, (j + 1) * dPhi});
                if (dRest > 0.0)
                    p[restCell()] +=
                        integrate(pdfW, {cap_ + i * dRest, cap_ + (i + 1) * dRest, j * dPhi, (j + 1) * dPhi});
            }
        }
        // A difference of integrals, good only to the cubature's error: floored above zero
        // so that pooling, not the zero-density rule, judges a few absorbed samples.
        const double sphere = std::accumulate(p.begin(), p.end() - 1, 0.0);
        p.back() = std::fmax(1e-12, 1.0 - sphere);
        return p;
    }

    // The chi-square test of the samples so far against pdfW; *integral (if given) receives
    // the integral of pdfW over the sphere by the same cubature.
    template <class PdfW>
    ChiSquareResult test(const PdfW& pdfW, double* integral = nullptr) const {
        std::vector<double> expected = cellProbabilities(pdfW);
        if (integral) *integral = std::accumulate(expected.begin(), expected.end() - 1, 0.0);
        const double n = total();
        for (double& e : expected) e *= n;
        return chiSquare(counts_, expected);
    }

private:
    static constexpr double kPiD = 3.14159265358979323846;
    static constexpr int kMaxDepth = 6;
    struct Rect {
        double x0, x1, y0, y1;
    };

    size_t restCell() const { return counts_.size() - 2; }

    // The density at (1 - cos theta, phi), phi given by its cosine and sine.
    template <class PdfW>
    double density(const PdfW& pdfW, double oneMinusCos, double cosPhi, double sinPhi) const {
        const double sinTheta = std::sqrt(std::fmax(0.0, oneMinusCos * (2.0 - oneMinusCos)));
        const DVec3 w = sinTheta * (cosPhi * s_ + sinPhi * t_) + (1.0 - oneMinusCos) * n_;
        return double(pdfW(Vec3(w)));
    }

    // Product 3-point Gauss-Legendre rule on a rectangle of (1 - cos theta, phi).
    template <class PdfW>
    double gauss3(const PdfW& pdfW, const Rect& r) const {
        static const double node[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
        static const double weight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
        const double hx = 0.5 * (r.x1 - r.x0), hy = 0.5 * (r.y1 - r.y0);
        const double cx = r.x0 + hx, cy = r.y0 + hy;
        double sum = 0.0;
        for (int j = 0; j < 3; ++j) {
            const double phi = cy + hy * node[j];
            const double cosPhi = std::cos(phi), sinPhi = std::sin(phi);
            for (int i = 0; i < 3; ++i) sum += weight[i] * weight[j] * density(pdfW, cx + hx * node[i], cosPhi, sinPhi);
        }
        return sum * hx * hy;
    }

    // Adaptive cubature: split into quadrants until they agree with the whole to within a
    // tolerance proportional to area (aiming at an error below kRelTolerance of the cell's
    // integral), at most kMaxDepth levels. The bounded depth also bounds the work
    // along discontinuities (a lobe cut by the horizon) and on densities that are
    // staircases in float (cos^n for n = 1e5). A zero estimate is trusted only where the
    // corners are zero too: a lobe can peak at the pole of the coordinates, where the
    // thin cells touching it put no node.
    template <class PdfW>
    double integrate(const PdfW& pdfW, const Rect& r) const {
        constexpr double kRelTolerance = 2e-3, kAbsTolerance = 1e-12;
        const double whole = gauss3(pdfW, r);
        return refine(pdfW, r, whole, kRelTolerance * std::fabs(whole) + kAbsTolerance, kMaxDepth);
    }
    template <class PdfW>
    double refine(const PdfW& pdfW, const Rect& r, double whole, double tolerance, int depth) const {
        const double xm = 0.5 * (r.x0 + r.x1), ym = 0.5 * (r.y0 + r.y1);
        const Rect quad[4] = {{r.x0, xm, r.y0, ym}, {xm, r.x1, r.y0, ym}, {r.x0, xm, ym, r.y1}, {xm, r.x1, ym, r.y1}};
        double part[4], sum = 0.0;
        for (int k = 0; k < 4; ++k) sum += part[k] = gauss3(pdfW, quad[k]);
        if (depth == 0) return sum;
        if (std::fabs(sum - whole) <= tolerance && (sum != 0.0 || !anyCorner(pdfW, r))) return sum;
        sum = 0.0;
        for (int k = 0; k < 4; ++k) sum += refine(pdfW, quad[k], part[k], 0.25 * tolerance, depth - 1);
        return sum;
    }
    template <class PdfW>
    bool anyCorner(const PdfW& pdfW, const Rect& r) const {
        for (double phi : {r.y0, r.y1})
            for (double d : {r.x0, r.x1})
                if (density(pdfW, d, std::cos(phi), std::sin(phi)) > 0.0) return true;
        return false;
    }

    int thetaRes_, phiRes_;
    double cap_;
    DVec3 s_, t_, n_;
    std::vector<double> counts_;  // thetaRes x phiRes cap cells, the rest of the sphere, other
};

}  // namespace rt::test
