// A progress bar on stderr for renders longer than about a second; silent with --quiet or
// when stderr is not a terminal.
#pragma once

#include <atomic>
#include <thread>

namespace avis::cli {

class ProgressBar {
public:
    explicit ProgressBar(bool enabled);
    ~ProgressBar();  // stops and clears the line

private:
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace avis::cli
