// Exact coverage by tiles (bsp/tiles.hpp): against the rational oracle on scenes that need every
// path (sorted windows, reordered ones, subdivided ones, local BSPs), against the BSP producer on
// the shared degenerate scenes and on closed meshes, bit-identical for any thread count, with
// transparency and back-face culling.
#include "bsp/bsp.hpp"
#include "bsp/tiles.hpp"
#include "core/backface.hpp"
#include "core/generators.hpp"
#include "degenerate_scenes.hpp"
#include "scanline/scanline.hpp"
#include "exact_testing.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using namespace avis;
using avis::exacttest::check_map_against_oracle;
using avis::exacttest::check_same_map;

namespace {

// The map of `ctx` against the oracle on the projected facets.
void check_oracle(const VisibleMap& m, const RenderContext& ctx) {
    std::vector<ScreenFacet> proj;
    std::vector<bool> tr;
    for (size_t f = 0; f < ctx.scene().facets.size(); ++f) {
        ScreenFacet sf;
        if (!ctx.project(int(f), sf)) continue;
        proj.push_back(sf);
        tr.push_back(ctx.material(int(f)).transparent());
    }
    check_map_against_oracle(m, proj, tr, ctx.camera().width, ctx.camera().height);
}

// Per (pixel, facet id) visible area and per (pixel, transparent layer id) area of two maps
// within 1e-9 px^2.
void check_same_areas(const VisibleMap& a, const VisibleMap& b) {
    REQUIRE(a.pixel_count() == b.pixel_count());
    auto areas = [](const VisibleMap& m, size_t p) {
        std::map<int, double> out;
        for (uint32_t k = m.begin(p); k < m.end(p); ++k) {
            const VisibleRegion& r = m.regions[k];
            out[r.id] += m.area(p, r);
            for (uint32_t l = 0; l < r.layer_count; ++l) out[-2 - m.layers[r.layer_first + l].id] += m.area(p, r);
        }
        return out;
    };
    size_t bad = 0;
    for (size_t p = 0; p < a.pixel_count(); ++p) {
        std::map<int, std::pair<double, double>> all;
        for (const auto& [k, v] : areas(a, p)) all[k].first = v;
        for (const auto& [k, v] : areas(b, p)) all[k].second = v;
        for (const auto& [k, v] : all)
            if (!(std::fabs(v.first - v.second) <= 1e-9) && ++bad <= 3) {
                INFO("pixel " << p % size_t(a.width) << "," << p / size_t(a.width) << " key " << k << ": " << v.first
                              << " vs " << v.second);
                CHECK(std::fabs(v.first - v.second) <= 1e-9);
            }
    }
    CHECK(bad == 0);
}

VisibleMap tiles(const RenderContext& ctx, int tile, Stats& st, int threads = 1, const ClosedObjects* closed = nullptr) {
    TilesOptions o;
    o.tile = tile;
    o.threads = threads;
    return tiles_exact_map(ctx, st, o, closed);
}

size_t stat(const Stats& st, const char* key) { return st[key].get<size_t>(); }

}  // namespace

TEST_CASE("tiles: random piercing and cyclic triangles against the exact oracle", "[exact][tiles][oracle]") {
    // Tile sides 1, 3 and 16 put window boundaries everywhere, through facets and their crossings.
    size_t sorted = 0, reordered = 0, subdivided = 0, local = 0;
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u})
        for (bool ortho : {false, true}) {
            const Scene sc = test::random_triangles(7, seed, 0.9);
            const Camera cam = test::camera(sc, 12, 10, {0.4, 0.5, 4}, {0, 0, 0}, ortho);
            RenderContext ctx(sc, cam, ShadingMode::flat);
            for (int tile : {1, 3, 16}) {
                INFO("seed " << seed << " ortho " << ortho << " tile " << tile);
                Stats st;
                const VisibleMap m = tiles(ctx, tile, st);
                check_oracle(m, ctx);
                sorted += stat(st, "windows_sorted"), reordered += stat(st, "windows_reordered");
                subdivided += stat(st, "windows_subdivided"), local += stat(st, "windows_local_bsp");
            }
        }
    // Every way of ordering a window was taken.
    CHECK(sorted > 0);
    CHECK(reordered > 0);
    CHECK(subdivided > 0);
    CHECK(local > 0);
}

TEST_CASE("tiles: the shared degenerate scenes, as the BSP producer and the oracle see them", "[exact][tiles]") {
    struct Case {
        const char* name;
        Scene scene;
        Camera cam;
    };
    std::vector<Case> cases;
    {
        Scene s = degenerate::coplanar_and_t_junction();
        Camera c = degenerate::grid_camera(s);
        cases.push_back({"coplanar + T-junction", std::move(s), c});
    }
    {
        Scene s = degenerate::cyclic_slabs();
        Camera c = degenerate::grid_camera(s);
        cases.push_back({"cyclic slabs", std::move(s), c});
    }
    {
        Scene s = degenerate::eye_plane_scene();
        Camera c = degenerate::eye_plane_camera(s, 40, 30);
        cases.push_back({"eye plane", std::move(s), c});
    }
    for (const Case& k : cases) {
        INFO(k.name);
        RenderContext ctx(k.scene, k.cam, ShadingMode::flat);
        auto tree = build_bsp(k.scene);
        REQUIRE(tree.ok());
        Stats sb, st;
        const VisibleMap ref = bsp_exact_map(*tree, ctx, sb);
        const VisibleMap m = tiles(ctx, 16, st);
        check_same_areas(ref, m);
        // Coplanar facets: the oracle decides on rounded projected depth planes, not the tie rule.
        if (std::string(k.name) != "coplanar + T-junction") check_oracle(m, ctx);
        if (std::string(k.name) == "cyclic slabs") CHECK(stat(st, "windows_local_bsp") > 0);  // no order exists
    }
}

TEST_CASE("tiles: the same map bit for bit for 1, 2 and every thread", "[exact][tiles]") {
    const Scene sc = test::random_triangles(60, 11, 0.6);
    const Camera cam = test::camera(sc, 70, 50);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    Stats s1, s2, s0;
    const VisibleMap m1 = tiles(ctx, 8, s1, 1);
    check_same_map(m1, tiles(ctx, 8, s2, 2));
    check_same_map(m1, tiles(ctx, 8, s0, 0));
    CHECK(m1.regions.size() > 1000);
}

TEST_CASE("tiles: transparent facets give the BSP producer's layers", "[exact][tiles]") {
    Scene sc = test::random_triangles(20, 5, 0.8);
    Material glass;
    glass.kt = 0.5;
    sc.materials.push_back(glass);
    for (size_t f = 0; f < sc.facets.size(); f += 3) sc.facets[f].material = int(sc.materials.size()) - 1;
    const Camera cam = test::camera(sc, 24, 18);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    auto tree = build_bsp(sc);
    REQUIRE(tree.ok());
    Stats sb, st;
    const VisibleMap ref = bsp_exact_map(*tree, ctx, sb);
    const VisibleMap m = tiles(ctx, 5, st);
    CHECK(!m.layers.empty());
    check_same_areas(ref, m);
}

TEST_CASE("tiles: a closed bumpy sphere needs no local BSP, with or without back-face culling", "[exact][tiles]") {
    // Front and back faces near the silhouette straddle each other's planes: each such pair is
    // ordered by a separating plane through an edge of one parallel to an edge of the other.
    const Scene sc = gen::bumpy_sphere(3000, 7);
    const ClosedObjects closed = find_closed_objects(sc);
    auto tree = build_bsp(sc);
    REQUIRE(tree.ok());
    for (bool ortho : {false, true}) {
        INFO("ortho " << ortho);
        const Camera cam = test::camera(sc, 64, 48, {0.4, 0.5, 4}, {0, 0, 0}, ortho);
        RenderContext ctx(sc, cam, ShadingMode::flat);
        Stats sb, st, sc2;
        const VisibleMap ref = bsp_exact_map(*tree, ctx, sb);
        const VisibleMap m = tiles(ctx, 16, st);
        check_same_areas(ref, m);
        CHECK(stat(st, "windows_local_bsp") == 0);
        CHECK(stat(st, "pairs_tested_exactly") > 0);
        const VisibleMap culled = tiles(ctx, 16, sc2, 1, &closed);
        CHECK(stat(sc2, "back_faces_culled") > 0);
        for (size_t p = 0; p < m.pixel_count(); ++p) REQUIRE(std::fabs(m.covered(p) - culled.covered(p)) <= 1e-9);
    }
}

TEST_CASE("tiles: dense windows are cut before ordering, the eye inside a closed mesh", "[exact][tiles]") {
    // Many facets per tile (cut by count), and the eye inside a sphere: every facet seen from its
    // back, near-plane clipping of the facets around the eye. Compared with the scanline sweep, and
    // from outside with the BSP producer (test_exact_degenerate has a band of this sphere).
    const Scene sc = test::sphere(40);
    for (Vec3 eye : {Vec3{0.1, 0.2, 0.3}, Vec3{0.4, 0.5, 4}}) {
        const Camera cam = test::camera(sc, 32, 24, eye, {0, 0, 0});
        RenderContext ctx(sc, cam, ShadingMode::flat);
        Stats ss, st;
        const VisibleMap ref = scanline_exact_map(ctx, ss);
        const VisibleMap m = tiles(ctx, 32, st);
        INFO("eye z " << eye.z);
        check_same_areas(ref, m);
        if (eye.z > 1) check_same_areas(ref, bsp_exact_map(build_bsp(sc).value(), ctx, ss));
        if (eye.z > 1) CHECK(stat(st, "windows_split_dense") > 0);
    }
}
