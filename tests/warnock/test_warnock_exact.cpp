// The exact Warnock variant (--aa exact --algo warnock): its VisibleMap against the BSP producer's
// per (pixel, facet, transparent layers) within 1e-9 px^2 and, on small scenes, against the exact
// rational oracle (tests/oracle.hpp): random concave facets with holes piercing each other,
// cyclic slabs, the shared degenerate scenes, piercing quads, holey facets, a closed torus and
// transparent facets.
#include "bsp/bsp.hpp"
#include "degenerate_scenes.hpp"
#include "exact_testing.hpp"
#include "scanline_testing.hpp"
#include "warnock/warnock.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace avis;
using namespace avis::exacttest;
using scantest::camera_for;
using scantest::planar_facet;
using scantest::random_scene;

namespace {

// Warnock's map against the BSP's; facets listed in `tied` are world-space coplanar (a tie: only
// their summed area is compared). With `oracle` (and no ties), against the rational oracle too.
Stats check_producer(const Scene& scene, const Camera& cam, bool oracle, const std::vector<int>& tied = {}) {
    const RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    auto tree = build_bsp(scene);
    REQUIRE(tree.ok());
    const VisibleMap bsp = bsp_exact_map(*tree, ctx, st);
    const VisibleMap wn = warnock_exact_map(ctx, st);
    auto merge = [&](std::map<oracle::AreaKey, double> m) {
        std::map<oracle::AreaKey, double> out;
        for (const auto& [k, v] : m) {
            oracle::AreaKey key = k;
            if (std::find(tied.begin(), tied.end(), key.second[0]) != tied.end()) key.second[0] = tied[0];
            out[key] += v;
        }
        return out;
    };
    const auto a = merge(map_by_key(bsp)), b = merge(map_by_key(wn));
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
                      << v.first << " warnock " << v.second);
        CHECK(std::fabs(v.first - v.second) <= 1e-9);
    }
    CHECK(bad == 0);
    CHECK(covered > 0);
    CHECK(st["warnock_exact"]["recursion_bound_hit"] == 0);
    if (oracle && tied.empty()) {
        const ProjectedScene proj = project_scene(ctx);
        std::vector<ScreenFacet> facets;
        std::vector<bool> transparent;
        for (const std::vector<int>* l : {&proj.opaque, &proj.transparent})
            for (int f : *l) facets.push_back(proj.facets[f]), transparent.push_back(l == &proj.transparent);
        check_map_against_oracle(wn, facets, transparent, cam.width, cam.height);
    }
    return st["warnock_exact"];
}

}  // namespace

TEST_CASE("exact warnock: random concave facets with holes, piercing each other", "[warnock][exact]") {
    long long cuts = 0;
    for (uint64_t seed : {1, 2, 3}) {
        const Scene s = random_scene(seed, 8, 2);
        // The rational oracle on one seed (it dominates the time under the sanitizers).
        cuts += check_producer(s, camera_for(s, 40, 30), seed == 1)["pair_cuts"].get<long long>();
        check_producer(s, camera_for(s, 64, 48, true), false);
    }
    CHECK(cuts > 0);  // piercing lines cut regions
}

TEST_CASE("exact warnock: cyclic slabs, piercing quads, holey facets, a torus", "[warnock][exact]") {
    const Scene c = degenerate::cyclic_slabs();
    check_producer(c, camera_for(c, 40, 40), true);
    check_producer(c, degenerate::grid_camera(c), false);
    const Scene p = gen::piercing_quads(3);
    check_producer(p, camera_for(p, 48, 36), false);
    const Scene h = gen::holey_facets(3);
    check_producer(h, camera_for(h, 60, 45), false);
    const Scene t = scantest::torus(12, 8);
    const Stats st = check_producer(t, camera_for(t, 80, 60), false);
    CHECK(st["surrounding_in_front"].get<long long>() > 0);
}

TEST_CASE("exact warnock: degenerate scenes", "[warnock][exact][degenerate]") {
    {
        Scene s;
        s.facets.push_back(planar_facet(0, {{{-6, -6}, {6, 6}, {0, 0}}}, 0, 0, 1));
        s.facets.push_back(planar_facet(1, {{{-6, 2}, {-6, 2}, {-6, 2}}}, 0, 0, 1));
        s.facets.push_back(planar_facet(2, {{{-5, -5}, {-5, -5}, {0, -5}, {5, -5}, {5, 0}, {5, 5}, {5, 5}, {-5, 5}}}, 0, 0, 0));
        s.facets.push_back(planar_facet(3, {{{-4.25, -7}, {-4.25, 7}, {-4.25, 0}}}, 0, 0, 2));
        check_producer(s, degenerate::grid_camera(s), false);
    }
    {
        const Scene s = degenerate::coplanar_and_t_junction();
        check_producer(s, degenerate::grid_camera(s), false, {0, 1});
    }
    {
        const Scene s = degenerate::eye_plane_scene();
        check_producer(s, degenerate::eye_plane_camera(s, 64, 48), false);
    }
}

TEST_CASE("exact warnock: transparent facets are layers over what lies behind", "[warnock][exact]") {
    Scene s = random_scene(11, 8, 1);
    Material glass;
    glass.kt = 0.4;
    s.materials.push_back(glass);
    for (size_t f = 0; f < s.facets.size(); f += 3) s.facets[f].material = 1;
    check_producer(s, camera_for(s, 40, 30), true);
}

TEST_CASE("exact warnock: the map does not depend on the thread count", "[warnock][exact]") {
    const Scene s = random_scene(4, 12, 2);
    const Camera cam = camera_for(s, 128, 96);  // windows of 4096 pixels and more: quarters in parallel
    const RenderContext ctx(s, cam, ShadingMode::flat);
    Stats a, b;
    const VisibleMap one = warnock_exact_map(ctx, a, 1), all = warnock_exact_map(ctx, b, 0);
    CHECK(a["warnock_exact"] == b["warnock_exact"]);
    REQUIRE(one.pixel_first == all.pixel_first);
    Ring2 ra, rb;
    for (size_t p = 0; p < one.pixel_count(); ++p)
        for (uint32_t r = one.begin(p); r < one.end(p); ++r) {
            const VisibleRegion &x = one.regions[r], &y = all.regions[r];
            CHECK(x.facet == y.facet);
            CHECK(x.layer_count == y.layer_count);
            one.ring(p, x, ra);
            all.ring(p, y, rb);
            CHECK(ra == rb);
        }
}
