// Counter-keyed random numbers: every sample's stream is a pure function of
// (seed, pixel, sample index), never of a thread's state, so images are identical
// for any thread count, tile order or resume (pbrt-v4 StartPixelSample, same idea).
#pragma once
#include <cstdint>

namespace rt {

// 64-bit finaliser of SplitMix64 / MurmurHash3: a bijection with good avalanche.
inline uint64_t mix64(uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    x ^= x >> 33;
    return x;
}

inline uint64_t hashKey(uint64_t a, uint64_t b, uint64_t c) {
    return mix64(mix64(mix64(a + 0x9e3779b97f4a7c15ull) ^ b) ^ c);
}

// PCG32 (O'Neill 2014, pcg32_random_r). The stream (increment) and the starting
// state both come from the key, so neighbouring pixels get unrelated sequences.
class Rng {
public:
    Rng(uint64_t seed, uint64_t pixel, uint64_t sample) {
        const uint64_t key = hashKey(seed, pixel, sample);
        inc_ = (mix64(key ^ 0x5851f42d4c957f2dull) << 1u) | 1u;
        state_ = 0;
        nextU32();
        state_ += key;
        nextU32();
    }

    uint32_t nextU32() {
        const uint64_t old = state_;
        skip();
        const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
    }

    // Uniform in [0, 1): the top 24 bits, so the result is exactly representable
    // and never rounds up to 1.
    float next1D() { return static_cast<float>(nextU32() >> 8) * 0x1p-24f; }
    // Steps past one number without computing it.
    void skip() { state_ = state_ * 6364136223846793005ull + inc_; }

private:
    uint64_t state_;
    uint64_t inc_;
};

}  // namespace rt
