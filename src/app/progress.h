// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#pragma once

namespace rt {

class ProgressBar {
public:
    // unit: what is counted ("spp", or "rows" of a streamed render).
    ProgressBar(bool wanted, const char* unit);
    // total = 0 means a time budget: progress is seconds / budget.
    void update(int done, int total, double seconds, double budgetSeconds);
    void finish();

private:
    bool active_;
    const char* unit_;
    bool drawn_ = false;
};

}  // namespace rt
