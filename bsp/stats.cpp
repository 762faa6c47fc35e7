// Statistics of a BSP tree (Fuchs, Kedem & Naylor 1980 measure a tree by its size, the number of
// fragments that splitting creates, and its depth): for --stats and `avis bsp INPUT`.
#include "bsp/bsp.hpp"

#include <cstdio>

namespace avis {

Stats bsp_tree_stats(const BspTree& t) {
    const BspBuildStats& s = t.stats;
    Stats j;
    j["heuristic"] = t.options.str();
    j["axis_above"] = t.options.axis_above;
    j["seed"] = t.options.seed;
    j["input_facets"] = s.input_facets;
    j["pieces"] = s.pieces;
    j["zero_area"] = s.zero_area;
    j["non_planar"] = s.non_planar;
    j["fallback_triangulated"] = s.fallback;
    j["fragments"] = t.fragments.size();
    j["splits"] = s.splits;
    j["axis_planes"] = s.axis_planes;
    j["fragments_per_facet"] = s.input_facets ? double(t.fragments.size()) / double(s.input_facets) : 0.0;
    j["nodes"] = t.nodes.size();
    j["depth_max"] = s.depth_max;
    j["depth_mean"] = s.depth_mean;
    j["points"] = t.points.size();
    j["planes"] = t.planes.size();
    j["vertices"] = s.vertices;
    j["rounded_exactly"] = s.rounded_exactly;
    j["time"] = {{"prepare", s.time_prepare}, {"build", s.time_build}, {"round", s.time_round}};
    return j;
}

std::string bsp_summary(const BspTree& t) {
    const BspBuildStats& s = t.stats;
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "heuristic        %s (seed %llu)\n"
                  "input facets     %zu (%zu convex pieces, %zu zero-area, %zu non-planar, %zu fan fallback)\n"
                  "fragments        %zu (%.3f per facet), %zu splits\n"
                  "nodes            %zu, depth max %d, mean %.2f\n"
                  "exact vertices   %zu (%zu input points), %zu planes\n"
                  "time             prepare %.3f s, build %.3f s, round %.3f s\n",
                  t.options.str().c_str(), (unsigned long long)t.options.seed, s.input_facets, s.pieces, s.zero_area,
                  s.non_planar, s.fallback, t.fragments.size(),
                  s.input_facets ? double(t.fragments.size()) / double(s.input_facets) : 0.0, s.splits, t.nodes.size(),
                  s.depth_max, s.depth_mean, s.vertices, t.points.size(), t.planes.size(), s.time_prepare, s.time_build,
                  s.time_round);
    return buf;
}

void add_bsp_stats(const BspTree& t, Stats& stats) {
    Stats j = bsp_tree_stats(t);
    for (auto& [key, value] : j.items())
        if (key != "time") stats["bsp"][key] = value;
    auto add = [&](const char* phase, double sec) {
        auto& x = stats["time"][phase];
        x = (x.is_number() ? x.get<double>() : 0.0) + sec;
    };
    add("bsp_prepare", t.stats.time_prepare);
    add("build", t.stats.time_build + t.stats.time_round);
}

}  // namespace avis
