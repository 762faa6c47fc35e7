// The subcommands of `avis`. main.cpp parses the flags into these structs; each command
// returns the process exit code and prints its own one-line errors.
#pragma once

#include "api/algorithms.hpp"
#include "api/camera_args.hpp"
#include "api/check.hpp"
#include "api/render.hpp"

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace avis::scaleout {
class Group;
}

namespace avis::cli {

// The CLI is one front end over the libraries and api/ (flag parsing and checking, algorithms by
// name), which the Python module shares.
using namespace avis::api;

// Registers the six camera flags of `app` into `c` (cli/camera_options.cpp).
void add_camera_options(CLI::App& app, CameraArgs& c);

struct RenderArgs : RenderSettings {  // the settings of the image (api/render.hpp), then the files
    std::string input;  // empty: the built-in demo scene
    std::string output = "out.png";
    std::string alpha, ids, stats, shadow_mask, depth;
    std::string shadow_counts;  // --shadow-counts F.pfm: the counter's layers (and F-hidden.pfm)
    std::string areas;  // --areas F.csv: the visible area of every facet id (--aa exact)
    std::string layers;           // -o F.exr: comma-separated ids, depth, alpha, shadow
    std::string exr_type = "half";  // -o F.exr: half | float colour
    bool quiet = false;
    int views = 0;  // > 0: that many views orbiting the target, output names numbered
    int tiles = 0;  // > 1: each image rendered as that many bands of rows (tasks of their own)
    std::string bsp_file;  // --bsp F: the saved BSP tree of the scene (--algo bsp)
    std::string share = "rebuild";  // over MPI: every rank builds (rebuild) or rank 0 broadcasts (broadcast)
    bool demo = false;  // the demo's defaults were applied: say what was done and how to render a mesh
};

// `avis check INPUT`: every sample algorithm against the z-buffer at one sample per pixel
// (api/check.hpp), then printed.
struct CheckArgs : CheckSettings {
    std::string input;  // empty: the built-in demo scene
    std::string json;   // also write the report here (.json)
    int max_print = 20;  // disagreements printed per algorithm
    bool print_ties = false;
    bool quiet = false;
};

// `avis bench`: algorithms x aa modes x scenes x sizes; JSON, CSV and SVG plots in `out`.
struct BenchArgs {
    std::string data;  // mesh directory; empty: libcgal-demo's (cli/cgal_data.hpp)
    std::string out = "bench-out";
    std::string algos, aa, sizes;  // comma-separated; empty: all algorithms, the default modes/sizes
    std::string shadows;           // comma-separated none|volume|map; empty: none,volume (when built)
    std::string scenes;            // comma-separated KIND:N (generated) or mesh files; empty: the defaults
    bool quick = false;
    bool quiet = false;
    bool peers = false;  // Embree and llvmpipe beside avis (a build with bench/peers)
    int threads = 0;
    int max_facets = 100000;  // meshes with more facets are skipped
    unsigned seed = 1;
    AlgoOptions algo_options;
};

// `avis draw INPUT -o out.svg|pdf`: the exact hidden-line drawing (core/exact/hidden_lines.hpp).
struct DrawArgs : CameraArgs {
    std::string input;
    std::string output = "out.svg";
    std::string stats;            // --stats F.json: counts and phase times
    double crease_angle = 30;     // degrees
    bool hidden = false;          // also the hidden lines, dashed, in a layer of their own
    bool no_intersections = false;
    double stroke_width = 1;      // px
    int precision = -1;           // decimals of the coordinates; -1: the shortest exact
    int threads = 0;
    bool quiet = false;
};

// Renders on the processes of `group` (one, or the ranks of an MPI launch): the same files for any
// number of ranks, written by rank 0.
int cmd_render(const RenderArgs& args, scaleout::Group& group);
int cmd_bench(const BenchArgs& args);
int cmd_check(const CheckArgs& args);
int cmd_info(const std::string& input);
int cmd_draw(const DrawArgs& args);
// `avis bsp INPUT`: builds the BSP tree of INPUT and prints its statistics.
// With `save`, also writes the tree there (docs/BSP_FORMAT.md), for `avis render --bsp`.
int cmd_bsp(const std::string& input, const std::string& heuristic, unsigned seed, const std::string& stats,
            const std::string& save);

// Prints "avis: error: <what>" on stderr and returns `code`.
int fail(const std::string& what, int code = 1);
// Whether fail() prints (off on the ranks other than 0 of an MPI launch: one line per error).
void print_errors(bool on);

}  // namespace avis::cli
