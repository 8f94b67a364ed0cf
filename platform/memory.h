// Memory figures for the render statistics.
#pragma once
#include <cstddef>

namespace platform {

// Peak resident set size of this process so far, in bytes; 0 where unknown.
size_t peakResidentBytes();

// Physical memory of the machine in bytes; 0 where unknown.
size_t physicalMemoryBytes();

}  // namespace platform
