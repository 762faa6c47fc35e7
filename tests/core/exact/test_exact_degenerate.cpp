// The exact producers (tests/exact_producers.hpp: the BSP, tiles, the scanline sweep, Warnock)
// on degenerate scenes: zero-area facets, repeated and collinear vertices, duplicated and
// coplanar facets, T-junctions, cyclic overlaps, facets crossing the eye plane, huge and tiny
// coordinates. Their visible areas per pixel and facet must agree within 1e-9 px^2, and on the
// small ones equal the exact rational oracle's (tests/oracle.hpp).
#include "core/exact/convex_pieces.hpp"
#include "degenerate_scenes.hpp"
#include "exact_producers.hpp"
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
    const Scene s = degenerate::duplicated(scantest::random_scene(7, 6, 2));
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

// Regression: a band of a 40-segment sphere (its facets 1840 to 2299) seen from (0.4, 0.5, 4).
// The BSP cuts a thin facet a few ulps from its apex: the two split vertices there round to
// doubles one ulp apart in the wrong order, and the projected fragment crosses itself near the
// apex. Decomposed as a concave ring (a constrained triangulation whose crossing point snapped
// to a far vertex), it lost its whole body: 1e-5 px^2 of pixel (23, 7) went to a facet behind.
// The fragments go in as the convex hull of their projection.
TEST_CASE("exact producers: BSP fragments a few ulps from convex once projected", "[exact][degenerate]") {
    const Scene sphere = gen::uv_sphere(40);
    Scene s;
    for (size_t f = 1840; f < 2300; ++f) {
        s.facets.push_back(sphere.facets[f]);
        s.facets.back().id = int(s.facets.size()) - 1;
    }
    CameraSpec spec;
    spec.eye = {0.4, 0.5, 4};
    spec.target = {0, 0, 0};
    spec.up = {0, 1, 0};
    spec.fov_deg = 40;
    spec.width = 32;
    spec.height = 24;
    const Camera cam = make_camera(spec, s.bounds()).value();
    // The scene still has such fragments in the tree built without axis-aligned planes.
    BspOptions o;
    o.axis_above = 0;
    const BspTree tree = build_bsp(s, o).value();
    const RenderContext ctx(s, cam, ShadingMode::flat);
    size_t crossing = 0;
    for (const BspFragment& fr : tree.fragments) {
        ScreenFacet sf;
        if (!project_facet(cam, ctx.clip_rings(fr.facet, {fragment_ring(tree, fr)}), fr.facet, 0, sf)) continue;
        Ring2 r;
        for (const ScreenVertex& v : sf.rings[0]) r.push_back({v.p.x, v.p.y});
        clean_ring(r);
        crossing += r.size() >= 3 && !is_convex(r);
    }
    CHECK(crossing > 0);
    check_producers(s, cam, false, {}, o);
}
