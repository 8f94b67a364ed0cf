#include "app/progress.h"

#include <algorithm>
#include <cstdio>

#include "platform/terminal.h"

namespace rt {

ProgressBar::ProgressBar(bool wanted, const char* unit)
    : active_(wanted && platform::stderrIsTerminal()), unit_(unit) {}

void ProgressBar::update(int done, int total, double seconds, double budgetSeconds) {
    if (!active_) return;
    const double fraction = total > 0 ? double(done) / total
                                         : std::min(1.0, seconds / std::max(budgetSeconds, 1e-9));
    constexpr int kWidth = 40;
    const int filled = int(fraction * kWidth + 0.5);
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = '\0';
    const double eta = fraction > 0.0 ? seconds * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%s] %3d%%  %d %s  %.1f s  eta %.1f s ", bar, int(fraction * 100.0 + 0.5), done, unit_,
                 seconds, eta);
    std::fflush(stderr);
    drawn_ = true;
}

void ProgressBar::finish() {
    if (drawn_) std::fputc('\n', stderr);
}

}  // namespace rt
