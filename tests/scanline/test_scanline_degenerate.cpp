// The scanline algorithm on degenerate scenes (zero-area facets, repeated and
// collinear vertices, coplanar and duplicated facets, T-junctions, cyclic overlaps, facets
// crossing the eye plane, huge and tiny coordinates) and on horizontal edges and vertices on
// scanlines and pixel centres: no crash, and the z-buffer's ids at every pixel centre (except at
// depth ties, which are checked against the tie rule where they are exact).
#include "degenerate_scenes.hpp"
#include "scanline_testing.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::scantest;

namespace {

void check_both(const Scene& scene, const Camera& cam) {
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
        const Comparison c = compare(scene, cam, mode);
        INFO("mode " << (mode == ScanlineMode::span ? "span" : "zbuf") << " covered " << c.covered << " mismatches "
                     << c.mismatches << " ties " << c.ties << " first: " << c.first);
        CHECK(c.covered > 0);
        CHECK(c.mismatches == c.ties);
        if (mode == ScanlineMode::zbuf) CHECK(c.mismatches == 0);
        CHECK(c.colour_diffs == 0);
    }
}

SampleImage render(const Scene& scene, const Camera& cam, ScanlineMode mode) {
    RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    return render_scanline(ctx, st, mode);
}

using degenerate::grid_camera;

}  // namespace

TEST_CASE("zero-area facets, repeated and collinear vertices", "[scanline][degenerate]") {
    // The segment along the raster diagonal may hold the centres it passes through (core fill
    // does the same; the comparison with the z-buffer includes it).
    const Scene s = degenerate::zero_area_scene();
    const Camera cam = grid_camera(s);
    check_both(s, cam);
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
        const SampleImage img = render(s, cam, mode);
        for (int j = 0; j < 64; ++j)
            for (int i = 0; i < 64; ++i) {
                const int id = img.id[j * 64 + i];
                if (id == 0) CHECK(i + j == 63);  // only centres exactly on the degenerate diagonal
                else if (id != 2) CHECK(id == -1);
            }
        CHECK(degenerate::square_pixels(img) == 40 * 40);
    }
}

TEST_CASE("duplicated facets: the first one in the scene wins everywhere", "[scanline][degenerate]") {
    const Scene s = degenerate::duplicated(random_scene(7, 6, 2));
    const Camera cam = camera_for(s, 160, 120);
    check_both(s, cam);
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf})
        for (int id : render(s, cam, mode).id) CHECK((id == -1 || id % 2 == 0));
}

TEST_CASE("coplanar overlapping facets and a T-junction", "[scanline][degenerate]") {
    const Scene s = degenerate::coplanar_and_t_junction();
    const Camera cam = grid_camera(s);
    check_both(s, cam);
    // The T-junction is watertight: every centre of [2, 7] x [-7, 7] is covered by exactly one.
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf})
        CHECK(degenerate::t_junction_gaps(render(s, cam, mode)) == 0);
}

TEST_CASE("cyclic overlaps: three slabs each above the next", "[scanline][degenerate]") {
    const Scene s = degenerate::cyclic_slabs();
    const Camera cam = grid_camera(s);
    check_both(s, cam);
    check_both(s, camera_for(s, 200, 200));
    // Who is seen where exactly two slabs overlap: the relation must be a cycle.
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf})
        CHECK(degenerate::slabs_seen_cyclically(s, [&](const Scene& x) { return render(x, cam, mode); }));
}

TEST_CASE("facets crossing the eye plane", "[scanline][degenerate]") {
    const Scene s = degenerate::eye_plane_scene();
    check_both(s, degenerate::eye_plane_camera(s, 200, 150));
}

TEST_CASE("huge and tiny coordinates", "[scanline][degenerate]") {
    for (double scale : {1e-150, 1e-12, 1e12, 1e150}) {
        Scene s = random_scene(11, 12, 3);
        for (Facet& f : s.facets)
            for (Ring3& r : f.rings)
                for (Vec3& p : r) p *= scale;
        INFO("scale " << scale);
        check_both(s, camera_for(s, 120, 90));
    }
}

TEST_CASE("horizontal edges, vertices on scanlines and pixel centres, shared vertices", "[scanline][degenerate]") {
    Scene s;
    // A staircase of horizontal and vertical edges on the pixel-centre grid (x = k / 4 + 1 / 8).
    Ring2 stairs{{-7.875, -7.875}};
    for (int k = 0; k < 12; ++k) {
        stairs.push_back({-7.875 + (k + 1) * 1.125, -7.875 + k * 1.125});
        stairs.push_back({-7.875 + (k + 1) * 1.125, -7.875 + (k + 1) * 1.125});
    }
    stairs.push_back({-7.875, -7.875 + 12 * 1.125});
    s.facets.push_back(planar_facet(0, {stairs}, 0.125, 0, 1));
    // A fan of triangles around a vertex on a pixel centre, tilted, piercing the staircase along
    // y = x + 4 - 1/8, which passes between the grid camera's pixel centres (y - x = 0 mod 1/4
    // there): on a centre, the z-buffer's rounded depths can pick the facet that the exact rule
    // finds farther (by 1e-16 in ndc z), a real disagreement that no tolerance may excuse.
    const int n = 24;
    for (int k = 0; k < n; ++k) {
        const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
        Ring2 t{{0.125, 0.125},
                {std::round((0.125 + 6 * std::cos(a0)) * 8) / 8, std::round((0.125 + 6 * std::sin(a0)) * 8) / 8},
                {std::round((0.125 + 6 * std::cos(a1)) * 8) / 8, std::round((0.125 + 6 * std::sin(a1)) * 8) / 8}};
        s.facets.push_back(planar_facet(1 + k, {t}, -0.125, 0.25, 1.0 / 32));
    }
    const Camera cam = grid_camera(s);
    check_both(s, cam);
    check_both(s, camera_for(s, 97, 61));
}

TEST_CASE("an empty scene and a scene entirely outside the view", "[scanline][degenerate]") {
    Scene empty;
    Scene outside;
    outside.facets.push_back(degenerate::rect(0, 100, 100, 120, 120, 0));
    const Camera cam = grid_camera(empty);
    for (const Scene* s : {&empty, &outside})
        for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
            RenderContext ctx(*s, cam, ShadingMode::flat);
            Stats st;
            const SampleImage img = render_scanline(ctx, st, mode);
            CHECK(img.width == 64);
            for (int id : img.id) CHECK(id == -1);
            CHECK(st["scanline"]["spans"] == 0);
        }
}
