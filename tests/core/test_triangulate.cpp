// Ear clipping with holes: counts, area preserved, orientation, ids kept by add_face; random
// star-shaped polygons with holes (fixed seed); degenerate input never fails.
#include "core/predicates.hpp"
#include "core/io/io.hpp"
#include "core/triangulate.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace avis;

namespace {

double tri_area(const Vec2& a, const Vec2& b, const Vec2& c) { return 0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)); }

// Sum of the triangle areas; every triangle must be counter-clockwise (or flat).
double check_triangles(const std::vector<Ring2>& rings, const std::vector<std::array<VertexRef, 3>>& tris) {
    double sum = 0;
    for (const auto& t : tris) {
        const Vec2& a = rings[size_t(t[0].ring)][size_t(t[0].index)];
        const Vec2& b = rings[size_t(t[1].ring)][size_t(t[1].index)];
        const Vec2& c = rings[size_t(t[2].ring)][size_t(t[2].index)];
        CHECK(exact::orient2d(a, b, c) >= 0);
        sum += tri_area(a, b, c);
    }
    return sum;
}

double polygon_area(const std::vector<Ring2>& rings) {
    double a = std::abs(signed_area(rings[0]));
    for (size_t i = 1; i < rings.size(); ++i) a -= std::abs(signed_area(rings[i]));
    return a;
}

}  // namespace

TEST_CASE("a non-planar quad becomes 2 triangles with the face's id and winding", "[triangulate]") {
    Scene s;
    add_face(s, 7, {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0.25}, {0, 1, 0}}});
    REQUIRE(s.facets.size() == 2);
    CHECK(s.report.non_planar == 1);
    CHECK(s.report.triangulated_pieces == 2);
    const Vec3 face_n = newell_normal({{0, 0, 0}, {1, 0, 0}, {1, 1, 0.25}, {0, 1, 0}});
    for (const Facet& f : s.facets) {
        CHECK(f.id == 7);
        REQUIRE(f.rings.size() == 1);
        CHECK(f.rings[0].size() == 3);
        CHECK(glm::dot(newell_normal(f.rings[0]), face_n) > 0);
    }
}

TEST_CASE("planar faces stay whole; attributes follow the triangles", "[triangulate]") {
    Scene s;
    add_face(s, 0, {{{0, 0, 0}, {3, 0, 0}, {3, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}}});  // concave L
    CHECK(s.facets.size() == 1);
    CHECK(s.report.non_planar == 0);
    add_face(s, 1, {{{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}}}, 0, 0,
             {{{0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {1, 0, 0}}}, {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
    REQUIRE(s.facets.size() == 3);
    for (size_t i = 1; i < 3; ++i) {
        const Facet& f = s.facets[i];
        REQUIRE(f.normals.size() == 1);
        REQUIRE(f.uvs.size() == 1);
        for (size_t k = 0; k < 3; ++k) {
            // uv (x, y) was given equal to the vertex's (x, y).
            CHECK(f.uvs[0][k] == Vec2(f.rings[0][k].x, f.rings[0][k].y));
        }
    }
}

TEST_CASE("concave polygon with holes forced through the ear clipper keeps its area", "[triangulate]") {
    // An L with two square holes (one touching nothing, one near the reflex corner), as a regression.
    const std::vector<Ring2> rings = {
        {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}},
        {{0.5, 0.5}, {0.5, 1.5}, {1.5, 1.5}, {1.5, 0.5}},
        {{3, 0.5}, {4, 0.5}, {4, 1.5}, {3, 1.5}},
    };
    const auto tris = triangulate_2d(rings);
    CHECK(tris.size() == 6 + 4 + 4 + 2 * 2 - 2);
    CHECK(check_triangles(rings, tris) == Approx(polygon_area(rings)).epsilon(1e-12));
    // Same through the 3D path, in a tilted plane: the 3D triangle areas sum to the face's area.
    std::vector<Ring3> r3;
    for (const Ring2& r : rings) {
        Ring3 q;
        for (const Vec2& p : r) q.emplace_back(p.x, p.y, 0.5 * p.x);
        r3.push_back(q);
    }
    const auto t3 = triangulate_face(r3);
    double area3 = 0;
    for (const auto& t : t3) {
        const Vec3 a = r3[size_t(t[0].ring)][size_t(t[0].index)], b = r3[size_t(t[1].ring)][size_t(t[1].index)],
                   c = r3[size_t(t[2].ring)][size_t(t[2].index)];
        const Vec3 n = glm::cross(b - a, c - a);
        CHECK(n.z > 0);  // the face runs counter-clockwise seen from +z
        area3 += 0.5 * glm::length(n);
    }
    CHECK(area3 == Approx(polygon_area(rings) * std::sqrt(1.25)).epsilon(1e-12));
}

TEST_CASE("random star polygons with holes: n + 2h - 2 counter-clockwise triangles, area kept", "[triangulate]") {
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> U(0, 1);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 3 + int(rng() % 30);
        Ring2 outer;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * M_PI * (i + 0.8 * U(rng)) / n, r = 4 + 5 * U(rng);
            outer.emplace_back(r * std::cos(a), r * std::sin(a));
        }
        if (trial % 2) std::reverse(outer.begin(), outer.end());  // either orientation
        std::vector<Ring2> rings{outer};
        // Up to 3 small square holes near the centre when n >= 6: consecutive vertices are then at
        // most 108 degrees apart, so every edge is at least 4 cos(54 deg) = 2.35 from the centre and
        // holes within radius 1.5 are inside.
        const int h = n >= 6 ? int(rng() % 4) : 0;
        const Vec2 spots[3] = {{-0.6, -0.2}, {0.5, 0.4}, {0.1, -0.9}};
        for (int k = 0; k < h; ++k) {
            const double s = 0.15 + 0.1 * U(rng);
            const Vec2 c = spots[k];
            rings.push_back({{c.x - s, c.y - s}, {c.x + s, c.y - s}, {c.x + s, c.y + s}, {c.x - s, c.y + s}});
        }
        const auto tris = triangulate_2d(rings);
        INFO("trial " << trial << " n " << n << " holes " << h);
        CHECK(tris.size() == size_t(n + 4 * h + 2 * h - 2));  // N vertices in all, h holes
        CHECK(check_triangles(rings, tris) == Approx(polygon_area(rings)).epsilon(1e-9));
    }
}

TEST_CASE("degenerate input never fails", "[triangulate]") {
    // Collinear vertices, a spike, a self-intersecting bow tie, repeated points.
    const std::vector<std::vector<Ring2>> cases = {
        {{{0, 0}, {1, 0}, {2, 0}, {3, 0}}},
        {{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 3}, {1, 1}, {0, 1}}},
        {{{0, 0}, {1, 1}, {1, 0}, {0, 1}}},
        {{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}},
        {{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{0, 0}, {1, 0}, {1, 1}}},  // hole touching the boundary
        {{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{1, 1}, {2, 1}, {2, 2}, {1, 2}}, {{1, 1}, {2, 1}, {2, 2}, {1, 2}}},
    };
    for (const auto& c : cases) {
        const auto t = triangulate_2d(c);
        size_t n = 0;
        for (const Ring2& r : c) n += r.size();
        CHECK(t.size() == n + 2 * (c.size() - 1) - 2);
    }
}
