#include "perf/checksum.h"

#include <cstring>

namespace rt::perf {

FilmChecksum::FilmChecksum(int width, int height) : width_(width) {
    hash_.add(uint32_t(width), 4);
    hash_.add(uint32_t(height), 4);
}

void FilmChecksum::addRows(const Film& band) {
    for (int y = 0; y < band.height(); ++y) {
        for (int x = 0; x < band.width(); ++x) {
            const uint64_t* sums = band.sums(x, y);
            for (int c = 0; c < 3; ++c) hash_.add(sums[c], 8);
            hash_.add(band.sampleCount(x, y), 4);
        }
    }
}

void FilmChecksum::addEmptyRows(int rows) {
    constexpr uint64_t kBytesPerPixel = 3 * 8 + 4;  // what addRows hashes of a pixel
    hash_.addZeros(uint64_t(rows) * uint64_t(width_) * kBytesPerPixel);
}

uint64_t filmChecksum(const Film& film) {
    FilmChecksum checksum(film.width(), film.height());
    checksum.addRows(film);
    return checksum.value();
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
