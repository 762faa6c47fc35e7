// Run statistics for --stats: what the run did and how long each phase took.
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>

namespace avis {

using Stats = nlohmann::ordered_json;

// Adds the elapsed seconds to stats["time"][phase] when it goes out of scope.
class PhaseTimer {
public:
    PhaseTimer(Stats& stats, std::string phase)
        : stats_(stats), phase_(std::move(phase)), t0_(std::chrono::steady_clock::now()) {}
    ~PhaseTimer() {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
        auto& t = stats_["time"][phase_];
        t = (t.is_number() ? t.get<double>() : 0.0) + s;
    }

private:
    Stats& stats_;
    std::string phase_;
    std::chrono::steady_clock::time_point t0_;
};

}  // namespace avis
