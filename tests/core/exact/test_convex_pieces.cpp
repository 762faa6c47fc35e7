// core/exact/convex_pieces: the pieces of a polygon with holes are strictly convex, positively
// oriented, made of input vertices, and partition the region (even-odd): their areas sum to its
// area exactly, and every test point strictly inside the region lies in exactly one piece, every
// point outside in none. Rings with reflex vertices, holes (one of them concave), clockwise
// input; a convex ring is kept whole; clean_ring and is_convex on their own.
#include "core/exact/convex_pieces.hpp"
#include "core/predicates.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace avis;

namespace {

// Coordinates on a 1/8 grid below 16: every shoelace sum below is exact in doubles.
Ring2 ring(std::initializer_list<std::pair<double, double>> pts) {
    Ring2 r;
    for (auto [x, y] : pts) r.push_back({x, y});
    return r;
}

// Even-odd containment of p, or -1 when p is on an edge line of a ring within the edge's box.
int inside(const std::vector<Ring2>& rings, const Vec2& p) {
    bool in = false;
    for (const Ring2& r : rings)
        for (size_t k = 0; k < r.size(); ++k) {
            const Vec2 a = r[k], b = r[(k + 1) % r.size()];
            const int o = exact::orient2d(a, b, p);
            if (o == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
                p.y <= std::max(a.y, b.y))
                return -1;
            if ((a.y > p.y) != (b.y > p.y) && (o > 0) == (b.y > a.y)) in = !in;
        }
    return in;
}

// The region's area by the even-odd rule, for rings that do not cross (holes inside the outer).
double region_area(const std::vector<Ring2>& rings) {
    double a = std::fabs(signed_area(rings[0]));
    for (size_t k = 1; k < rings.size(); ++k) a -= std::fabs(signed_area(rings[k]));
    return a;
}

void check_partition(const std::vector<Ring2>& rings, size_t min_pieces = 1) {
    std::vector<Ring2> pieces;
    convex_pieces(rings, pieces);
    REQUIRE(pieces.size() >= min_pieces);
    std::set<std::pair<double, double>> input;
    for (const Ring2& r : rings)
        for (const Vec2& p : r) input.insert({p.x, p.y});
    double total = 0;
    for (const Ring2& piece : pieces) {
        REQUIRE(piece.size() >= 3);
        for (size_t k = 0; k < piece.size(); ++k) {
            // Strictly convex and positively oriented: every turn is a strict left turn.
            CHECK(exact::orient2d(piece[k], piece[(k + 1) % piece.size()], piece[(k + 2) % piece.size()]) > 0);
            CHECK(input.count({piece[k].x, piece[k].y}) == 1);  // no constructed vertex
        }
        CHECK(is_convex(piece));
        CHECK(signed_area(piece) > 0);
        total += signed_area(piece);
    }
    CHECK(total == region_area(rings));
    // A 1/8-grid of test points shifted by 1/32: none lies on an input edge of these rings
    // except where `inside` says so; those are skipped.
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (const Vec2& p : rings[0]) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    size_t tested = 0;
    for (double y = y0 - 0.5 + 1.0 / 32; y < y1 + 0.5; y += 0.125)
        for (double x = x0 - 0.5 + 3.0 / 32; x < x1 + 0.5; x += 0.125) {
            const Vec2 p(x, y);
            const int in = inside(rings, p);
            if (in < 0) continue;
            int holders = 0;
            bool on_piece_edge = false;
            for (const Ring2& piece : pieces) {
                bool all = true;
                for (size_t k = 0; k < piece.size(); ++k) {
                    const int o = exact::orient2d(piece[k], piece[(k + 1) % piece.size()], p);
                    on_piece_edge = on_piece_edge || o == 0;
                    all = all && o > 0;
                }
                holders += all;
            }
            if (on_piece_edge) continue;  // on a diagonal between two pieces
            INFO("point " << x << ", " << y << " inside " << in);
            CHECK(holders == in);
            ++tested;
        }
    CHECK(tested > 100);
}

}  // namespace

TEST_CASE("convex_pieces: a convex ring is kept whole, counter-clockwise", "[exact][convex]") {
    const Ring2 square = ring({{1, 1}, {5, 1}, {5, 4}, {1, 4}});
    std::vector<Ring2> out;
    convex_pieces({square}, out);
    REQUIRE(out.size() == 1);
    CHECK(out[0].size() == 4);
    CHECK(signed_area(out[0]) == 12);
    // Clockwise input: one piece, positively oriented.
    Ring2 cw = square;
    std::reverse(cw.begin(), cw.end());
    out.clear();
    convex_pieces({cw}, out);
    REQUIRE(out.size() == 1);
    CHECK(signed_area(out[0]) == 12);
    check_partition({cw});
}

TEST_CASE("convex_pieces: reflex vertices", "[exact][convex]") {
    // The minimum counts below hold for any convex partition (at least ceil(r / 2) + 1 pieces for r
    // reflex vertices; a square around a square hole needs 4).
    // A comb: three teeth, four reflex vertices at the bottoms of the gaps.
    check_partition({ring({{0, 0}, {9, 0}, {9, 6}, {8, 6}, {8, 2}, {5.5, 2}, {5.5, 6}, {4.5, 6}, {4.5, 2.5}, {2, 2.5},
                           {2, 6}, {0, 6}})},
                    3);
    // A star of 7 points (clockwise).
    Ring2 star;
    for (int k = 0; k < 14; ++k) {
        const double t = -2 * M_PI * k / 14, r = k % 2 ? 2.5 : 7;
        star.push_back({std::round((8 + r * std::cos(t)) * 8) / 8, std::round((8 + r * std::sin(t)) * 8) / 8});
    }
    check_partition({star}, 5);
}

TEST_CASE("convex_pieces: rings with holes, a concave hole, reflex outer vertices", "[exact][convex]") {
    const Ring2 outer = ring({{0, 0}, {12, 0}, {12, 10}, {7, 10}, {6, 6}, {5, 10}, {0, 10}});  // reflex at (6, 6)
    const Ring2 square_hole = ring({{1, 1}, {1, 3}, {3, 3}, {3, 1}});                       // clockwise
    const Ring2 l_hole = ring({{6, 1}, {10, 1}, {10, 2}, {7.5, 2}, {7.5, 4.5}, {6, 4.5}});   // concave (an L)
    check_partition({outer, square_hole}, 2);
    check_partition({outer, square_hole, l_hole}, 3);
    // A hole touching nothing, in a convex outer ring: the pieces go around it.
    check_partition({ring({{0, 0}, {8, 0}, {8, 8}, {0, 8}}), ring({{3, 3}, {5, 3}, {5, 5}, {3, 5}})}, 4);
}

TEST_CASE("convex_pieces: zero-area input gives no piece", "[exact][convex]") {
    std::vector<Ring2> out;
    convex_pieces({ring({{0, 0}, {2, 2}, {4, 4}})}, out);  // collinear
    convex_pieces({ring({{1, 1}, {1, 1}, {1, 1}})}, out);  // one point
    CHECK(out.empty());
}

TEST_CASE("clean_ring and is_convex", "[exact][convex]") {
    Ring2 r = ring({{0, 0}, {0, 0}, {2, 0}, {4, 0}, {4, 4}, {4, 4}, {0, 4}, {0, 2}});
    clean_ring(r);
    CHECK(r.size() == 4);  // repeated and collinear vertices removed
    CHECK(is_convex(r));
    CHECK_FALSE(is_convex(ring({{0, 0}, {4, 0}, {2, 1}, {4, 4}, {0, 4}})));  // a reflex turn
    // A pentagram's vertices in star order turn one way but wind twice.
    Ring2 star;
    for (int k = 0; k < 5; ++k) {
        const double t = 2 * M_PI * (2 * k) / 5;
        star.push_back({std::round(8 * std::cos(t) * 8) / 8, std::round(8 * std::sin(t) * 8) / 8});
    }
    CHECK_FALSE(is_convex(star));
}
