// The whole exact pipeline on scenes that need splitting: the BSP's front-to-back fragments
// (bsp/bsp.hpp, each the hull of its projection) through the coverage accumulator
// (core/exact/coverage.hpp), against the exact oracle (tests/oracle.hpp), which handles facets
// piercing each other by adding the projected lines where their planes meet. Random triangles in
// a cube pierce and overlap cyclically.
#include "bsp/bsp.hpp"
#include "bsp/internal/fragment_hull.hpp"
#include "core/exact/coverage.hpp"
#include "exact_testing.hpp"
#include "oracle.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <map>

using namespace avis;
using avis::exacttest::check_same_map;

namespace {

VisibleMap bsp_exact(const BspTree& tree, const RenderContext& ctx) {
    const Camera& cam = ctx.camera();
    CoverageAccumulator acc(cam.width, cam.height);
    for (uint32_t k : bsp_order(tree, BspView::of(cam), BspOrder::front_to_back)) {
        const BspFragment& fr = tree.fragments[k];
        ScreenFacet sf;
        const std::vector<Ring3> piece{fragment_ring(tree, fr)};
        if (project_facet(cam, ctx.clip_rings(fr.facet, piece), fr.facet, ctx.scene().facets[fr.facet].id, sf))
            bsp::add_fragment(acc, sf, ctx.material(fr.facet).transparent());
    }
    return acc.finish();
}

}  // namespace

TEST_CASE("BSP front to back + coverage accumulator agree with the exact oracle", "[exact][bsp][oracle]") {
    size_t splits = 0;
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
        for (bool ortho : {false, true}) {
            const Scene sc = test::random_triangles(7, seed, 0.9);
            const Camera cam = test::camera(sc, 12, 10, {0.4, 0.5, 4}, {0, 0, 0}, ortho);
            RenderContext ctx(sc, cam, ShadingMode::flat);
            auto tree = build_bsp(sc);
            REQUIRE(tree.ok());
            const VisibleMap m = bsp_exact(*tree, ctx);
            std::vector<ScreenFacet> proj;
            std::vector<bool> tr;
            for (size_t f = 0; f < sc.facets.size(); ++f) {
                ScreenFacet sf;
                if (!ctx.project(int(f), sf)) continue;
                proj.push_back(sf);
                tr.push_back(false);
            }
            std::map<std::pair<size_t, int>, std::pair<double, double>> all;
            for (const oracle::Piece& p : oracle::visible_pieces(proj, tr, cam.width, cam.height))
                all[{p.pixel, p.facet}].first += p.area;
            for (size_t p = 0; p < m.pixel_count(); ++p)
                for (uint32_t k = m.begin(p); k < m.end(p); ++k) all[{p, m.regions[k].facet}].second += m.area(p, m.regions[k]);
            double covered = 0;
            for (size_t p = 0; p < m.pixel_count(); ++p) covered += m.covered(p);
            CHECK(covered > 2);  // the scene is in view
            splits += tree->stats.splits;
            size_t bad = 0;
            double worst = 0;
            for (const auto& [key, a] : all) {
                const double d = std::fabs(a.first - a.second);
                worst = std::max(worst, d);
                if (d > 1e-9 && ++bad <= 3) {
                    INFO("seed " << seed << " ortho " << ortho << " pixel " << key.first % cam.width << ","
                                 << key.first / cam.width << " facet " << key.second << " oracle " << a.first
                                 << " got " << a.second);
                    CHECK(d <= 1e-9);
                }
            }
            INFO("seed " << seed << " ortho " << ortho << " worst " << worst);
            CHECK(bad == 0);
        }
    }
    CHECK(splits > 0);  // some scenes needed splitting (cyclic overlaps, piercing)
}

namespace {

// A 1 x 1 quad at z (two triangles, ids id, id + 1).
void add_quad(Scene& sc, int id, double x0, double y0, double s, double z, int material = 0) {
    sc.facets.push_back(test::triangle(id, {x0, y0, z}, {x0 + s, y0, z}, {x0 + s, y0 + s, z}, material));
    sc.facets.push_back(test::triangle(id + 1, {x0, y0, z}, {x0 + s, y0 + s, z}, {x0, y0 + s, z}, material));
}

}  // namespace

TEST_CASE("bsp_exact_map's subtree culling skips hidden fragments only", "[exact][bsp]") {
    // A grid of small quads behind a large quad (opaque, or transparent: then nothing may be culled
    // behind it), plus random triangles; eyes outside and inside the scene (boxes crossing the eye
    // plane are never culled), perspective and parallel.
    for (int glass : {0, 1}) {
        Scene sc = test::random_triangles(12, 3u + unsigned(glass), 0.5);
        Material m;
        m.kt = 0.5;
        sc.materials.push_back(m);
        int id = int(sc.facets.size());
        add_quad(sc, id, -1.2, -1.2, 2.4, 1.2, glass);
        id += 2;
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j, id += 2) add_quad(sc, id, -0.9 + 0.3 * i, -0.9 + 0.3 * j, 0.25, -1.5 - 0.1 * ((i + j) % 3));
        auto tree = build_bsp(sc);
        REQUIRE(tree.ok());
        for (bool ortho : {false, true})
            for (Vec3 eye : {Vec3{0.2, 0.3, 4}, Vec3{0.1, -0.2, 0.3}}) {
                const Camera cam = test::camera(sc, 24, 20, eye, {0, 0, -1}, ortho);
                RenderContext ctx(sc, cam, ShadingMode::flat);
                Stats st;
                const VisibleMap culled = bsp_exact_map(*tree, ctx, st);
                INFO("glass " << glass << " ortho " << ortho << " eye z " << eye.z);
                check_same_map(culled, bsp_exact(*tree, ctx));
                if (!glass && eye.z > 1) {
                    // The opaque quad fills the view: the grid behind it is never projected.
                    CHECK(st["subtrees_culled"].get<size_t>() > 0);
                    CHECK(st["fragments_visited"].get<size_t>() < tree->fragments.size());
                }
            }
    }
}
