// The subcommands of `avis`. main.cpp parses the flags into these structs; each command
// returns the process exit code and prints its own one-line errors.
#pragma once

#include "cli/algorithms.hpp"

#include <string>
#include <vector>

namespace avis::cli {

struct RenderArgs {
    std::string input;  // empty: the built-in demo scene
    std::string output = "out.png";
    std::string algo = "zbuffer";
    std::string aa = "none";
    std::string shading = "phong";
    std::string eye, target, up = "0,1,0";
    double fov = 40;
    bool fov_set = false;
    bool ortho = false;
    std::vector<std::string> lights;
    std::string size;  // empty: the scene file's, or 800x600
    std::string alpha, ids, stats, shadow_mask;
    int threads = 0;
    bool quiet = false;
    int views = 0;  // > 0: that many views orbiting the target, output names numbered
    AlgoOptions algo_options;
};

int cmd_render(const RenderArgs& args);
int cmd_info(const std::string& input);
// `avis bsp INPUT`: builds the BSP tree of INPUT and prints its statistics.
int cmd_bsp(const std::string& input, const std::string& heuristic, unsigned seed, const std::string& stats);

// Prints "avis: error: <what>" on stderr and returns `code`.
int fail(const std::string& what, int code = 1);

}  // namespace avis::cli
