// The subcommands of `avis`. main.cpp parses the flags into these structs; each command
// returns the process exit code and prints its own one-line errors.
#pragma once

#include "cli/algorithms.hpp"
#include "cli/camera_args.hpp"

#include <string>
#include <vector>

namespace avis::cli {

struct RenderArgs : CameraArgs {  // the camera flags, then the rest
    std::string input;  // empty: the built-in demo scene
    std::string output = "out.png";
    std::string algo;  // empty: default_algorithm (zbuffer; with --aa exact the fastest exact producer)
    std::string aa = "none";
    std::string shading = "phong";
    std::vector<std::string> lights;
    std::string alpha, ids, stats, shadow_mask;
    std::string areas;  // --areas F.csv: the visible area of every facet id (--aa exact)
    std::string shadows = "none";  // none | volume | map
    double shadow_bias = ShadowOptions{}.bias;
    int shadow_map_size = ShadowOptions{}.map_size;
    int threads = 0;
    bool quiet = false;
    int views = 0;  // > 0: that many views orbiting the target, output names numbered
    AlgoOptions algo_options;
};

// `avis check INPUT`: every sample algorithm against the z-buffer at one sample per pixel.
struct CheckArgs : CameraArgs {
    std::string input;  // empty: the built-in demo scene
    std::string algos;  // comma-separated subset of algorithm_names(); empty: all
    std::string json;   // also write the report here (.json)
    int threads = 0;
    int max_print = 20;  // disagreements printed per algorithm
    bool print_ties = false;
    bool no_exact = false;  // skip the exact coverage comparison
    bool quiet = false;
    std::string shadows;    // none | volume | map; empty: check_cmd.cpp's default
    std::vector<std::string> lights;  // --light X,Y,Z[,I]: replace the scene's lights
    AlgoOptions algo_options;
};

// `avis bench`: algorithms x aa modes x scenes x sizes; JSON, CSV and SVG plots in `out`.
struct BenchArgs {
    std::string data;  // mesh directory; empty: /tmp/cgaldata/data/meshes when present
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

int cmd_render(const RenderArgs& args);
int cmd_bench(const BenchArgs& args);
int cmd_check(const CheckArgs& args);
int cmd_info(const std::string& input);
// `avis bsp INPUT`: builds the BSP tree of INPUT and prints its statistics.
int cmd_bsp(const std::string& input, const std::string& heuristic, unsigned seed, const std::string& stats);

// Prints "avis: error: <what>" on stderr and returns `code`.
int fail(const std::string& what, int code = 1);

}  // namespace avis::cli
