#include "platform/signals.h"

#include <atomic>
#include <csignal>

#if defined(__unix__) || defined(__APPLE__)
#include <signal.h>
#define RT_HAVE_SIGACTION 1
#endif

namespace platform {

namespace {

// A signal handler may touch only lock-free atomics ([support.signal]).
std::atomic<int> receivedSignal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the stop flag must be lock-free");

extern "C" {
static void onStopSignal(int sig) {
    int none = 0;
    receivedSignal.compare_exchange_strong(none, sig);  // keep the first one
}
}

void installOneShot(int sig) {
#if defined(RT_HAVE_SIGACTION)
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND | SA_RESTART;  // one-shot; blocking I/O carries on
    sigaction(sig, &action, nullptr);
#else
    std::signal(sig, onStopSignal);  // elsewhere (Windows) signal() is one-shot already
#endif
}

}  // namespace

void installStopHandlers() {
    installOneShot(SIGINT);
    installOneShot(SIGTERM);
}

bool stopRequested() { return receivedSignal.load(std::memory_order_relaxed) != 0; }

int stopSignal() { return receivedSignal.load(std::memory_order_relaxed); }

void clearStopRequest() { receivedSignal.store(0); }

}  // namespace platform
