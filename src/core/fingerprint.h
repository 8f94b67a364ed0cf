// A 64-bit fingerprint of whatever determines an image (scene, settings), so that a
// checkpoint or shard film from other input is recognised and refused.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/rng.h"

namespace rt {

class Fingerprint {
public:
    void addBytes(const void* data, size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; i += 8) {
            uint64_t word = 0;
            std::memcpy(&word, bytes + i, std::min<size_t>(8, size - i));
            state_ = mix64(state_ ^ (word + 0x9e3779b97f4a7c15ull + (state_ << 6)));
        }
        state_ = mix64(state_ ^ size);
    }
    // Plain values only: no padding-dependent structs (their padding bytes are unset).
    template <typename T>
    void add(const T& value) {
        static_assert(std::is_arithmetic<T>::value, "fingerprint arithmetic values one by one");
        addBytes(&value, sizeof value);
    }
    void add(const std::string& s) { addBytes(s.data(), s.size()); }
    template <typename T>
    void addArray(const std::vector<T>& v) {
        static_assert(std::is_arithmetic<T>::value, "fingerprint arithmetic arrays");
        addBytes(v.data(), v.size() * sizeof(T));
    }
    uint64_t value() const { return state_; }

private:
    uint64_t state_ = 0x6a09e667f3bcc909ull;
};

}  // namespace rt
