#include "platform/threads.h"

#include <algorithm>
#include <atomic>
#include <thread>

#if defined(RT_THREADS_OPENMP) + defined(RT_THREADS_STD) + defined(RT_THREADS_SERIAL) != 1
#error "define exactly one of RT_THREADS_OPENMP, RT_THREADS_STD, RT_THREADS_SERIAL"
#endif

#if defined(RT_THREADS_OPENMP)
#include <omp.h>
#elif defined(RT_THREADS_STD)
#include <system_error>
#include <vector>
#endif

#if defined(__linux__)
#include <sched.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define RT_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RT_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(RT_THREADS_OPENMP) && defined(RT_ADDRESS_SANITIZER)
// LLVM's libomp keeps its thread-team descriptors until exit and LeakSanitizer reports
// them (the known false alarm of e.g. Z3Prover/z3#1308); without this, every
// clang + OpenMP + ASan run would fail at exit. Matches libomp frames only.
extern "C" const char* __lsan_default_suppressions() { return "leak:libomp.so"; }
#endif

namespace platform {

namespace {

std::atomic<int> requestedThreads{0};

// Worker id of the body running on this thread, -1 outside parallelFor: lets a
// nested call reuse it instead of handing out ids that are already taken.
thread_local int currentWorker = -1;

void runInline(int count, int worker, const std::function<void(int, int)>& body) {
    const int outer = currentWorker;
    currentWorker = worker;
    for (int i = 0; i < count; ++i) body(i, worker);
    currentWorker = outer;
}

#if defined(RT_THREADS_OPENMP)
void runOnThreads(int count, int threads, const std::function<void(int, int)>& body) {
#pragma omp parallel num_threads(threads)
    {
        // OpenMP may give fewer threads than asked, never more: ids stay below threads.
        currentWorker = omp_get_thread_num();
        // monotonic: plain dynamic may be implemented by work stealing from static
        // blocks (LLVM's libomp does), which hands out indices out of order.
#pragma omp for schedule(monotonic : dynamic, 1)
        for (int i = 0; i < count; ++i) body(i, currentWorker);
        currentWorker = -1;
    }
}
#elif defined(RT_THREADS_STD)
void runOnThreads(int count, int threads, const std::function<void(int, int)>& body) {
    // 64-bit so that overshooting claims past count cannot wrap for count near INT_MAX.
    std::atomic<long long> next{0};
    auto work = [&](int worker) {
        currentWorker = worker;
        for (long long i; (i = next.fetch_add(1, std::memory_order_relaxed)) < count;)
            body(static_cast<int>(i), worker);
        currentWorker = -1;
    };
    std::vector<std::thread> helpers;
    helpers.reserve(static_cast<size_t>(threads - 1));
    for (int worker = 1; worker < threads; ++worker) {
        try {
            helpers.emplace_back(work, worker);
        } catch (const std::system_error&) {
            break;  // out of threads: the ones started (and the caller) still cover every index
        }
    }
    work(0);
    for (std::thread& t : helpers) t.join();  // join orders the bodies' writes before our return
}
#endif

}  // namespace

int hardwareThreads() {
#if defined(__linux__)
    // Affinity, not the machine's core count: taskset or a container cpuset may give us fewer.
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void setThreadCount(int n) { requestedThreads.store(std::max(0, n)); }

int threadCount() {
#if defined(RT_THREADS_SERIAL)
    return 1;
#else
    const int n = requestedThreads.load();
    return n > 0 ? n : hardwareThreads();
#endif
}

void parallelFor(int count, const std::function<void(int index, int worker)>& body) noexcept {
    if (count <= 0) return;
    if (currentWorker >= 0) {
        runInline(count, currentWorker, body);
        return;
    }
    const int threads = std::min(threadCount(), count);
    if (threads == 1) {
        runInline(count, 0, body);
        return;
    }
#if !defined(RT_THREADS_SERIAL)
    runOnThreads(count, threads, body);
#endif
}

const char* threadBackendName() {
#if defined(RT_THREADS_OPENMP)
    return "openmp";
#elif defined(RT_THREADS_STD)
    return "std::thread";
#else
    return "serial";
#endif
}

}  // namespace platform
