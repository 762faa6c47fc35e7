// The front-to-back coverage accumulator (core/exact/coverage.hpp) against the exact rational oracle
// (tests/oracle.hpp), and the no-conflation properties: partition of unity on triangle
// fans and meshes (shifted, rotated, clipped at the border), shared edges summing to the union.
#include "core/exact/coverage.hpp"
#include "core/exact/convex_pieces.hpp"
#include "core/predicates.hpp"
#include "exact_testing.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

using namespace avis;
using namespace avis::exacttest;

namespace {

// Feeds `facets` in the given (front-to-back) order and compares the map with the oracle.
void check_against_oracle(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent, int w, int h) {
    CoverageAccumulator acc(w, h);
    for (size_t k = 0; k < facets.size(); ++k) acc.add(facets[k], transparent[k]);
    const CoverageStats st = acc.stats();
    INFO("slivers dropped " << st.slivers << " area " << st.sliver_area);
    check_map_against_oracle(acc.finish(), facets, transparent, w, h);
}

}  // namespace

TEST_CASE("single facets: exact areas against the oracle", "[exact][oracle]") {
    // An axis-aligned rectangle on pixel boundaries and one at half-pixel offsets.
    check_against_oracle({make_facet(0, {{{1, 1}, {5, 1}, {5, 3}, {1, 3}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{0.5, 0.25}, {4.5, 0.25}, {4.5, 3.75}, {0.5, 3.75}}}, 0, 0, 0)}, {false}, 6, 6);
    // A triangle sticking out of the image on every side.
    check_against_oracle({make_facet(0, {{{-3, -2}, {9.5, 1.3}, {2.2, 8.7}}}, 0, 0, 0)}, {false}, 6, 6);
    // A concave polygon with a hole.
    check_against_oracle({make_facet(0, {{{0.3, 0.2}, {5.7, 0.4}, {5.2, 5.6}, {2.9, 2.1}, {0.4, 5.1}},
                                         {{1.1, 1.0}, {2.0, 1.9}, {1.3, 2.8}}},
                                     0, 0, 0)},
                         {false}, 6, 6);
}

TEST_CASE("random screen-parallel facets, front to back, against the oracle", "[exact][oracle]") {
    std::mt19937_64 rng(20240501);
    for (int scene = 0; scene < 12; ++scene) {
        const int w = 7, h = 6;
        std::vector<ScreenFacet> facets;
        std::vector<bool> tr;
        const int n = 3 + scene % 5;
        for (int k = 0; k < n; ++k) {
            Ring2 r;
            switch ((scene + k) % 4) {
                case 0: r = random_triangle(rng, -1, 8); break;
                case 1: r = random_star(rng, -1, 8, 5, true); break;
                case 2: r = random_star(rng, -1, 8, 7, false); break;
                default: r = random_triangle(rng, 0, 7); break;
            }
            // Depth increases with k: facets are fed front to back.
            facets.push_back(make_facet(k, {r}, 0, 0, -0.9 + 0.1 * k));
            tr.push_back(scene >= 6 && (k % 3 == 1));
        }
        INFO("scene " << scene);
        check_against_oracle(facets, tr, w, h);
    }
}

TEST_CASE("tilted facets at disjoint depths, with transparency, against the oracle", "[exact][oracle]") {
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<double> slope(-0.01, 0.01);
    for (int scene = 0; scene < 8; ++scene) {
        const int w = 6, h = 6;
        std::vector<ScreenFacet> facets;
        std::vector<bool> tr;
        for (int k = 0; k < 6; ++k) {
            Ring2 r = k % 2 ? random_triangle(rng, -1, 7) : random_star(rng, -1, 7, 6, false);
            facets.push_back(make_facet(k, {r}, slope(rng), slope(rng), -0.8 + 0.25 * k));
            tr.push_back(k == 0 || (scene % 2 && k == 2));
        }
        INFO("scene " << scene);
        check_against_oracle(facets, tr, w, h);
    }
}

TEST_CASE("regression: a facet edge on a pixel corner, edges along grid lines", "[exact][oracle]") {
    check_against_oracle({make_facet(0, {{{1, 1}, {4, 4}, {1, 4}}}, 0, 0, 0),
                          make_facet(1, {{{0, 0}, {5, 0}, {5, 5}, {0, 5}}}, 0, 0, 0.5)},
                         {false, false}, 5, 5);
    check_against_oracle({make_facet(0, {{{1, 1}, {4, 4}, {1, 4}}}, 0, 0, 0),
                          make_facet(1, {{{1, 1}, {4, 1}, {4, 4}}}, 0, 0, 0.1),
                          make_facet(2, {{{0.5, 0.5}, {4.5, 0.5}, {4.5, 4.5}, {0.5, 4.5}}}, 0, 0, 0.5)},
                         {false, true, false}, 5, 5);
}

// avis check rotor_small.off --size 200x150 (pixels (114..116, 39..41), translated by (-113, -38)):
// a BSP fragment of facet 534 whose ring repeats its first vertex at the end (a split vertex
// rounding onto the input vertex, with another z). clean_ring dropped both copies, so the whole
// triangle covered nothing and the fragments behind it (facets 403, 2409, 2410) showed through.
TEST_CASE("regression: a ring repeating its first vertex at the end keeps it", "[exact][oracle]") {
    Ring2 r{{3.8807298465978306, 1.7288662561735677}, {1.1884982498284842, 3.7258051455836068},
            {3.6145959302122179, 2.5594817983358595}, {3.8807298465978306, 1.7288662561735677}};
    clean_ring(r);
    CHECK(r.size() == 3);
    Ring2 closed{{0, 0}, {1, 0}, {1, 1}, {0, 0}, {0, 0}};
    clean_ring(closed);
    CHECK(closed.size() == 3);
    const std::vector<ScreenFacet> facets{
        literal_facet(0, {{3.8807298465978306, 1.7288662561735677, -0.33254036135936782},
                          {1.1884982498284842, 3.7258051455836068, -0.34237549802936512},
                          {3.6145959302122179, 2.5594817983358595, -0.34441774176258472},
                          {3.8807298465978306, 1.7288662561735677, -0.33254036135936799}}),
        literal_facet(1, {{5.6333911620341297, 0.29942111102292301, -0.22983829348433388},
                          {4.6023647042028415, 2.7844469985310525, -0.28029257195126223},
                          {-13.48643332516852, 2.0910005717839084, -0.17977466068950435}}),
        literal_facet(2, {{4.6023647042028415, 2.7844469985310525, -0.28029257195126223},
                          {3.5407169223913115, 5.3430925927260091, -0.33224645650196516},
                          {-14.77796226209874, 4.565063223186506, -0.22876470288300171}}),
        literal_facet(3, {{4.6023647042028415, 2.7844469985310525, -0.28029257195126223},
                          {-14.77796226209874, 4.565063223186506, -0.22876470288300171},
                          {-13.48643332516852, 2.0910005717839084, -0.17977466068950435}})};
    check_against_oracle(facets, std::vector<bool>(4, false), 5, 5);
}

// avis check anchor.off --size 100x75 (a BSP fragment edge and the edge of the next fragment: two
// lines through one vertex P, nearly collinear). A free piece's vertex built on the first line came
// out on the wrong side of the second by rounding, so the second line "crossed" the piece's edge
// on the first line; the crossing of the two lines is P itself, 8 px away, and the piece took it
// as a vertex: a folded region (the areas summed right, the shadow split of its ring did not).
// The crossing is now taken on the segment being cut.
TEST_CASE("regression: nearly collinear lines through one far vertex", "[exact][oracle]") {
    const std::array<double, 3> P{47.549692170575334, 52.294324783845681, 0.5},
        A{34.934938291010397, 40.876237274909499, 0.5}, B{34.947787921034845, 40.887867957638413, 0.5};
    for (double side : {1.0, -1.0}) {
        INFO("side " << side);
        const std::vector<ScreenFacet> facets{literal_facet(0, {A, P, {41 - 9 * side, 46 + 9 * side, 0.25}}),
                                              literal_facet(1, {B, P, {41 + 9 * side, 46 - 9 * side, 0.75}})};
        CoverageAccumulator acc(56, 58);
        for (const ScreenFacet& f : facets) acc.add(f, false);
        const VisibleMap m = acc.finish();
        // Every region lies in its pixel.
        Ring2 ring;
        size_t outside = 0;
        for (size_t p = 0; p < m.pixel_count(); ++p) {
            const double x0 = double(p % m.width), y0 = double(p / m.width);
            for (uint32_t k = m.begin(p); k < m.end(p); ++k) {
                m.ring(p, m.regions[k], ring);
                for (const Vec2& q : ring) outside += !(q.x >= x0 && q.x <= x0 + 1 && q.y >= y0 && q.y <= y0 + 1);
            }
        }
        CHECK(outside == 0);
        check_map_against_oracle(m, facets, {false, false}, 56, 58);
    }
}

// The cyclic slabs of test_exact_degenerate pierced by a fourth facet, at 100x100: the BSP
// fragments of the piercing facet, front to back, in pixel (53, 58). Fragments 2 and 6 meet on a
// BSP splitting line, each with its own rounded endpoints; the two edge lines were parallel in
// doubles, the crossing's parameter 0 / 0, and the NaN vertex made the piece of fragment 6 cover
// nothing (0.12 px^2 of background where the facet is).
TEST_CASE("regression: two edge lines parallel in doubles", "[exact][oracle]") {
    const std::vector<ScreenFacet> facets{
        literal_facet(0, {{56.360838170858365, 68.702455838532046, 0.2640912714671183},
                          {45.866805873378411, 25.519646572149689, 0.11718813995799153},
                          {37.08947366197215, 45.75852945428047, 0.34308713334504293}}),
        literal_facet(1, {{22.007564352860587, 80.534585412304011, 0.73124472488016456},
                          {60.118254278722496, 84.164175273042815, 0.31669032748113762},
                          {56.360838170858365, 68.702455838532046, 0.2640912714671183},
                          {37.08947366197215, 45.75852945428047, 0.34308713334504293}}),
        literal_facet(2, {{21.611705924580349, 65.254498861759629, 0.92569221099546906},
                          {88.439355617358132, 84.42770272058155, -0.24347631077238899},
                          {89.607977619160039, 70.724975095434672, -0.3794137988328416},
                          {20.979349804980778, 54.787462363072201, 0.85213471992865986}}),
        literal_facet(3, {{60.118254278722496, 84.164175273042815, 0.31669032748113762},
                          {81.306918184653981, 86.18214345533444, 0.086207651510130906},
                          {64.10353103781425, 46.130040096129591, 0.035615356430823447},
                          {52.210300182880999, 51.623044873621836, 0.20598900814285873}})};
    CoverageAccumulator acc(100, 100);
    for (const ScreenFacet& f : facets) acc.add(f, false);
    const VisibleMap m = acc.finish();
    // Fragments 0, 1 and 3 (of one facet) cover pixel (53, 58) together; fragment 2 does not reach it.
    const size_t pixel = 58 * 100 + 53;
    CHECK(m.covered(pixel) == Approx(1).margin(1e-12));
    for (const Vec2& q : m.points) CHECK((std::isfinite(q.x) && std::isfinite(q.y)));
}

namespace {

// Every pixel wholly inside the convex polygon `hull` has covered fraction 1 within 1e-12.
void check_unity(const std::vector<ScreenFacet>& tris, const Ring2& hull, int w, int h) {
    CoverageAccumulator acc(w, h);
    for (const ScreenFacet& t : tris) acc.add(t, false);
    const CoverageStats st = acc.stats();
    const VisibleMap m = acc.finish();
    size_t inside = 0;
    double worst = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            bool in = true;
            for (const Vec2 c : {Vec2(i, j), Vec2(i + 1, j), Vec2(i + 1, j + 1), Vec2(i, j + 1)})
                for (size_t k = 0; k < hull.size() && in; ++k)
                    if (exact::orient2d(hull[k], hull[(k + 1) % hull.size()], c) < 0) in = false;
            const double a = m.covered(size_t(j) * w + i);
            CHECK(a <= 1 + 1e-12);
            if (!in) continue;
            ++inside;
            worst = std::max(worst, std::fabs(a - 1));
        }
    INFO("pixels inside " << inside << " slivers " << st.slivers);
    CHECK(inside > 0);
    CHECK(worst <= 1e-12);
    // Free pieces dropped as slivers are real but tiny (edges passing within rounding of a corner).
    CHECK(st.sliver_area <= 1e-12);
}

// A fan of k triangles around `c` (a regular k-gon of radius r, rotated by `rot`).
std::vector<ScreenFacet> fan(const Vec2& c, double r, int k, double rot, Ring2& hull) {
    hull.clear();
    for (int q = 0; q < k; ++q) hull.push_back(c + r * Vec2(std::cos(rot + 2 * M_PI * q / k), std::sin(rot + 2 * M_PI * q / k)));
    std::vector<ScreenFacet> tris;
    for (int q = 0; q < k; ++q) tris.push_back(make_facet(q, {{c, hull[q], hull[(q + 1) % k]}}, 0, 0, 0));
    return tris;
}

}  // namespace

TEST_CASE("partition of unity on triangle fans: shifted, rotated, clipped", "[exact][unity]") {
    Ring2 hull;
    for (const Vec2 shift : {Vec2(0), Vec2(1.0 / 16, 0), Vec2(-1.0 / 16, 1.0 / 16), Vec2(0, -1.0 / 16)})
        for (double rot : {0.0, 0.1, 0.7853981633974483, 1.3})
            for (int k : {3, 7, 16}) {
                INFO("shift " << shift.x << "," << shift.y << " rot " << rot << " k " << k);
                // Inside the image, the centre on a pixel corner (plus the shift).
                check_unity(fan(Vec2(12, 12) + shift, 9.5, k, rot, hull), hull, 24, 24);
                // Clipped: much larger than the image, centre near the border.
                check_unity(fan(Vec2(2, 21) + shift, 40, k, rot, hull), hull, 24, 24);
            }
}

TEST_CASE("partition of unity on a jittered triangulated grid", "[exact][unity]") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> jit(-0.3, 0.3);
    const int n = 9;
    const double step = 3.37;
    std::vector<Vec2> g((n + 1) * (n + 1));
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) {
            const bool border = x == 0 || y == 0 || x == n || y == n;
            g[y * (n + 1) + x] = Vec2(-2 + x * step + (border ? 0 : jit(rng)), -2 + y * step + (border ? 0 : jit(rng)));
        }
    std::vector<ScreenFacet> tris;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const Vec2 a = g[y * (n + 1) + x], b = g[y * (n + 1) + x + 1], c = g[(y + 1) * (n + 1) + x + 1],
                       d = g[(y + 1) * (n + 1) + x];
            const int id = int(tris.size());
            if ((x + y) % 2) {
                tris.push_back(make_facet(id, {{a, b, c}}, 0, 0, 0));
                tris.push_back(make_facet(id + 1, {{a, c, d}}, 0, 0, 0));
            } else {
                tris.push_back(make_facet(id, {{a, b, d}}, 0, 0, 0));
                tris.push_back(make_facet(id + 1, {{b, c, d}}, 0, 0, 0));
            }
        }
    // Shuffled order: the triangles do not overlap, so any order is front to back.
    std::shuffle(tris.begin(), tris.end(), rng);
    const double e = -2 + n * step;
    check_unity(tris, {{-2, -2}, {e, -2}, {e, e}, {-2, e}}, 28, 28);
}

TEST_CASE("two facets sharing an edge sum to the coverage of their union", "[exact][unity]") {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1, 9);
    for (int t = 0; t < 50; ++t) {
        Ring2 q = random_star(rng, 1, 7, 4, true);  // a convex quad
        CoverageAccumulator pair(8, 8), whole(8, 8);
        pair.add(make_facet(0, {{q[0], q[1], q[2]}}, 0, 0, 0), false);
        pair.add(make_facet(1, {{q[0], q[2], q[3]}}, 0, 0, 0), false);
        whole.add(make_facet(0, {q}, 0, 0, 0), false);
        const VisibleMap a = pair.finish(), b = whole.finish();
        double worst = 0;
        for (size_t p = 0; p < a.pixel_count(); ++p) worst = std::max(worst, std::fabs(a.covered(p) - b.covered(p)));
        CHECK(worst <= 1e-12);
    }
}

TEST_CASE("closed pixels cull what lies behind them", "[exact]") {
    CoverageAccumulator acc(16, 16);
    acc.add(make_facet(0, {{{-1, -1}, {17, -1}, {17, 17}, {-1, 17}}}, 0, 0, 0), false);
    CHECK(acc.all_closed());
    CHECK(acc.occluded(2, 2, 5, 5));
    acc.add(make_facet(1, {{{2, 2}, {5, 2}, {5, 5}}}, 0, 0, 0.5), false);
    CHECK(acc.stats().culled == 1);
    const VisibleMap m = acc.finish();
    CHECK(m.regions.size() == 256);
    for (size_t p = 0; p < m.pixel_count(); ++p) {
        REQUIRE(m.end(p) - m.begin(p) == 1);
        CHECK(m.regions[m.begin(p)].facet == 0);
        CHECK(m.covered(p) == 1.0);
    }
}

TEST_CASE("degenerate facets cover nothing", "[exact]") {
    CoverageAccumulator acc(8, 8);
    acc.add(make_facet(0, {{{1, 1}, {3, 3}, {5, 5}}}, 0, 0, 0), false);            // collinear
    acc.add(make_facet(1, {{{2, 2}, {2, 2}, {2, 2}}}, 0, 0, 0), false);            // one point
    acc.add(make_facet(2, {{{1, 1}, {6, 1}, {6, 1}, {1, 1}}}, 0, 0, 0), false);    // repeated vertices
    acc.add(make_facet(3, {}, 0, 0, 0), false);                                    // no ring
    const VisibleMap m = acc.finish();
    CHECK(m.regions.empty());
}

// Regions are convex up to rounding (a producer may leave a reflex turn of a few ulps), so the
// centre test (ids with --aa exact) must not assume convexity: a concave L and the square that
// completes it to the pixel, every query point (on edges and vertices too) in exactly one.
TEST_CASE("VisibleMap::contains is exact on concave rings, one region per point", "[exact]") {
    VisibleMap m(1, 1);
    m.points = {{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1},  // the L, counter-clockwise
                {0.5, 0.5}, {1, 0.5}, {1, 1}, {0.5, 1}};
    m.regions.resize(2);
    m.regions[0].facet = 0, m.regions[0].first = 0, m.regions[0].count = 6;
    m.regions[1].facet = 1, m.regions[1].first = 6, m.regions[1].count = 4;
    m.pixel_first = {0, 2};
    for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b) {
            const Vec2 q(a / 8.0, b / 8.0);  // q + eps (1, delta) is inside the pixel
            const bool in_l = q.y < 0.5 || q.x < 0.5;
            INFO("q " << q.x << "," << q.y);
            CHECK(m.contains(0, m.regions[0], q) == in_l);
            CHECK(m.contains(0, m.regions[1], q) == !in_l);
        }
    CHECK(m.at_center(0) == &m.regions[1]);  // (0.5, 0.5) + eps (1, delta) is in the square
}

TEST_CASE("VisibleMapBuilder splits convex regions at the pixel grid exactly", "[exact][builder]") {
    std::mt19937_64 rng(31);
    for (int t = 0; t < 20; ++t) {
        const Ring2 r = t % 2 ? random_triangle(rng, -1, 8) : random_star(rng, -1, 8, 6, true);
        VisibleMapBuilder b(7, 7);
        b.add_convex_region(r.data(), r.size(), 0, 100, {});
        const VisibleMap m = b.finish();
        const auto want = oracle::by_key(oracle::visible_pieces({make_facet(0, {r}, 0, 0, 0)}, {false}, 7, 7));
        const auto got = map_by_key(m);
        double worst = 0;
        for (const auto& [k, a] : want) worst = std::max(worst, std::fabs(a - (got.count(k) ? got.at(k) : 0.0)));
        for (const auto& [k, a] : got) worst = std::max(worst, std::fabs(a - (want.count(k) ? want.at(k) : 0.0)));
        CHECK(worst <= 1e-9);
        for (size_t p = 0; p < m.pixel_count(); ++p)
            for (uint32_t k = m.begin(p); k < m.end(p); ++k) CHECK(m.area(p, m.regions[k]) > 0);
    }
    // Whole pixels are stored as such; layers are kept.
    VisibleMapBuilder b(4, 4);
    const Ring2 sq{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}};
    b.add_convex_region(sq.data(), sq.size(), 2, 7, {{5, 9}});
    const VisibleMap m = b.finish();
    const VisibleRegion& mid = m.regions[m.begin(1 * 4 + 1)];
    CHECK(mid.count == 0);
    REQUIRE(mid.layer_count == 1);
    CHECK(m.layers[mid.layer_first].id == 9);
    CHECK(m.covered(0) == 0.25);
    // The centre (0.5, 0.5) is the region's top-left corner: it belongs to it (the fill's top-left rule).
    CHECK(m.at_center(0) != nullptr);
    CHECK(m.at_center(5)->id == 7);
    // A centre on a region's right or bottom edge does not.
    VisibleMapBuilder c(1, 1);
    const Ring2 left{{0, 0}, {0.5, 0}, {0.5, 1}, {0, 1}}, top{{0.5, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}};
    c.add_piece(0, 0, left.data(), 4, 0, 1);
    c.add_piece(0, 0, top.data(), 4, 1, 2);
    const VisibleMap mc = c.finish();
    CHECK(mc.at_center(0) == nullptr);
}
