// Owen-scrambled Sobol points, one (0,2)-sequence per dimension pair, with the
// hash-based nested uniform scramble of Burley 2020 ("Practical Hash-based Owen
// Scrambling", JCGT 9(4)).
//
// The first two Sobol dimensions form a (0,2)-sequence in base 2 (Sobol 1967): every
// aligned block of 2^k points has exactly one point in each elementary interval of
// area 2^-k. Their generator matrices need no published direction numbers: dimension 0
// is the identity (the van der Corput radical inverse), dimension 1 the upper-triangular
// Pascal matrix mod 2. Owen scrambling (Owen 1995) keeps the net property and makes
// every point uniform, so estimates stay unbiased. Higher dimensions are not taken
// from the Sobol sequence: each draw of a sample is its own pair, its index shuffled
// independently (padding, Kollig & Keller 2002), as Burley proposes.
#pragma once
#include <cstdint>

#include "core/math.h"
#include "core/rng.h"
#include "platform/bits.h"

namespace rt {
namespace sobol {

using platform::reverseBits;

// Dimension 0 as a 32-bit binary fraction: the bits of i mirrored about the point.
inline uint32_t dimension0(uint32_t i) { return reverseBits(i); }

// Dimension 1's generator matrix, the Pascal matrix mod 2: column j is v_j, with
// v_0 = 2^31 and v_{j+1} = v_j ^ (v_j >> 1) (row r of column j holds C(j, r) mod 2).
// Computed at compile time as one 256-entry table per byte of the index: entry
// [b][k] is the xor of the columns 8b + (set bits of k), each with its bits reversed
// (reversal is linear over xor): the scramble works on the reversed bits, so the
// table saves it a reversal per draw.
struct PascalByteTable {
    uint32_t xorOfReversedColumns[4][256];
};

constexpr PascalByteTable makePascalByteTable() {
    PascalByteTable t{};
    uint32_t column = 0x80000000u;
    for (int b = 0; b < 4; ++b) {
        uint32_t columns[8] = {};
        for (uint32_t& c : columns) {
            c = reverseBits(column);
            column ^= column >> 1;
        }
        for (int k = 0; k < 256; ++k)
            for (int bit = 0; bit < 8; ++bit)
                if ((k >> bit) & 1) t.xorOfReversedColumns[b][k] ^= columns[bit];
    }
    return t;
}

inline constexpr PascalByteTable kPascalByteTable = makePascalByteTable();

// reverseBits(dimension1(i)): the Pascal matrix times the bits of i, a byte at a time.
inline uint32_t reversedDimension1(uint32_t i) {
    const auto& t = kPascalByteTable.xorOfReversedColumns;
    return t[0][i & 0xffu] ^ t[1][(i >> 8) & 0xffu] ^ t[2][(i >> 16) & 0xffu] ^ t[3][i >> 24];
}

// Dimension 1 as a 32-bit binary fraction.
inline uint32_t dimension1(uint32_t i) { return reverseBits(reversedDimension1(i)); }

// Burley 2020's improved Laine-Karras style hash in which every output bit depends
// only on the same and lower input bits (adding, and xor with a product by an even
// constant, carry information upward only), so it is a bijection of that form.
inline uint32_t laineKarrasPermutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// Burley 2020: the hash on the reversed bits, so every bit of x is flipped
// by a function of the more significant bits only: a nested uniform (Owen) scramble
// of a binary fraction. Applied to a sample index it shuffles the sequence while
// mapping the first 2^k indices onto one aligned block of 2^k Sobol indices.
inline uint32_t nestedUniformScramble(uint32_t x, uint32_t seed) {
    return reverseBits(laineKarrasPermutation(reverseBits(x), seed));
}

// nestedUniformScramble(dimension0(i), seed), the reversals that cancel left out.
inline uint32_t scrambledDimension0(uint32_t i, uint32_t seed) { return reverseBits(laineKarrasPermutation(i, seed)); }

// nestedUniformScramble(dimension1(i), seed), from the reversed table: one reversal, not two.
inline uint32_t scrambledDimension1(uint32_t i, uint32_t seed) {
    return reverseBits(laineKarrasPermutation(reversedDimension1(i), seed));
}

// A 32-bit binary fraction as a float in [0, 1): the top 24 bits, exactly.
inline float toUnitFloat(uint32_t x) { return float(x >> 8) * 0x1p-24f; }

}  // namespace sobol

// The draws of one sample of one pixel: draw d (a next1D or a next2D, counted
// together) is dimension pair d, so a value depends only on (seed, pixel, sample, d).
// Per (seed, pixel, pair) a hash gives the index shuffle and the two dimensions'
// scrambles (Burley's shuffled, scrambled Sobol, the pixel in the seed). next1D returns
// the pair's first coordinate, itself a scrambled (0,1)-sequence.
class SobolStream {
public:
    // The key's third word ("sobol" in ASCII) keeps it apart from Rng's keys.
    SobolStream(uint64_t seed, uint64_t pixel, uint64_t sample)
        : key_(hashKey(seed, pixel, 0x736f626f6c000000ull)), reversedIndex_(sobol::reverseBits(uint32_t(sample))) {}

    float next1D() {
        const uint64_t seeds = pairSeeds();
        return sobol::toUnitFloat(sobol::scrambledDimension0(shuffledIndex(seeds), uint32_t(seeds >> 32)));
    }

    Vec2 next2D() {
        const uint64_t seeds = pairSeeds();
        const uint32_t i = shuffledIndex(seeds);
        const uint32_t x = sobol::scrambledDimension0(i, uint32_t(seeds >> 32));
        const uint32_t y = sobol::scrambledDimension1(i, uint32_t(mix64(seeds)));
        return Vec2(sobol::toUnitFloat(x), sobol::toUnitFloat(y));
    }

    // Steps past one draw (a next1D or a next2D) without computing it.
    void skip() { ++pair_; }

private:
    // 64 hashed bits for this draw's pair: the low half shuffles the index, the high
    // half scrambles dimension 0, and dimension 1's seed is hashed from both.
    uint64_t pairSeeds() { return mix64(key_ + uint64_t(++pair_) * 0x9e3779b97f4a7c15ull); }
    // nestedUniformScramble(index, seed), the index's reversal done once per sample.
    uint32_t shuffledIndex(uint64_t seeds) const {
        return sobol::reverseBits(sobol::laineKarrasPermutation(reversedIndex_, uint32_t(seeds)));
    }

    uint64_t key_;            // (seed, pixel)
    uint32_t reversedIndex_;  // the sample index, bits reversed (periodic beyond 2^32 samples)
    uint32_t pair_ = 0;       // draws so far
};

}  // namespace rt
