// Child bounds in 8-bit fixed point relative to the parent box, one axis at a time:
// plane(q) = origin + q * 2^exponent for q in 0..255, origin the parent's lower
// plane. A power-of-two step makes q * step exact, so the plane a traversal
// computes (that product, then one rounded addition) is exactly dequantize(q) here,
// and the builder can round every child box outward by checking the very value the
// traversal will see: no hit is ever lost to quantization.
// After Ylitie, Karras & Laine, "Efficient Incoherent Ray Traversal on GPUs Through
// Compressed Wide BVHs", HPG 2017 (power-of-two scales, outward rounding), and
// Benthin, Wald, Woop & Afra, "Compressed-Leaf Bounding Volume Hierarchies", HPG 2018.
#pragma once
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace rt {

struct QuantizedAxis {
    static constexpr int kSteps = 255;
    // Normal float exponents only, so the step is built from its bits.
    static constexpr int kMinExponent = -126;
    static constexpr int kMaxExponent = 127;

    float origin = 0.0f;
    int exponent = kMinExponent;

    float step() const { return stepOf(exponent); }
    float dequantize(uint8_t q) const { return origin + static_cast<float>(q) * step(); }

    static float stepOf(int exponent) {
        const uint32_t bits = static_cast<uint32_t>(exponent + 127) << 23;
        float step;
        std::memcpy(&step, &bits, sizeof(step));
        return step;
    }
};

// The frame for a parent spanning [lo, hi] (finite, lo <= hi): origin lo, and the
// smallest step with dequantize(255) >= hi (which may overflow to +inf: still
// conservative).
inline QuantizedAxis makeQuantizedAxis(float lo, float hi) {
    assert(lo <= hi);
    QuantizedAxis axis;
    axis.origin = lo;
    const double extent = double(hi) - double(lo);
    if (extent > 0.0) {
        // extent / kSteps = m 2^e with m in [0.5, 1), exactly (frexp rounds nothing, so no
        // libm can change it): 2^e is at most twice the step needed.
        int e = 0;
        std::frexp(extent / QuantizedAxis::kSteps, &e);
        axis.exponent = e < QuantizedAxis::kMinExponent ? QuantizedAxis::kMinExponent : e;
    }
    // Settle on the exact smallest.
    while (axis.exponent > QuantizedAxis::kMinExponent) {
        QuantizedAxis smaller = axis;
        --smaller.exponent;
        if (!(smaller.dequantize(QuantizedAxis::kSteps) >= hi)) break;
        axis = smaller;
    }
    while (!(axis.dequantize(QuantizedAxis::kSteps) >= hi)) {
        assert(axis.exponent < QuantizedAxis::kMaxExponent);
        ++axis.exponent;
    }
    return axis;
}

// The largest q with dequantize(q) <= lo, for lo inside the parent's span.
inline uint8_t quantizeDown(const QuantizedAxis& axis, float lo) {
    double guess = std::floor((double(lo) - double(axis.origin)) / double(axis.step()));
    guess = guess < 0.0 ? 0.0 : (guess > QuantizedAxis::kSteps ? QuantizedAxis::kSteps : guess);
    int q = static_cast<int>(guess);
    while (q > 0 && axis.dequantize(static_cast<uint8_t>(q)) > lo) --q;
    while (q < QuantizedAxis::kSteps && axis.dequantize(static_cast<uint8_t>(q + 1)) <= lo) ++q;
    assert(axis.dequantize(static_cast<uint8_t>(q)) <= lo);
    return static_cast<uint8_t>(q);
}

// The smallest q with dequantize(q) >= hi, for hi inside the parent's span.
inline uint8_t quantizeUp(const QuantizedAxis& axis, float hi) {
    double guess = std::ceil((double(hi) - double(axis.origin)) / double(axis.step()));
    guess = guess < 0.0 ? 0.0 : (guess > QuantizedAxis::kSteps ? QuantizedAxis::kSteps : guess);
    int q = static_cast<int>(guess);
    while (q < QuantizedAxis::kSteps && axis.dequantize(static_cast<uint8_t>(q)) < hi) ++q;
    while (q > 0 && axis.dequantize(static_cast<uint8_t>(q - 1)) >= hi) --q;
    assert(axis.dequantize(static_cast<uint8_t>(q)) >= hi);
    return static_cast<uint8_t>(q);
}

}  // namespace rt
