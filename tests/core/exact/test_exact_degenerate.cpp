// The exact producers (--aa exact: the BSP front to back through the coverage accumulator, the
// same accumulator by tiles with their own orders, and the scanline sweep) on degenerate scenes: zero-area facets, repeated and collinear
// vertices, duplicated and coplanar facets, T-junctions, cyclic overlaps, facets crossing the eye
// plane, huge and tiny coordinates. Their visible areas per pixel and facet must agree within
// 1e-9 px^2, and on the small ones equal the exact rational oracle's (tests/oracle.hpp).
#include "bsp/bsp.hpp"
#include "bsp/tiles.hpp"
#include "degenerate_scenes.hpp"
#include "exact_testing.hpp"
#include "scanline/scanline.hpp"
#include "scanline_testing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace avis;
using namespace avis::exacttest;
using scantest::planar_facet;

namespace {

// A parallel view down -z of the square [-h, h]^2, w x w pixels.
Camera ortho_square(const Scene& s, double h, int w) {
    CameraSpec spec;
    spec.eye = {0, 0, 10};
    spec.target = {0, 0, 0};
    spec.fov_deg = 2 * std::atan(h / 10) * 180 / M_PI;
    spec.width = spec.height = w;
    spec.ortho = true;
    return make_camera(spec, s.bounds()).value();
}

// The producers on `scene` seen by `cam` (tiles of 8 pixels: window boundaries in every scene);
// with `oracle`, the scanline map against the oracle too.
// Facets listed in `tied` are world-space coplanar: which of them is seen where they overlap is a
// tie (core/depth_tie.hpp), left to each algorithm's rule, so only their summed area is compared.
void check_producers(const Scene& scene, const Camera& cam, bool oracle, const std::vector<int>& tied = {}) {
    const RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    auto tree = build_bsp(scene);
    REQUIRE(tree.ok());
    const VisibleMap bsp = bsp_exact_map(*tree, ctx, st);
    const VisibleMap scan = scanline_exact_map(ctx, st);
    auto merge = [&](std::map<oracle::AreaKey, double> m) {
        std::map<oracle::AreaKey, double> out;
        for (const auto& [k, v] : m) {
            oracle::AreaKey key = k;
            if (std::find(tied.begin(), tied.end(), key.second[0]) != tied.end()) key.second[0] = tied[0];
            out[key] += v;
        }
        return out;
    };
    TilesOptions to;
    to.tile = 8;
    const VisibleMap til = tiles_exact_map(ctx, st, to);
    const auto a = merge(map_by_key(bsp));
    for (const auto& [name, map] : {std::pair<const char*, const VisibleMap*>{"scanline", &scan}, {"tiles", &til}}) {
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
    if (!oracle || !tied.empty()) return;
    const ProjectedScene proj = project_scene(ctx);
    std::vector<ScreenFacet> facets;
    for (int f : proj.opaque) facets.push_back(proj.facets[f]);
    check_map_against_oracle(scan, facets, std::vector<bool>(facets.size(), false), cam.width, cam.height);
}

}  // namespace

TEST_CASE("exact producers: zero-area facets, repeated and collinear vertices", "[exact][degenerate]") {
    Scene s;
    s.facets.push_back(planar_facet(0, {{{-6, -6}, {6, 6}, {0, 0}}}, 0, 0, 1));         // collinear, in front
    s.facets.push_back(planar_facet(1, {{{-6, 2}, {-6, 2}, {-6, 2}}}, 0, 0, 1));        // one point
    s.facets.push_back(planar_facet(2, {{{-5, -5}, {-5, -5}, {0, -5}, {5, -5}, {5, 0}, {5, 5}, {5, 5}, {-5, 5}}}, 0.0625,
                                    0.125, 0));                                       // repeated corners, collinear midpoints
    s.facets.push_back(planar_facet(3, {{{-4.25, -7}, {-4.25, 7}, {-4.25, 0}}}, 0, 0, 2));  // vertical segment
    s.facets.push_back(planar_facet(4, {{{-7, 6.3}, {7, 6.3}, {0, 6.3}}}, 0, 0, 2));        // horizontal segment
    s.facets.push_back(planar_facet(5, {{{-7, -7}, {7, -7}, {0, 7}, {0, 7}, {-7, -7}}}, -0.125, 0, -2));  // closing repeat
    check_producers(s, ortho_square(s, 8, 16), true);
}

// Regression: the square's first three distinct vertices (-5, -5), (0, -5), (5, -5) are collinear
// in world space and project to a sliver; the sweep (and the oracle) took the depth plane through
// them, which put the square behind facet 5 over part of it (0.66 px^2 per pixel against the BSP).
TEST_CASE("exact producers: zero-area and repeated vertices in perspective", "[exact][degenerate]") {
    Scene s;
    s.facets.push_back(planar_facet(0, {{{-6, -6}, {6, 6}, {0, 0}}}, 0, 0, 1));
    s.facets.push_back(planar_facet(2, {{{-5, -5}, {-5, -5}, {0, -5}, {5, -5}, {5, 0}, {5, 5}, {5, 5}, {-5, 5}}}, 0.0625,
                                    0.125, 0));
    s.facets.push_back(planar_facet(5, {{{-7, -7}, {7, -7}, {0, 7}, {0, 7}, {-7, -7}}}, -0.125, 0, -2));
    check_producers(s, scantest::camera_for(s, 90, 70), true);
}

TEST_CASE("exact producers: duplicated facets", "[exact][degenerate]") {
    Scene s;
    for (const Facet& f : scantest::random_scene(7, 6, 2).facets)
        for (int copy = 0; copy < 2; ++copy) {
            Facet g = f;
            g.id = int(s.facets.size());
            s.facets.push_back(g);
        }
    check_producers(s, scantest::camera_for(s, 80, 60), false);
}

TEST_CASE("exact producers: coplanar overlapping facets and a T-junction", "[exact][degenerate]") {
    Scene s = degenerate::coplanar_and_t_junction();
    // Facets 0 and 1 are coplanar: the BSP puts them in one node in scene order; the sweep decides
    // their order on the depth planes of their projected (rounded) vertices.
    check_producers(s, ortho_square(s, 8, 12), false, {0, 1});
    check_producers(s, scantest::camera_for(s, 64, 64), false, {0, 1});
    // Without the coplanar pair, the T-junction against the oracle.
    s.facets.erase(s.facets.begin(), s.facets.begin() + 2);
    check_producers(s, ortho_square(s, 8, 12), true);
}

// At 100x100 the BSP producer once left 0.12 px^2 of pixel (53, 58) uncovered where the sweep and
// the oracle see facet 3: a NaN crossing of two edge lines parallel in doubles (literal fragments
// in test_exact_coverage's "two edge lines parallel in doubles").
TEST_CASE("exact producers: cyclic overlaps and piercing", "[exact][degenerate]") {
    Scene s = degenerate::cyclic_slabs();
    // A facet piercing all three.
    s.facets.push_back(planar_facet(3, {{{-5, -5}, {5, -4}, {0, 6}}}, 0.03125, -0.0625, 0.125));
    check_producers(s, ortho_square(s, 8, 12), true);
    check_producers(s, scantest::camera_for(s, 100, 100), true);
}

TEST_CASE("exact producers: facets crossing the eye plane", "[exact][degenerate]") {
    const Scene s = degenerate::eye_plane_scene();
    check_producers(s, degenerate::eye_plane_camera(s, 100, 75), false);
}

TEST_CASE("exact producers: huge and tiny coordinates", "[exact][degenerate]") {
    for (double scale : {1e-150, 1e-12, 1e12, 1e150}) {
        Scene s = scantest::random_scene(11, 12, 3);
        for (Facet& f : s.facets)
            for (Ring3& r : f.rings)
                for (Vec3& p : r) p *= scale;
        INFO("scale " << scale);
        check_producers(s, scantest::camera_for(s, 60, 45), false);
    }
}
