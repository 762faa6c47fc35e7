// The visibility algorithms the CLI can run, by name. Each algorithm folder adds its branch
// in algorithms.cpp; the rest of the CLI only sees names.
#pragma once

#include "core/error.hpp"
#include "core/render.hpp"
#include "core/scene.hpp"
#include "core/shadow.hpp"
#include "core/exact/pipeline.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace avis {
struct BspTree;
}

namespace avis::api {

// Flags that only some algorithms read.
struct AlgoOptions {
    std::string bsp_heuristic;  // empty: the algorithm's default
    unsigned seed = 1;
    bool cull_back_faces = false;  // exact BSP producer: cull back faces of closed objects (assumes no self-intersection)
    // --algo bsp: this tree (built or loaded before, e.g. `--bsp FILE`, for the same scene) instead
    // of building one.
    std::shared_ptr<const BspTree> tree;
};

// A prepared algorithm: view-independent work (e.g. a BSP tree) is done once in prepare, and
// the renderer may then be called for any camera; `exact` is its producer for core's exact
// pipeline (core/exact/pipeline.hpp, --aa exact).

struct PreparedAlgorithm {
    std::string name;
    SampleRenderer render;
    std::shared_ptr<void> state;  // what `render` refers to (a tree, ...)
    ExactProducer exact;          // empty when the algorithm has no exact producer
};

std::vector<std::string> algorithm_names();
// The algorithm of an empty --algo: the fastest exact producer with --aa exact, else the z-buffer.
std::string default_algorithm(bool exact);
// Checks, before any work, that `name` exists, that its options parse, and (exact) that it has an
// exact producer. The error names the flag.
Status check_algorithm(const std::string& name, const AlgoOptions& opt, bool exact);
// The algorithms of a comma-separated --algos list (empty: all of algorithm_names()), each
// checked to exist; the error names the first unknown one.
Result<std::vector<std::string>> parse_algorithm_list(const std::string& list);
// Prepares `name` for `scene` (which must outlive the result); build stats go to `stats`.
Result<PreparedAlgorithm> prepare_algorithm(const std::string& name, const Scene& scene, const AlgoOptions& opt,
                                            int threads, Stats& stats);

// --shadows METHOD with --shadow-bias and --shadow-map-size, checked (the error names the flag).
Result<ShadowOptions> parse_shadow_options(const std::string& method, double bias, int map_size);
// The shadows of --shadows (shadowvol's make_shadows) as a factory for RenderOptions::shadows.
// make_shadows' first error (e.g. too many lights) is kept in `*error`; the factory then returns
// null, and the caller must report `*error` after rendering. An error here: shadows not built in.
Result<ShadowFactory> shadow_factory(const ShadowOptions& opt, std::shared_ptr<std::optional<Error>> error);

}  // namespace avis::api
