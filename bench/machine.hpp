// What machine and build a benchmark ran on: core/machine.hpp (shared with `avis bench`).
#pragma once

#include "core/machine.hpp"

namespace avis::bench {

using avis::cpu_model;
inline nlohmann::ordered_json machine() { return machine_info(); }

}  // namespace avis::bench
