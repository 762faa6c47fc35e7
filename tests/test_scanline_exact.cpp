// The exact scanline sweep (scanline_visible_map: trapezoids in strips) against the exact rational
// oracle (tests/oracle.hpp), including facets that pierce each other, holes and transparency; and
// partition of unity on a triangle fan.
#include "exact_testing.hpp"
#include "scanline/scanline.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

using namespace avis;
using namespace avis::exacttest;

namespace {

void check_against_oracle(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent, int w, int h) {
    check_map_against_oracle(scanline_visible_map(facets, transparent, w, h), facets, transparent, w, h);
}

}  // namespace

TEST_CASE("exact sweep: single facets against the oracle", "[scanline][exact]") {
    check_against_oracle({make_facet(0, {{{1, 1}, {5, 1}, {5, 3}, {1, 3}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{0.5, 0.25}, {4.5, 0.25}, {4.5, 3.75}, {0.5, 3.75}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{-3, -2}, {9.5, 1.3}, {2.2, 8.7}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{0.3, 0.2}, {5.7, 0.4}, {5.2, 5.6}, {2.9, 2.1}, {0.4, 5.1}},
                                         {{1.1, 1.0}, {2.0, 1.9}, {1.3, 2.8}}},
                                     0, 0, 0)},
                         {false}, 6, 6);
}

TEST_CASE("exact sweep: random facets piercing each other, with holes and transparency", "[scanline][exact]") {
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> slope(-0.08, 0.08), off(-0.5, 0.5);
    for (int scene = 0; scene < 16; ++scene) {
        const int w = 7, h = 6;
        std::vector<ScreenFacet> facets;
        std::vector<bool> tr;
        const int n = 2 + scene % 5;
        for (int k = 0; k < n; ++k) {
            std::vector<Ring2> rings{k % 2 ? random_triangle(rng, -1, 8) : random_star(rng, -1, 8, 7, false)};
            if (k % 3 == 2) {  // a hole: a small triangle around the outer ring's first vertex's centroid side
                const Vec2 c = (rings[0][0] + rings[0][1] + rings[0][2]) / 3.0;
                rings.push_back({c + Vec2(-0.3, -0.2), c + Vec2(0.3, -0.2), c + Vec2(0, 0.3)});
            }
            // Tilted planes that cross inside the image: the facets pierce each other.
            facets.push_back(make_facet(k, rings, slope(rng), slope(rng), off(rng)));
            tr.push_back(scene >= 8 && k % 3 == 1);
        }
        INFO("scene " << scene);
        check_against_oracle(facets, tr, w, h);
    }
}

TEST_CASE("exact sweep: a triangle fan covers its pixels exactly once (no conflation)", "[scanline][exact]") {
    std::vector<ScreenFacet> fan;
    const Vec2 c(4.3, 3.7);
    const int n = 13;
    for (int k = 0; k < n; ++k) {
        const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
        fan.push_back(make_facet(k, {{c, c + 9.0 * Vec2(std::cos(a0), std::sin(a0)), c + 9.0 * Vec2(std::cos(a1), std::sin(a1))}},
                                 0.01 * k, -0.02, 0.1));
    }
    const VisibleMap m = scanline_visible_map(fan, std::vector<bool>(n, false), 8, 8);
    for (size_t p = 0; p < m.pixel_count(); ++p) CHECK(std::fabs(m.covered(p) - 1.0) <= 1e-12);
}

#include "core/exact_render.hpp"
#include "scanline_testing.hpp"

TEST_CASE("exact sweep on a closed mesh: no conflation, ids as the z-buffer's", "[scanline][exact]") {
    using namespace avis::scantest;
    const Scene scene = torus(24, 12, 1.0, 0.4);
    const Camera cam = camera_for(scene, 64, 48);
    Shader shader(scene, cam, ShadingMode::flat);
    Stats st;
    const VisibleMap m = scanline_exact_map(shader, st);
    const Frame exact = render_exact(m, shader);
    const SampleImage z = render_zbuffer(shader, st);
    size_t inside = 0, same = 0, covered = 0;
    for (int j = 1; j + 1 < cam.height; ++j)
        for (int i = 1; i + 1 < cam.width; ++i) {
            // A pixel whose 3 x 3 neighbourhood is all covered at the centres is inside the silhouette.
            bool all = true;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) all = all && z.id[(j + dj) * cam.width + i + di] >= 0;
            if (!all) continue;
            ++inside;
            CHECK(std::fabs(*exact.alpha.at(i, j) - 1.0) <= 1e-6);  // float image: 1 to its precision
            CHECK(std::fabs(m.covered(size_t(j) * cam.width + i) - 1.0) <= 1e-12);
        }
    for (int k = 0; k < cam.width * cam.height; ++k) {
        covered += z.id[k] >= 0;
        same += int(exact.ids.data[k]) == z.id[k];
    }
    CHECK(inside > 200);
    // Ids at pixel centres: the exact region containing the centre against the z-buffer's sample
    // (they may differ only where an edge or a depth tie passes through the centre).
    CHECK(same >= size_t(cam.width * cam.height) - 3);
    (void)covered;
}

// Hidden (about 8 s, all in the oracle): run with test_scanline_exact "[slow]".
TEST_CASE("exact sweep on a small projected closed mesh against the oracle", "[.][slow][scanline][exact]") {
    using namespace avis::scantest;
    // Small: the oracle's arrangement holds every pair's piercing line.
    const Scene scene = torus(4, 3, 1.0, 0.45);
    const Camera cam = camera_for(scene, 9, 7);
    Shader shader(scene, cam, ShadingMode::flat);
    const ProjectedScene proj = project_scene(shader);
    std::vector<ScreenFacet> facets;
    for (int f : proj.opaque) facets.push_back(proj.facets[f]);
    check_against_oracle(facets, std::vector<bool>(facets.size(), false), cam.width, cam.height);
}
