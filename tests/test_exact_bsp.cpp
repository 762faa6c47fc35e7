// The whole exact pipeline on scenes that need splitting: the BSP's front-to-back fragments
// (bsp/bsp.hpp) through the coverage accumulator (core/coverage.hpp), against the exact oracle
// (tests/oracle.hpp), which handles facets piercing each other by adding the projected lines where
// their planes meet. Random triangles in a cube pierce and overlap cyclically.
#include "bsp/bsp.hpp"
#include "core/coverage.hpp"
#include "oracle.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <map>

using namespace avis;

namespace {

VisibleMap bsp_exact(const BspTree& tree, const Shader& shader) {
    const Camera& cam = shader.camera();
    CoverageAccumulator acc(cam.width, cam.height);
    for (uint32_t k : bsp_order(tree, BspView::of(cam), BspOrder::front_to_back)) {
        const BspFragment& fr = tree.fragments[k];
        ScreenFacet sf;
        const std::vector<Ring3> piece{fragment_ring(tree, fr)};
        if (project_facet(cam, shader.clip_rings(fr.facet, piece), fr.facet, shader.scene().facets[fr.facet].id, sf))
            acc.add(sf, shader.material(fr.facet).transparent());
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
            Shader shader(sc, cam, ShadingMode::flat);
            auto tree = build_bsp(sc);
            REQUIRE(tree.ok());
            const VisibleMap m = bsp_exact(*tree, shader);
            std::vector<ScreenFacet> proj;
            std::vector<bool> tr;
            for (size_t f = 0; f < sc.facets.size(); ++f) {
                ScreenFacet sf;
                if (!shader.project(int(f), sf)) continue;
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
