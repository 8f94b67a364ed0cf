// Error of a rendered image against a reference, and what a convergence curve says:
// its log-log slope, the time it needs to reach an error, the efficiency.
//
// Images are float RGB, one value per pixel and channel, compared value by value.
// A rendered reference is itself noisy: the expected squared difference of two
// independent unbiased estimates is the sum of their variances, so the reference's
// own variance (estimated from two independent halves, see referenceVariance) is
// subtracted from the squared errors. An exact (analytic) reference has none.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace rt::bench {

// relMSE's guard against division by zero in black pixels: (x - r)^2 / (r^2 + eps).
constexpr double kRelMseEpsilon = 1e-3;

struct ImageErrors {
    double rmse = 0.0;    // sqrt(mean (x - r)^2 - noise)
    double relMse = 0.0;  // mean ((x - r)^2 - noise) / (r^2 + eps); may dip below 0 at the noise floor
    double mae = 0.0;     // mean |x - r| (the reference's noise not taken out)
    double bias = 0.0;    // mean (x - r): the error of the image mean, signed
};

// Per value, the variance of the mean (a + b) / 2 of two independent estimates a and
// b of the same image: E[(a - b)^2] / 4.
inline std::vector<double> referenceVariance(const std::vector<float>& a, const std::vector<float>& b) {
    std::vector<double> v(a.size());
    for (size_t i = 0; i < a.size(); ++i) v[i] = 0.25 * (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    return v;
}

// noise: per value the reference's variance, or empty for an exact reference.
inline ImageErrors imageErrors(const std::vector<float>& image, const std::vector<float>& reference,
                               const std::vector<double>& noise) {
    ImageErrors e;
    double mse = 0.0;
    for (size_t i = 0; i < image.size(); ++i) {
        const double r = reference[i], d = double(image[i]) - r;
        const double squared = d * d - (noise.empty() ? 0.0 : noise[i]);
        mse += squared;
        e.relMse += squared / (r * r + kRelMseEpsilon);
        e.mae += std::fabs(d);
        e.bias += d;
    }
    const double n = double(image.size());
    e.rmse = std::sqrt(std::max(0.0, mse / n));
    e.relMse /= n;
    e.mae /= n;
    e.bias /= n;
    return e;
}

// Least-squares slope of log y against log x over the points with x, y > 0; NaN with
// fewer than two such points. For relMSE against time an unbiased Monte Carlo
// estimator gives -1; an error that stops falling (bias) gives about 0.
inline double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        if (!(x[i] > 0.0 && y[i] > 0.0)) continue;
        const double lx = std::log(x[i]), ly = std::log(y[i]);
        n += 1;
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    const double denominator = n * sxx - sx * sx;
    if (n < 2 || !(denominator > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return (n * sxy - sx * sy) / denominator;
}

// The first time the error curve (seconds increasing) is at or below target, linear
// in log-log between the checkpoints around the crossing; NaN when it never is.
inline double timeToReach(const std::vector<double>& seconds, const std::vector<double>& error, double target) {
    for (size_t i = 0; i < seconds.size(); ++i) {
        if (!(error[i] <= target)) continue;
        if (i == 0 || !(error[i] > 0.0 && error[i - 1] > 0.0)) return seconds[i];
        const double f = std::log(error[i - 1] / target) / std::log(error[i - 1] / error[i]);
        return seconds[i - 1] * std::pow(seconds[i] / seconds[i - 1], f);
    }
    return std::numeric_limits<double>::quiet_NaN();
}

// Efficiency of a Monte Carlo estimator (Veach 1997, ch. 2): 1 / (error x time),
// constant along the curve of an unbiased one.
inline double efficiency(double relMse, double seconds) { return 1.0 / (relMse * seconds); }

}  // namespace rt::bench
