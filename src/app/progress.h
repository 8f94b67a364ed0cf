// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#pragma once

namespace rt {

class ProgressBar {
public:
    explicit ProgressBar(bool wanted);
    // total = 0 means a time budget: progress is seconds / budget.
    void update(int sppDone, int sppTotal, double seconds, double budgetSeconds);
    void finish();

private:
    bool active_;
    bool drawn_ = false;
};

}  // namespace rt
