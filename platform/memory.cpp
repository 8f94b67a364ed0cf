#include "platform/memory.h"

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#include <unistd.h>
#define RT_HAVE_POSIX_MEMORY 1
#endif

namespace platform {

size_t peakResidentBytes() {
#if defined(RT_HAVE_POSIX_MEMORY)
    rusage usage{};
    if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
#if defined(__APPLE__)
    return static_cast<size_t>(usage.ru_maxrss);  // macOS reports bytes
#else
    return static_cast<size_t>(usage.ru_maxrss) * 1024;  // Linux and the BSDs report KiB
#endif
#else
    return 0;
#endif
}

size_t physicalMemoryBytes() {
#if defined(RT_HAVE_POSIX_MEMORY) && defined(_SC_PHYS_PAGES)
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long pageSize = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) return 0;
    return static_cast<size_t>(pages) * static_cast<size_t>(pageSize);
#else
    return 0;
#endif
}

}  // namespace platform
