#include "cli/progress_bar.hpp"

#include "core/progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace avis::cli {

ProgressBar::ProgressBar(bool enabled) {
    progress().reset(0);
    if (!enabled || !::isatty(STDERR_FILENO)) return;
    thread_ = std::thread([this] {
        using namespace std::chrono;
        const auto t0 = steady_clock::now();
        bool shown = false;
        while (!stop_) {
            std::this_thread::sleep_for(milliseconds(100));
            const double s = duration<double>(steady_clock::now() - t0).count();
            if (s < 1.0) continue;
            const long long d = progress().done, t = progress().total;
            const double f = t > 0 ? double(d) / t : 0;
            char bar[41];
            const int filled = int(f * 40);
            for (int i = 0; i < 40; ++i) bar[i] = i < filled ? '#' : '.';
            bar[40] = 0;
            std::fprintf(stderr, "\r[%s] %3d%%  %.1f s", bar, int(f * 100), s);
            std::fflush(stderr);
            shown = true;
        }
        if (shown) std::fprintf(stderr, "\r%60s\r", "");
    });
}

ProgressBar::~ProgressBar() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
}

}  // namespace avis::cli
