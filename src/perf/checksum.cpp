#include "perf/checksum.h"

#include <cstring>

namespace rt::perf {

uint64_t filmChecksum(const Film& film) {
    Fnv1a64 hash;
    hash.add(uint32_t(film.width()), 4);
    hash.add(uint32_t(film.height()), 4);
    for (int y = 0; y < film.height(); ++y) {
        for (int x = 0; x < film.width(); ++x) {
            const uint64_t* sums = film.sums(x, y);
            for (int c = 0; c < 3; ++c) hash.add(sums[c], 8);
            hash.add(film.sampleCount(x, y), 4);
        }
    }
    return hash.value();
}

uint64_t answersChecksum(const RaySet& set, const RayAnswers& answers) {
    Fnv1a64 hash;
    for (size_t i = 0; i < set.rays.size(); ++i) {
        if (!set.used(i)) continue;
        uint32_t bits;
        std::memcpy(&bits, &answers.t[i], sizeof bits);
        hash.add(bits, 4);
    }
    return hash.value();
}

}  // namespace rt::perf
