// Worker threads for the renderer. The backend is fixed at build time by exactly one
// of RT_THREADS_OPENMP, RT_THREADS_STD or RT_THREADS_SERIAL (the Makefile picks it).
#pragma once
#include <functional>

namespace platform {

// Logical cores this process may run on (its CPU affinity on Linux), at least 1.
int hardwareThreads();

// Workers parallelFor will use; n <= 0 means hardwareThreads(). Ignored by the serial backend.
void setThreadCount(int n);
int threadCount();

// Runs body(index, worker) once for every index in [0, count) and returns when all
// are done. Indices are handed out one at a time in increasing order (dynamic
// scheduling, so uneven tiles balance); worker is in [0, threadCount()) and no two
// bodies running at the same moment share a worker, so per-worker scratch needs no
// locks. With one thread (or count 1) the body runs inline on the caller as worker 0.
// A parallelFor called from inside a body runs inline on that worker, with its id.
// Calls from two outside threads at once would share worker ids: make one at a time.
// body must not throw: an escaping exception calls std::terminate.
void parallelFor(int count, const std::function<void(int index, int worker)>& body) noexcept;

// "openmp", "std::thread" or "serial".
const char* threadBackendName();

}  // namespace platform
