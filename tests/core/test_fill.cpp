// The polygon fill: pixel-centre sampling, top-left rule, even-odd rings, watertight meshes.
#include "support.hpp"

#include "core/predicates.hpp"
#include "core/fill.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace avis;

namespace {

ScreenFacet screen(const std::vector<Ring2>& rings, int id = 0) {
    ScreenFacet f;
    f.id = id;
    for (const Ring2& r : rings) {
        ScreenRing s;
        for (const Vec2& p : r) {
            ScreenVertex v;
            v.p = Vec3(p, 0);
            s.push_back(v);
        }
        f.rings.push_back(s);
    }
    return f;
}

std::vector<int> coverage(const std::vector<ScreenFacet>& fs, int W, int H) {
    std::vector<int> n(size_t(W) * H, 0);
    for (const ScreenFacet& f : fs) fill(f, W, 0, H, [&](int i, int j, double, const Attr&) { ++n[size_t(j) * W + i]; }, false);
    return n;
}

// Exact position of point p relative to a convex counter-clockwise (y down: clockwise on
// screen) polygon: +1 strictly inside, 0 on the boundary, -1 outside.
int classify_convex(const Ring2& poly, const Vec2& p) {
    int s = 1;
    const int orient = signed_area(poly) > 0 ? 1 : -1;
    for (size_t i = 0; i < poly.size(); ++i) {
        const int o = exact::orient2d(poly[i], poly[(i + 1) % poly.size()], p) * orient;
        if (o < 0) return -1;
        if (o == 0) s = 0;
    }
    return s;
}

double boundary_distance(const Ring2& poly, const Vec2& p) {
    double d = 1e300;
    for (size_t i = 0; i < poly.size(); ++i) {
        const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        const double t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
        d = std::min(d, glm::length(p - (a + t * (b - a))));
    }
    return d;
}

}  // namespace

TEST_CASE("a fan of triangles covers every pixel centre exactly once", "[fill]") {
    const int W = 64, H = 64;
    for (double shift : {0.0, 1.0 / 16, -1.0 / 16})
        for (double rot : {0.0, 0.1, 0.7853981633974483, 1.3}) {
            for (int k : {3, 7, 16, 50}) {
                const Vec2 c(32 + shift, 32 + shift);  // the fan's apex (sometimes exactly on a pixel corner)
                Ring2 outer;
                for (int i = 0; i < k; ++i) {
                    const double a = rot + 2 * M_PI * i / k;
                    outer.push_back(c + 25.0 * Vec2(std::cos(a), std::sin(a)));
                }
                std::vector<ScreenFacet> fan;
                for (int i = 0; i < k; ++i) fan.push_back(screen({{c, outer[i], outer[(i + 1) % k]}}, i));
                const std::vector<int> n = coverage(fan, W, H);
                for (int j = 0; j < H; ++j)
                    for (int i = 0; i < W; ++i) {
                        const int cls = classify_convex(outer, Vec2(i + 0.5, j + 0.5));
                        const int got = n[size_t(j) * W + i];
                        INFO("k=" << k << " shift=" << shift << " rot=" << rot << " pixel " << i << "," << j);
                        REQUIRE(got <= 1);
                        if (cls > 0) REQUIRE(got == 1);
                        // Outside the fan: not covered, unless within rounding of its boundary
                        // (the fill computes crossings in double; what it must keep exactly is
                        // that shared edges are owned once).
                        if (cls < 0 && boundary_distance(outer, Vec2(i + 0.5, j + 0.5)) > 1e-9) REQUIRE(got == 0);
                    }
            }
        }
}

TEST_CASE("top-left rule on pixel-aligned squares: [x0, x1) x [y0, y1)", "[fill]") {
    const int W = 16, H = 16;
    // Vertices exactly on pixel centres; horizontal and vertical edges.
    const ScreenFacet sq = screen({{{2.5, 3.5}, {7.5, 3.5}, {7.5, 9.5}, {2.5, 9.5}}});
    const std::vector<int> n = coverage({sq}, W, H);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) CHECK(n[size_t(j) * W + i] == ((i >= 2 && i < 7 && j >= 3 && j < 9) ? 1 : 0));
    // Four squares sharing edges and a corner on a pixel centre tile without gaps or overlaps.
    const std::vector<ScreenFacet> four = {screen({{{2.5, 2.5}, {6.5, 2.5}, {6.5, 6.5}, {2.5, 6.5}}}),
                                           screen({{{6.5, 2.5}, {10.5, 2.5}, {10.5, 6.5}, {6.5, 6.5}}}),
                                           screen({{{2.5, 6.5}, {6.5, 6.5}, {6.5, 10.5}, {2.5, 10.5}}}),
                                           screen({{{6.5, 6.5}, {10.5, 6.5}, {10.5, 10.5}, {6.5, 10.5}}})};
    const std::vector<int> m = coverage(four, W, H);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) CHECK(m[size_t(j) * W + i] == ((i >= 2 && i < 10 && j >= 2 && j < 10) ? 1 : 0));
}

TEST_CASE("even-odd rule: holes and concave rings", "[fill]") {
    const int W = 40, H = 40;
    const Ring2 outer{{2, 2}, {38, 2}, {38, 38}, {2, 38}};
    const Ring2 hole{{10.2, 10.2}, {10.2, 30.1}, {30.3, 30.1}, {30.3, 10.2}};  // either orientation works
    const std::vector<int> n = coverage({screen({outer, hole})}, W, H);
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            const Vec2 p(i + 0.5, j + 0.5);
            const bool in_outer = classify_convex(outer, p) > 0, in_hole = classify_convex(hole, p) >= 0;
            CHECK(n[size_t(j) * W + i] == (in_outer && !in_hole ? 1 : 0));
        }
    // A concave star: compare with a direct even-odd crossing test.
    Ring2 star;
    for (int i = 0; i < 10; ++i) {
        const double a = 2 * M_PI * i / 10, r = i % 2 ? 7.3 : 18.1;
        star.push_back(Vec2(20.1, 19.7) + r * Vec2(std::cos(a), std::sin(a)));
    }
    const std::vector<int> s = coverage({screen({star})}, W, H);
    size_t covered = 0;
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            const Vec2 p(i + 0.5, j + 0.5);
            bool in = false;
            for (size_t k = 0; k < star.size(); ++k) {
                const Vec2 a = star[k], b = star[(k + 1) % star.size()];
                if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
            }
            CHECK(s[size_t(j) * W + i] == (in ? 1 : 0));
            covered += in;
        }
    CHECK(covered > 300);
}

TEST_CASE("fill interpolates depth linearly and attributes perspective-correctly", "[fill]") {
    ScreenFacet f;
    ScreenRing r;
    // A triangle whose far vertex has w = 4 (inv_w = 0.25): attribute u = 0 / 0 / 1.
    for (auto [x, y, z, iw, u] : {std::tuple{0.0, 0.0, 0.0, 1.0, 0.0}, {16.0, 0.0, 0.5, 1.0, 0.0}, {0.0, 16.0, 1.0, 0.25, 1.0}}) {
        ScreenVertex v;
        v.p = {x, y, z};
        v.inv_w = iw;
        v.attr_w.uv = Vec2(u * iw, 0);
        r.push_back(v);
    }
    f.rings = {r};
    fill(f, 16, 0, 16, [&](int i, int j, double z, const Attr& a) {
        const double x = i + 0.5, y = j + 0.5;
        CHECK(z == Approx(x / 32 + y / 16).margin(1e-12));
        const double iw = 1 - 0.75 * y / 16;          // linear in raster space
        CHECK(a.uv.x == Approx((0.25 * y / 16) / iw).margin(1e-12));  // u/w linear, then divided
    });
}

TEST_CASE("the triangle path of the depth fill makes the edge table's calls, in its order", "[fill]") {
    // Random triangles, some with vertices on pixel centres, shared y or x, slivers and parts off
    // the raster, filled in row blocks: fill_triangle_depth against fill_edges over for_each_edge.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-4.0, 36.0), zz(-1.0, 1.0);
    std::uniform_int_distribution<int> grid(-2, 34);
    struct Call {
        int i, j;
        double z;
        bool operator==(const Call& o) const { return i == o.i && j == o.j && z == o.z; }
    };
    int paths = 0;
    for (int t = 0; t < 4000; ++t) {
        Vec3 p[3];
        for (Vec3& v : p) {
            const int kind = int(rng() % 4);
            v.x = kind == 0 ? grid(rng) + 0.5 : kind == 1 ? double(grid(rng)) : u(rng);
            v.y = kind == 0 ? grid(rng) + 0.5 : kind == 1 ? double(grid(rng)) : u(rng);
            v.z = zz(rng);
        }
        if (t % 7 == 0) p[2].y = p[1].y;            // a horizontal edge
        if (t % 11 == 0) p[2] = p[0] + (p[1] - p[0]) * 0.5 + Vec3(1e-9, 0, 0);  // a sliver
        ScreenFacet f;
        f.rings.emplace_back(3);
        for (int k = 0; k < 3; ++k) f.rings[0][size_t(k)].p = p[k];
        for (int y0 = 0; y0 < 32; y0 += 16) {
            const int y1 = y0 + 16;
            std::vector<Call> table, fast;
            std::vector<DepthEdge> edges;
            std::vector<DepthEdge*> active;
            for_each_edge(f, y0, y1, [&](const DepthEdge& d, const ScreenVertex&, const ScreenVertex&, double, double) {
                edges.push_back(d);
            });
            detail::fill_edges(edges, active, 30, y1, [&](int i, int j, double z, const Attr&) { table.push_back({i, j, z}); });
            auto record = [&](int i, int j, double z, const Attr&) { fast.push_back({i, j, z}); };
            REQUIRE(detail::fill_triangle_depth(p, 30, y0, y1, record));
            REQUIRE(fast == table);
            std::vector<Call> through_fill;
            fill(f, 30, y0, y1, [&](int i, int j, double z, const Attr&) { through_fill.push_back({i, j, z}); }, false);
            REQUIRE(through_fill == table);
            paths += !table.empty();
        }
    }
    CHECK(paths > 2000);
    // Not finite: left to the edge table.
    Vec3 bad[3] = {Vec3(std::nan(""), 1, 0), Vec3(5, 9, 0), Vec3(9, 2, 0)};
    auto none = [](int, int, double, const Attr&) {};
    CHECK_FALSE(detail::fill_triangle_depth(bad, 30, 0, 16, none));
}
