// Progress of the current render, for the CLI's progress bar. Long loops (parallel_rows) add to
// `done`; the CLI reads it from another thread. Costs one relaxed atomic add per row block.
#pragma once

#include <atomic>

namespace avis {

struct Progress {
    std::atomic<long long> done{0}, total{0};
    void reset(long long t) {
        done = 0;
        total = t;
    }
};

Progress& progress();

}  // namespace avis
