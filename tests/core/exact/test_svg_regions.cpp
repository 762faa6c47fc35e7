// The SVG's merged regions (core/exact/svg.hpp): per colour key, loops that keep a vertex only
// where the boundary changes line (the exact producers' edge lines, VisibleMap::lines), so that
// they do not depend on the pixel grid, and whose area is the per-pixel map's.
#include "core/exact/svg.hpp"

#include "bsp/bsp.hpp"
#include "bsp/tiles.hpp"
#include "core/generators.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using namespace avis;

namespace {

Facet quad(int id, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    Facet f;
    f.id = id;
    f.rings = {{a, b, c, d}};
    return f;
}

double loops_area(const std::vector<Ring2>& loops) {
    double a = 0;
    for (const Ring2& l : loops) a += signed_area(l);
    return a;  // regions are stored with positive signed area (orient2d > 0 inside), holes negative
}

enum class Producer { tiles, bsp };

struct Drawn {
    VisibleMap map;
    std::vector<SvgRegion> regions;
};

Drawn regions(const Scene& sc, int w, int h, Vec3 eye, bool ortho, Producer p, bool lines = true) {
    const Camera cam = test::camera(sc, w, h, eye, {0, 0, 0}, ortho);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    ctx.set_keep_edge_lines(lines);
    Stats st;
    Drawn r;
    if (p == Producer::tiles) {
        TilesOptions to;
        to.tile = 8;
        r.map = tiles_exact_map(ctx, st, to);
    } else {
        auto tree = build_bsp(sc);
        REQUIRE(tree.ok());
        r.map = bsp_exact_map(*tree, ctx, st);
    }
    if (lines) CHECK(r.map.lines.size() == r.map.points.size());
    r.regions = svg_regions(r.map, ctx);
    return r;
}

void check_areas(const Drawn& r, size_t facets) {
    const std::vector<double> per_facet = r.map.facet_areas(facets);
    std::vector<double> svg(facets, 0);
    for (const SvgRegion& s : r.regions) {
        REQUIRE(s.facet >= 0);
        svg[size_t(s.facet)] += loops_area(s.loops);
        CHECK(std::fabs(loops_area(s.loops) - s.area) <= 1e-9);
    }
    for (size_t f = 0; f < facets; ++f) {
        INFO("facet " << f);
        CHECK(std::fabs(svg[f] - per_facet[f]) <= 1e-9);
    }
}

size_t vertices(const SvgRegion& s) {
    size_t n = 0;
    for (const Ring2& l : s.loops) n += l.size();
    return n;
}

}  // namespace

TEST_CASE("SVG regions: vertices only at the corners and occlusion events, at any image size", "[exact][svg]") {
    // A front quad over the corner of a back quad, a triangle piercing the back quad.
    Scene sc;
    sc.facets.push_back(quad(0, {-0.9, -0.7, 0.5}, {0.1, -0.7, 0.5}, {0.1, 0.2, 0.5}, {-0.9, 0.2, 0.5}));
    sc.facets.push_back(quad(1, {-0.4, -0.3, 0}, {0.8, -0.3, 0}, {0.8, 0.7, 0}, {-0.4, 0.7, 0}));
    sc.facets.push_back(test::triangle(2, {0.3, 0.5, -0.5}, {0.6, 0.1, 0.5}, {0.7, 0.6, 0.4}));
    for (Producer p : {Producer::tiles, Producer::bsp})
        for (bool ortho : {true, false}) {
            INFO("producer " << int(p) << " ortho " << ortho);
            const Vec3 eye{0.2, 0.3, 4};
            const Drawn small = regions(sc, 64, 48, eye, ortho, p), large = regions(sc, 256, 192, eye, ortho, p);
            check_areas(small, sc.facets.size());
            check_areas(large, sc.facets.size());
            REQUIRE(small.regions.size() == 3);
            REQUIRE(large.regions.size() == 3);
            for (size_t k = 0; k < 3; ++k) {
                INFO("facet " << small.regions[k].facet);
                CHECK(small.regions[k].facet == large.regions[k].facet);
                CHECK(small.regions[k].loops.size() == (k == 1 ? 2 : 1));
                CHECK(large.regions[k].loops.size() == small.regions[k].loops.size());
                CHECK(vertices(small.regions[k]) == vertices(large.regions[k]));
            }
            // The front quad: 4 corners. The back quad: an L (its 3 corners left, the 2 occlusion events,
            // the front quad's corner) with a hole where the triangle is in front of it (2 of the
            // triangle's corners, the 2 ends of the piercing line). The triangle's front part: the same 4.
            CHECK(vertices(small.regions[0]) == 4);
            CHECK(small.regions[1].loops[0].size() + small.regions[1].loops[1].size() == 6 + 4);
            CHECK(std::min(small.regions[1].loops[0].size(), small.regions[1].loops[1].size()) == 4);
            CHECK(vertices(small.regions[2]) == 4);
            // Without the edge lines, the outline keeps a vertex wherever it crosses a pixel line.
            const Drawn grid = regions(sc, 256, 192, eye, ortho, p, false);
            CHECK(vertices(grid.regions[1]) > 10 * vertices(large.regions[1]));
            check_areas(grid, sc.facets.size());
        }
}

TEST_CASE("SVG regions of a closed mesh: areas equal the per-pixel map's, outlines independent of the size", "[exact][svg]") {
    const Scene sc = gen::bumpy_sphere(600, 3);
    const Vec3 eye{0.4, 0.5, 3};
    const Drawn a = regions(sc, 60, 60, eye, false, Producer::tiles), b = regions(sc, 240, 240, eye, false, Producer::tiles);
    check_areas(a, sc.facets.size());
    check_areas(b, sc.facets.size());
    size_t va = 0, vb = 0;
    for (const SvgRegion& s : a.regions) va += vertices(s);
    for (const SvgRegion& s : b.regions) vb += vertices(s);
    CHECK(a.regions.size() == b.regions.size());
    CHECK(va == vb);
}
