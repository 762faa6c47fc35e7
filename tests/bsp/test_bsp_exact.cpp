// The BSP's exact construction: fragments tile each facet exactly (rational areas), lie on the
// side of every ancestor plane the tree says and on their supporting plane, split vertices
// shared by fragments have one double; heuristics parse and are deterministic.
#include "bsp_testing.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <sstream>

using namespace avis;
using namespace avis::test;

namespace {

// Checks every fragment of `t` against independent rational oracles.
void check_exact(const Scene& sc, const BspTree& t) {
    const bsp::Kernel k(t);
    std::vector<int> parent, dir;
    parents(t, parent, dir);
    std::map<int, Q> area;  // per facet, sum of |projected area| of its fragments
    std::map<int, int> axis;
    for (const BspFragment& f : t.fragments) {
        std::vector<QPoint> ring;
        for (uint32_t i = 0; i < f.count; ++i) {
            const auto e = k.exact(t.ring[f.first + i]);
            ring.push_back({e[0], e[1], e[2]});
        }
        REQUIRE(ring.size() >= 3);
        for (const QPoint& x : ring) {
            CHECK(qside(t, f.plane, x) == 0);                      // on its supporting plane
            CHECK(qside(t, t.nodes[f.node].plane, x) == 0);        // coplanar with its node
            for (int n = f.node; parent[n] >= 0; n = parent[n]) {  // on the right side of ancestors
                const int s = qside(t, t.nodes[parent[n]].plane, x);
                CHECK(s * dir[n] >= 0);
            }
        }
        // The projection axis of the facet: the largest component of its Newell normal.
        const Vec3 n = glm::abs(newell_normal(sc.facets[f.facet].rings[0]));
        const int ax = n.x >= n.y && n.x >= n.z ? 0 : n.y >= n.z ? 1 : 2;
        axis[f.facet] = ax;
        const Q a = qarea2(ring, ax);
        CHECK(a != 0);  // no zero-area fragment
        area[f.facet] += CGAL::abs(a);
        // Convex: every turn has one sign in the projection.
        int turn = 0;
        for (size_t i = 0; i < ring.size(); ++i) {
            std::vector<QPoint> tri{ring[i], ring[(i + 1) % ring.size()], ring[(i + 2) % ring.size()]};
            const int s = CGAL::sign(qarea2(tri, ax));
            if (s != 0) {
                CHECK((turn == 0 || s == turn));
                turn = s;
            }
        }
    }
    // Facet areas by the even-odd rule: outer ring minus holes (holes inside the outer ring).
    for (size_t i = 0; i < sc.facets.size(); ++i) {
        if (!area.count(int(i))) continue;
        Q expect = 0;
        for (size_t r = 0; r < sc.facets[i].rings.size(); ++r) {
            std::vector<QPoint> ring;
            for (const Vec3& p : sc.facets[i].rings[r]) ring.push_back(qpoint(p));
            const Q a = CGAL::abs(qarea2(ring, axis[int(i)]));
            expect += r == 0 ? a : -a;
        }
        INFO("facet " << i);
        CHECK(area[int(i)] == expect);
    }
}

}  // namespace

TEST_CASE("fragments tile their facets exactly and respect every ancestor plane", "[bsp][exact]") {
    for (unsigned seed = 1; seed <= 4; ++seed)
        for (const char* h : {"first", "random", "minsplit:3", "balanced:3"}) {
            const Scene sc = random_triangles(30, seed);
            const BspTree t = bsp_of(sc, h, seed);
            INFO("seed " << seed << " heuristic " << h);
            CHECK(t.stats.splits > 0);
            check_exact(sc, t);
        }
}

TEST_CASE("concave facets and facets with holes are split exactly", "[bsp][exact]") {
    Scene sc;
    // An L-shaped concave facet, a square with a square hole, and triangles piercing both.
    sc.facets.push_back(polygon(0, {{{-1, -1, 0}, {1, -1, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {-1, 1, 0}}}));
    sc.facets.push_back(polygon(1, {{{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},
                                    {{-0.5, -0.5, 1}, {-0.5, 0.5, 1}, {0.5, 0.5, 1}, {0.5, -0.5, 1}}}));
    sc.facets.push_back(triangle(2, {0.3, -2, -1}, {0.1, 2, 2}, {0.2, 0.1, 2.5}));
    sc.facets.push_back(triangle(3, {-2, 0.25, -1}, {2, 0.3, 2}, {0.1, 0.35, 2.5}));
    for (const char* h : {"first", "minsplit:5"}) {
        const BspTree t = bsp_of(sc, h);
        CHECK(t.stats.zero_area == 0);
        CHECK(t.stats.splits > 0);
        check_exact(sc, t);
    }
}

TEST_CASE("split vertices: one object and one double where fragments meet", "[bsp][exact]") {
    // Two triangles sharing an edge, both cut by the plane x = 0.1 of a third facet.
    Scene sc;
    sc.facets.push_back(polygon(0, {{{0.1, -5, -5}, {0.1, 5, -5}, {0.1, 0, 5}}}));
    sc.facets.push_back(triangle(1, {-1, 0, 0}, {1, 0, 0}, {0.3, 1, 0.2}));
    sc.facets.push_back(triangle(2, {1, 0, 0}, {-1, 0, 0}, {0.2, -1, -0.3}));
    const BspTree t = bsp_of(sc, "first");
    // The cut on the shared edge (-1,0,0)-(1,0,0) is one vertex used by all four fragments.
    std::map<uint32_t, int> uses;
    for (const BspFragment& f : t.fragments)
        for (uint32_t i = 0; i < f.count; ++i) uses[t.ring[f.first + i]]++;
    int shared = 0;
    for (auto [v, n] : uses)
        if (t.vertices[v].kind != bsp::Vertex::input && n == 4) ++shared;
    CHECK(shared == 1);
    // Doubles are within rounding of the exact value and identical for identical exact points.
    const bsp::Kernel k(t);
    std::map<std::array<std::string, 3>, Vec3> by_exact;
    for (uint32_t v = 0; v < t.vertices.size(); ++v) {
        const auto e = k.exact(v);
        for (int c = 0; c < 3; ++c) CHECK(std::abs(CGAL::to_double(e[c]) - t.rounded[v][c]) <= 1e-15 * (1 + std::abs(t.rounded[v][c])));
        std::ostringstream s0, s1, s2;
        s0 << e[0], s1 << e[1], s2 << e[2];
        auto [it, fresh] = by_exact.try_emplace({s0.str(), s1.str(), s2.str()}, t.rounded[v]);
        if (!fresh) CHECK(it->second == t.rounded[v]);
    }
}

TEST_CASE("one exact point reached by different constructions gets one double", "[bsp][exact]") {
    // Axis-aligned rectangles on a 0.1 grid (0.1 is not a double): the partition planes meet on
    // shared lines, so cut vertices coincide across facets and constructions.
    Scene sc;
    int id = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j) {
            const double a = 0.1 * i, b = 0.1 * j, c = 0.1 * (i + j) + 0.05;
            sc.facets.push_back(polygon(id++, {{{a, b, c}, {a + 0.3, b, c}, {a + 0.3, b + 0.2, c}, {a, b + 0.2, c}}}));
            sc.facets.push_back(polygon(id++, {{{c, a, b}, {c, a + 0.3, b}, {c, a + 0.3, b + 0.2}, {c, a, b + 0.2}}}));
            sc.facets.push_back(polygon(id++, {{{b, c, a}, {b, c, a + 0.3}, {b + 0.2, c, a + 0.3}, {b + 0.2, c, a}}}));
        }
    for (const char* h : {"first", "random", "balanced:3"}) {
        const BspTree t = bsp_of(sc, h);
        const bsp::Kernel k(t);
        std::map<std::array<std::string, 3>, std::vector<uint32_t>> by_exact;
        for (uint32_t v = 0; v < t.vertices.size(); ++v) {
            const auto e = k.exact(v);
            std::ostringstream s0, s1, s2;
            s0 << e[0], s1 << e[1], s2 << e[2];
            by_exact[{s0.str(), s1.str(), s2.str()}].push_back(v);
        }
        size_t coincident = 0;
        for (const auto& [key, vs] : by_exact) {
            coincident += vs.size() > 1;
            for (uint32_t v : vs) CHECK(t.rounded[v] == t.rounded[vs[0]]);
        }
        INFO(h);
        CHECK(coincident > 0);
        check_exact(sc, t);
    }
}

TEST_CASE("coplanar facets of either orientation stay at their node", "[bsp][exact]") {
    Scene sc;
    sc.facets.push_back(triangle(0, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    sc.facets.push_back(triangle(1, {2, 0, 0}, {2, 1, 0}, {3, 0, 0}));  // same plane, opposite winding
    sc.facets.push_back(triangle(2, {0, 2, 0}, {1, 2, 0}, {0, 3, 0}));  // same plane, same winding
    sc.facets.push_back(triangle(3, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}));
    const BspTree t = bsp_of(sc, "first");
    REQUIRE(!t.nodes.empty());
    CHECK(t.nodes[0].same == 2);
    CHECK(t.nodes[0].opposite == 1);
    CHECK(t.fragments.size() == 4);
}

TEST_CASE("zero-area facets are counted and give no fragment", "[bsp][exact]") {
    Scene sc;
    sc.facets.push_back(triangle(0, {0, 0, 0}, {1, 1, 1}, {2, 2, 2}));           // collinear
    sc.facets.push_back(triangle(1, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}));           // repeated vertex
    sc.facets.push_back(polygon(2, {{{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}}}));  // back and forth
    sc.facets.push_back(triangle(3, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    const BspTree t = bsp_of(sc);
    CHECK(t.stats.zero_area == 3);
    CHECK(t.fragments.size() == 1);
    CHECK(t.fragments[0].facet == 3);
}

TEST_CASE("heuristics parse, and the same seed gives the same tree", "[bsp]") {
    CHECK(BspOptions::parse("first"));
    CHECK(BspOptions::parse("random"));
    CHECK(BspOptions::parse("minsplit:7")->k == 7);
    CHECK(BspOptions::parse("balanced")->heuristic == BspOptions::Heuristic::balanced);
    CHECK(!BspOptions::parse("minsplit:0"));
    CHECK(!BspOptions::parse("minsplit:x"));
    CHECK(!BspOptions::parse("first:3"));
    CHECK(!BspOptions::parse("best"));
    CHECK(BspOptions::parse(BspOptions{}.str()));
    const Scene sc = random_triangles(60, 3);
    for (const char* h : {"random", "minsplit:4", "balanced:4"}) {
        const BspTree a = bsp_of(sc, h, 9), b = bsp_of(sc, h, 9);
        CHECK(a.ring == b.ring);
        CHECK(a.fragments.size() == b.fragments.size());
        CHECK(a.rounded == b.rounded);
    }
}
