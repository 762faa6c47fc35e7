// The exact producers on one scene (--aa exact: the BSP front to back through the coverage
// accumulator, the same accumulator by tiles with their own orders, the scanline sweep, Warnock's
// subdivision): their visible areas per (pixel, facet, transparent layers) must agree within
// 1e-9 px^2, and on small scenes equal the exact rational oracle's (tests/oracle.hpp).
#pragma once

#include "bsp/bsp.hpp"
#include "bsp/tiles.hpp"
#include "exact_testing.hpp"
#include "scanline/scanline.hpp"
#include "warnock/warnock.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace avis::exacttest {

// The producers on `scene` seen by `cam` (tiles of 8 pixels: window boundaries in every scene),
// each against the BSP's map; with `oracle`, the sweep's map against the oracle too. Facets listed
// in `tied` are world-space coplanar: which of them is seen where they overlap is a tie
// (core/depth_tie.hpp), left to each algorithm's rule, so only their summed area is compared.
// Returns the producers' statistics (Warnock's in "warnock_exact"). The BSP is built with `bsp_options`.
inline Stats check_producers(const Scene& scene, const Camera& cam, bool oracle, const std::vector<int>& tied = {},
                             const BspOptions& bsp_options = {}) {
    const RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    auto tree = build_bsp(scene, bsp_options);
    REQUIRE(tree.ok());
    const VisibleMap bsp = bsp_exact_map(*tree, ctx, st);
    const VisibleMap scan = scanline_exact_map(ctx, st);
    TilesOptions to;
    to.tile = 8;
    const VisibleMap til = tiles_exact_map(ctx, st, to);
    const VisibleMap wn = warnock_exact_map(ctx, st);
    CHECK(st["warnock_exact"]["recursion_bound_hit"] == 0);
    auto merge = [&](const std::map<oracle::AreaKey, double>& m) {
        std::map<oracle::AreaKey, double> out;
        for (const auto& [k, v] : m) {
            oracle::AreaKey key = k;
            if (std::find(tied.begin(), tied.end(), key.second[0]) != tied.end()) key.second[0] = tied[0];
            out[key] += v;
        }
        return out;
    };
    const auto a = merge(map_by_key(bsp));
    for (const auto& [name, map] : {std::pair<const char*, const VisibleMap*>{"scanline", &scan}, {"tiles", &til},
                                    {"warnock", &wn}}) {
        const auto b = merge(map_by_key(*map));
        std::map<oracle::AreaKey, std::pair<double, double>> all;
        for (const auto& [k, v] : a) all[k].first = v;
        for (const auto& [k, v] : b) all[k].second = v;
        size_t bad = 0;
        double covered = 0;
        for (const auto& [k, v] : all) {
            covered += v.first;
            if (std::fabs(v.first - v.second) <= 1e-9) continue;
            if (++bad > 5) break;
            INFO("pixel " << k.first % cam.width << "," << k.first / cam.width << " facet " << k.second[0] << " bsp "
                          << v.first << " " << name << " " << v.second);
            CHECK(std::fabs(v.first - v.second) <= 1e-9);
        }
        CHECK(bad == 0);
        CHECK(covered > 0);
    }
    if (oracle && tied.empty()) {
        const ProjectedScene proj = project_scene(ctx);
        std::vector<ScreenFacet> facets;
        std::vector<bool> transparent;
        for (const std::vector<int>* l : {&proj.opaque, &proj.transparent})
            for (int f : *l) facets.push_back(proj.facets[f]), transparent.push_back(l == &proj.transparent);
        check_map_against_oracle(scan, facets, transparent, cam.width, cam.height);
    }
    return st;
}

}  // namespace avis::exacttest
