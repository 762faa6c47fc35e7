// The visibility algorithms the CLI can run, by name. Each algorithm folder adds its branch
// in algorithms.cpp (guarded by AVIS_HAVE_<FOLDER>); the rest of the CLI only sees names.
#pragma once

#include "core/error.hpp"
#include "core/render.hpp"
#include "core/scene.hpp"

#include <memory>
#include <string>
#include <vector>

namespace avis::cli {

// Flags that only some algorithms read.
struct AlgoOptions {
    std::string bsp_heuristic;  // empty: the algorithm's default
    unsigned seed = 1;
};

// A prepared algorithm: view-independent work (e.g. a BSP tree) is done once in prepare, and
// the renderer may then be called for any camera.
struct PreparedAlgorithm {
    std::string name;
    SampleRenderer render;
    std::shared_ptr<void> state;  // what `render` refers to (a tree, ...)
};

std::vector<std::string> algorithm_names();
// Prepares `name` for `scene` (which must outlive the result); build stats go to `stats`.
Result<PreparedAlgorithm> prepare_algorithm(const std::string& name, const Scene& scene, const AlgoOptions& opt,
                                            int threads, Stats& stats);

}  // namespace avis::cli
