// The exact hidden-line drawing (core/exact/hidden_lines.hpp) against a brute-force exact oracle:
// every piece's midpoint has the piece's visibility, and the points just before and after every
// event between two pieces have the visibility of the piece on their side (the oracle: the open
// segment from the eye to the point crosses no facet's interior, rational arithmetic,
// tests/occlusion_oracle.hpp, with the line's own facets removed).
#include "core/exact/hidden_lines.hpp"

#include "core/camera.hpp"
#include "core/generators.hpp"
#include "core/io/io.hpp"
#include "core/predicates.hpp"
#include "occlusion_oracle.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

using namespace avis;

namespace {

Camera view(const Scene& sc, Vec3 eye, Vec3 target, bool ortho = false, int w = 400, int h = 300) {
    return test::camera(sc, w, h, eye, target, ortho);
}

Facet quad(int id, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    Facet f;
    f.id = id;
    f.rings = {{a, b, c, d}};
    return f;
}

// The oracle's visibility of the point at t of line l: 1 visible, 0 hidden, -1 a tie.
int oracle(const Scene& sc, const Camera& cam, const LineDrawing& d, const FeatureLine& l, double t) {
    Scene s = sc;
    std::vector<int32_t> own(d.owners.begin() + l.owner_first, d.owners.begin() + l.owner_first + l.owner_count);
    std::sort(own.rbegin(), own.rend());
    for (int32_t f : own) s.facets.erase(s.facets.begin() + f);
    Light light;
    if (cam.ortho()) {
        light.kind = Light::Kind::directional;
        light.position = cam.to_eye(Vec3(0));
    } else {
        light.position = cam.eye;
    }
    const Vec3 p = l.a + t * (l.b - l.a);
    switch (shadow::occlusion(s, light, p)) {
        case shadow::Occlusion::lit: return 1;
        case shadow::Occlusion::shadow: return 0;
        default: return -1;
    }
}

// Checks a drawing made with hidden pieces: per line, pieces cover [0, 1] in order, alternate,
// and agree with the oracle at their midpoints and on both sides of every event.
void check_against_oracle(const Scene& sc, const Camera& cam, const LineDrawing& d) {
    std::map<uint32_t, std::vector<LinePiece>> by_line;
    for (const LinePiece& p : d.pieces) by_line[p.line].push_back(p);
    REQUIRE(!by_line.empty());
    for (const auto& [li, ps] : by_line) {
        const FeatureLine& l = d.lines[li];
        INFO("line " << li << " kind " << line_kind_name(l.kind) << " from " << to_string(l.a) << " to " << to_string(l.b));
        REQUIRE(ps.front().t0 == 0);
        REQUIRE(ps.back().t1 == 1);
        REQUIRE(ps.front().end0);
        REQUIRE(ps.back().end1);
        for (size_t k = 0; k < ps.size(); ++k) {
            const LinePiece& p = ps[k];
            INFO("piece " << k << " [" << p.t0 << ", " << p.t1 << "] visible " << p.visible);
            REQUIRE(p.t0 < p.t1);
            CHECK(oracle(sc, cam, d, l, 0.5 * (p.t0 + p.t1)) == int(p.visible));
            if (k + 1 < ps.size()) {
                const LinePiece& q = ps[k + 1];
                REQUIRE(q.t0 == p.t1);
                REQUIRE(q.visible != p.visible);
                REQUIRE(!p.end1);
                REQUIRE(!q.end0);
                const double delta = std::min({1e-7, 0.25 * (p.t1 - p.t0), 0.25 * (q.t1 - q.t0)});
                CHECK(oracle(sc, cam, d, l, p.t1 - delta) == int(p.visible));
                CHECK(oracle(sc, cam, d, l, p.t1 + delta) == int(q.visible));
            }
        }
    }
}

LineDrawing draw(const Scene& sc, const Camera& cam, int threads = 0) {
    LineOptions o;
    o.hidden = true;
    o.threads = threads;
    return draw_lines(sc, cam, o);
}

size_t pieces_of(const LineDrawing& d, bool visible) {
    return size_t(std::count_if(d.pieces.begin(), d.pieces.end(), [&](const LinePiece& p) { return p.visible == visible; }));
}

Scene cube() {
    const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const std::vector<int> idx = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 1, 2, 6, 5, 0, 4, 7, 3};
    return *mesh_from_arrays("cube", v, idx, {0, 4, 8, 12, 16, 20, 24});
}

}  // namespace

TEST_CASE("a cube: 9 visible edges and 3 hidden ones, in perspective and parallel views", "[hidden_lines]") {
    const Scene sc = cube();
    for (bool ortho : {false, true}) {
        INFO("ortho " << ortho);
        const Camera cam = view(sc, {2.1, 1.7, 3.3}, {0.5, 0.5, 0.5}, ortho);
        const LineDrawing d = draw(sc, cam);
        CHECK(d.count[size_t(LineKind::silhouette)] == 6);
        CHECK(d.count[size_t(LineKind::crease)] == 6);
        CHECK(pieces_of(d, true) == 9);
        CHECK(pieces_of(d, false) == 3);
        check_against_oracle(sc, cam, d);
        // The visible strokes: the outline (a closed hexagon) and the three edges at the front corner.
        size_t vis = 0;
        for (const Stroke& s : d.strokes) vis += s.visible ? s.points.size() - 1 : 0;
        CHECK(vis == 9);
    }
}

TEST_CASE("a concave facet with a hole in front of a triangle: the triangle's edges seen through the hole and the notch",
          "[hidden_lines]") {
    Scene sc;
    Facet f;
    f.id = 0;
    f.rings = {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {0.3, 1, 0}, {0, 0.6, 0}, {-0.3, 1, 0}, {-1, 1, 0}},
               {{-0.5, -0.5, 0}, {-0.5, 0.2, 0}, {0.2, 0.2, 0}, {0.2, -0.5, 0}}};
    sc.facets.push_back(f);
    sc.facets.push_back(test::triangle(1, {-0.8, -0.8, -1}, {0.9, -0.3, -1}, {-0.1, 1.6, -1}));
    const Camera cam = view(sc, {0.3, 0.2, 4}, {0, 0, 0});
    const LineDrawing d = draw(sc, cam);
    CHECK(d.count[size_t(LineKind::boundary)] == 7 + 4 + 3);
    // Each of the triangle's edges changes visibility (hole, notch, outer boundary).
    size_t changes = 0;
    for (size_t k = 0; k + 1 < d.pieces.size(); ++k) changes += d.pieces[k].line == d.pieces[k + 1].line;
    CHECK(changes >= 6);
    check_against_oracle(sc, cam, d);
}

TEST_CASE("two piercing facets: their intersection line is drawn, partly hidden by a third facet", "[hidden_lines]") {
    Scene sc;
    sc.facets.push_back(quad(0, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}));
    sc.facets.push_back(quad(1, {-0.5, 0.2, -1}, {0.5, 0.2, -1}, {0.5, 0.2, 1}, {-0.5, 0.2, 1}));
    sc.facets.push_back(test::triangle(2, {-0.1, 0.1, 1.5}, {0.3, 0.1, 1.5}, {0.1, 1.2, 1.5}));
    const Camera cam = view(sc, {0.3, 2, 3}, {0, 0, 0});
    const LineDrawing d = draw(sc, cam);
    CHECK(d.count[size_t(LineKind::intersection)] >= 1);
    double xmin = 1e9, xmax = -1e9;
    for (const FeatureLine& l : d.lines) {
        if (l.kind != LineKind::intersection) continue;
        REQUIRE(l.owner_count == 2);
        CHECK(d.owners[l.owner_first] == 0);
        CHECK(d.owners[l.owner_first + 1] == 1);
        xmin = std::min({xmin, l.a.x, l.b.x});
        xmax = std::max({xmax, l.a.x, l.b.x});
    }
    CHECK(xmin == -0.5);  // the vertical edges of facet 1 crossing z = 0
    CHECK(xmax == 0.5);
    // The triangle in front hides a part of the intersection line.
    bool hidden_intersection = false;
    for (const LinePiece& p : d.pieces) hidden_intersection |= !p.visible && d.lines[p.line].kind == LineKind::intersection;
    CHECK(hidden_intersection);
    check_against_oracle(sc, cam, d);
}

TEST_CASE("a T-junction: the edge behind ends exactly where it passes under the front edge", "[hidden_lines]") {
    Scene sc;
    sc.facets.push_back(quad(0, {-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}));
    sc.facets.push_back(quad(1, {0, -1, -1}, {1.5, -1, -1}, {1.5, 0.25, -1}, {0, 0.25, -1}));
    for (bool ortho : {true, false}) {
        INFO("ortho " << ortho);
        const Camera cam = view(sc, {0, 0, 5}, {0, 0, 0}, ortho);
        const LineDrawing d = draw(sc, cam);
        check_against_oracle(sc, cam, d);
        if (!ortho) continue;
        // Parallel view along z: the top edge of the back quad is hidden for x < 0.5, a third of it.
        bool found = false;
        for (size_t k = 0; k < d.pieces.size(); ++k) {
            const FeatureLine& l = d.lines[d.pieces[k].line];
            if (!(l.a.y == 0.25 && l.b.y == 0.25 && l.a.z == -1)) continue;
            found = true;
            const bool from_left = l.a.x < l.b.x;
            const LinePiece& p = d.pieces[k];
            const LinePiece& q = d.pieces[k + 1];
            REQUIRE(q.line == p.line);
            CHECK(p.visible == !from_left);
            const double x = l.a.x + p.t1 * (l.b.x - l.a.x);
            CHECK(std::fabs(x - 0.5) < 1e-12);
            break;
        }
        CHECK(found);
    }
}

TEST_CASE("coplanar overlaps: the facet earlier in the scene wins, as in the visible map", "[hidden_lines]") {
    for (bool a_first : {true, false}) {
        Scene sc;
        Facet a = quad(0, {-1, -1, 0}, {0.5, -1, 0}, {0.5, 0.5, 0}, {-1, 0.5, 0});
        Facet b = quad(1, {-0.5, -0.5, 0}, {1, -0.5, 0}, {1, 1, 0}, {-0.5, 1, 0});
        if (!a_first) std::swap(a, b), a.id = 0, b.id = 1;
        sc.facets = {a, b};
        const Camera cam = view(sc, {0.2, 0.3, 4}, {0, 0, 0});
        const LineDrawing d = draw(sc, cam);
        // Facet 0's edges are all visible; the two edges of facet 1 that cross facet 0 are hidden
        // inside it and visible outside, the other two visible.
        size_t hidden = 0, split = 0;
        for (size_t li = 0; li < d.lines.size(); ++li) {
            std::vector<LinePiece> ps;
            for (const LinePiece& p : d.pieces)
                if (p.line == li) ps.push_back(p);
            const int owner = d.owners[d.lines[li].owner_first];
            if (owner == 0) {
                CHECK(ps.size() == 1);
                CHECK(ps[0].visible);
            } else {
                split += ps.size() == 2;
                for (const LinePiece& p : ps) hidden += !p.visible;
            }
        }
        CHECK(split == 2);
        CHECK(hidden == 2);
    }
}

TEST_CASE("a line exactly behind an edge shared by two facets is hidden", "[hidden_lines]") {
    // Parallel view along z: the square's diagonal (shared by its two triangles) covers the back
    // triangle's first edge exactly.
    Scene sc;
    sc.facets.push_back(test::triangle(0, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}));
    sc.facets.push_back(test::triangle(1, {-1, -1, 0}, {1, 1, 0}, {-1, 1, 0}));
    sc.facets.push_back(test::triangle(2, {-0.5, -0.5, -1}, {0.5, 0.5, -1}, {0.5, -0.4, -1}));
    const Camera cam = view(sc, {0, 0, 5}, {0, 0, 0}, true);
    const LineDrawing d = draw(sc, cam);
    CHECK(d.count[size_t(LineKind::boundary)] == 4 + 3);
    for (const LinePiece& p : d.pieces) {
        const int owner = d.owners[d.lines[p.line].owner_first];
        CHECK(p.visible == (owner != 2));
    }
}

TEST_CASE("a soup of piercing triangles: every piece agrees with the oracle, for any thread count", "[hidden_lines]") {
    const Scene sc = gen::random_triangles(24, 7, 0.7);
    const Camera cam = view(sc, {0.4, 0.5, 4}, {0, 0, 0});
    const LineDrawing d1 = draw(sc, cam, 1), d3 = draw(sc, cam, 3);
    CHECK(d1.count[size_t(LineKind::intersection)] > 0);
    REQUIRE(d1.pieces.size() == d3.pieces.size());
    for (size_t k = 0; k < d1.pieces.size(); ++k) {
        CHECK(d1.pieces[k].t0 == d3.pieces[k].t0);
        CHECK(d1.pieces[k].t1 == d3.pieces[k].t1);
        CHECK(d1.pieces[k].visible == d3.pieces[k].visible);
    }
    check_against_oracle(sc, cam, d1);
    // The strokes cover the visible pieces once: their length is the pieces' projected length.
    double len = 0;
    for (const LinePiece& p : d1.pieces)
        if (p.visible) len += glm::length(line_point(d1, cam, p, p.t1) - line_point(d1, cam, p, p.t0));
    CHECK(std::fabs(len - d1.visible_length) <= 1e-9 * len);
}

TEST_CASE("the SVG: a visible layer, a dashed hidden layer, facet ids, no fills", "[hidden_lines]") {
    const Scene sc = cube();
    const Camera cam = view(sc, {2.1, 1.7, 3.3}, {0.5, 0.5, 0.5});
    const LineDrawing d = draw(sc, cam);
    LineStyle st;
    st.precision = 2;
    const std::string s = encode_lines_svg(d, st);
    CHECK(s.find("inkscape:label=\"visible\"") != std::string::npos);
    CHECK(s.find("inkscape:label=\"hidden\"") != std::string::npos);
    CHECK(s.find("stroke-dasharray") != std::string::npos);
    CHECK(s.find("data-ids=\"") != std::string::npos);
    CHECK(s.find("fill=\"none\"") != std::string::npos);
    CHECK(s.find("fill=\"#") == std::string::npos);
    // Two decimals at most.
    const size_t m = s.find(" d=\"M");
    REQUIRE(m != std::string::npos);
    const std::string num = s.substr(m + 5, s.find(' ', m + 5) - m - 5);
    const size_t dot = num.find('.');
    CHECK((dot == std::string::npos || num.size() - dot - 1 <= 2));
}

TEST_CASE("an occluder cut by the near plane keeps its exact plane: a line lying on it stays visible", "[hidden_lines]") {
    // A large tilted floor z = (x + 2y) / 16 (exact in doubles at these points) around the eye, so
    // the near plane cuts its triangles, and an open box standing on it: its walls' bottom edges
    // lie exactly in the floor's plane and the floor, not coplanar with the walls, hides none of them.
    auto fz = [](double x, double y) { return (x + 2 * y) / 16; };
    auto at = [&](double x, double y, double h) { return Vec3(x, y, fz(x, y) + h); };
    Scene sc;
    const double S = 64;
    sc.facets.push_back(quad(0, at(-S, -S, 0), at(S, -S, 0), at(S, S, 0), at(-S, S, 0)));
    const Vec3 c[4] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    for (int k = 0; k < 4; ++k) {
        const Vec3 &p = c[k], &q = c[(k + 1) % 4];
        sc.facets.push_back(quad(k + 1, at(p.x, p.y, 0), at(q.x, q.y, 0), at(q.x, q.y, 1), at(p.x, p.y, 1)));
    }
    size_t checked = 0;
    for (int v = 0; v < 40; ++v) {
        const double a = 2 * M_PI * v / 40;
        const Vec3 eye = at(1 + 5 * std::cos(a), 1 + 5 * std::sin(a), 2.5);
        const Camera cam = view(sc, eye, at(1, 1, 0.5));
        INFO("view " << v << " eye " << to_string(eye));
        const LineDrawing d = draw(sc, cam);
        for (const LinePiece& p : d.pieces) {
            const FeatureLine& l = d.lines[p.line];
            if (l.a.z != fz(l.a.x, l.a.y) || l.b.z != fz(l.b.x, l.b.y)) continue;  // not on the floor
            if (std::fabs(l.a.x) > 2 || std::fabs(l.a.y) > 2) continue;            // the floor's own boundary
            // A bottom edge of a wall: hidden only behind another wall, never by the floor. The
            // oracle decides the walls; the floor is left out of it (the line lies on it).
            Scene walls = sc;
            walls.facets.erase(walls.facets.begin());
            LineDrawing dw = d;
            for (int32_t& o : dw.owners) --o;
            const int want = oracle(walls, cam, dw, l, 0.5 * (p.t0 + p.t1));
            INFO("line " << to_string(l.a) << " " << to_string(l.b) << " piece [" << p.t0 << ", " << p.t1 << "]");
            CHECK(want == int(p.visible));
            ++checked;
        }
    }
    CHECK(checked >= 160);
}

TEST_CASE("which side of a facet the eye is on is exact: far from the origin, where the Newell normal rounds badly",
          "[hidden_lines]") {
    // Two coplanar triangles of one consistently wound surface at z near 2^52, both facing the eye:
    // their shared edge is no silhouette. The first triangle's Newell normal
    // in doubles points against its exact normal (the sums of z round), so a facing corrected by it
    // would call the edge a silhouette.
    const double Z = 4503599627370496.0;  // 2^52
    const std::vector<Vec3> v = {{0, 2, Z + 18}, {1, 3, Z + 19}, {-2, 0, Z + 15}, {-6, -4, Z + 14}};
    const Scene sc = *mesh_from_arrays("far", v, {0, 1, 2, 1, 0, 3}, {0, 3, 6});
    const Vec3 n = newell_normal(sc.facets[0].rings[0]);
    REQUIRE(glm::dot(glm::cross(v[1] - v[0], v[2] - v[0]), n) < 0);  // the rounding this test is about
    for (bool ortho : {false, true}) {
        INFO("ortho " << ortho);
        const Camera cam = view(sc, {-1000, 1000, Z + 17}, {-1, 1.5, Z + 16}, ortho);
        const LineDrawing d = draw(sc, cam);
        CHECK(d.count[size_t(LineKind::silhouette)] == 0);
        CHECK(d.count[size_t(LineKind::boundary)] == 4);
    }
}

TEST_CASE("the intersection search stays linear: one large slanted triangle over a fine grid", "[hidden_lines]") {
    // A 20 x 20 grid of unit quads (800 triangles) and one slanted triangle 8 times the grid's size
    // that pierces it: with cells of the mean triangle size, its box alone would meet ~10^5 cells.
    std::vector<Vec3> v;
    std::vector<int> idx;
    std::vector<size_t> first{0};
    const int N = 20;
    for (int y = 0; y <= N; ++y)
        for (int x = 0; x <= N; ++x) v.push_back({x, y, 0.25 * ((x * 7 + y * 3) % 5) / 4});
    for (int y = 0; y < N; ++y)
        for (int x = 0; x < N; ++x) {
            const int a = y * (N + 1) + x;
            for (int k : {a, a + 1, a + N + 2, a, a + N + 2, a + N + 1}) idx.push_back(k);
        }
    const int b = int(v.size());
    v.push_back({-70, -60, 60.05}), v.push_back({110, -50, 135.05}), v.push_back({-60, 110, -189.95});
    for (int k : {b, b + 1, b + 2}) idx.push_back(k);
    for (size_t k = 3; k <= idx.size(); k += 3) first.push_back(k);
    const Scene sc = *mesh_from_arrays("grid", v, idx, first);
    const Camera cam = view(sc, {10, -30, 40}, {10, 10, 0});
    LineOptions o;
    const LineDrawing d = draw_lines(sc, cam, o);
    const size_t tris = sc.facets.size();
    CHECK(d.count[size_t(LineKind::intersection)] > 0);
    CHECK(d.intersection_cells <= 27 * tris);
    // The lines found: one per grid triangle the slanted triangle's plane crosses strictly (the
    // slanted triangle covers the grid and crosses every grid triangle's plane).
    size_t pierced = 0;
    const Vec3 &p = v[size_t(b)], &q = v[size_t(b + 1)], &r = v[size_t(b + 2)];
    for (size_t f = 0; f + 1 < tris; ++f) {
        const Ring3& t = sc.facets[f].rings[0];
        int lo = 1, hi = -1;
        for (const Vec3& x : t) {
            const int s = exact::orient3d(p, q, r, x);
            lo = std::min(lo, s), hi = std::max(hi, s);
        }
        pierced += lo < 0 && hi > 0;
    }
    CHECK(pierced > 0);
    CHECK(d.count[size_t(LineKind::intersection)] == pierced);
}

TEST_CASE("two triangles whose segments on the common line only touch: no intersection line", "[hidden_lines]") {
    // Each pair: an edge of one triangle crosses an edge of the other exactly, at the point where
    // the two triangles' segments on their planes' common line meet end to end (found by a
    // rational search). The rounded crossing points differ by an ulp, which compared in doubles
    // made a spurious sliver of line.
    const std::vector<std::array<Vec3, 6>> pairs = {
        {Vec3{-10.140897750854492, -13.26547908782959, -3.141179084777832}, Vec3{9.172735214233398, 12.328479766845703, 9.705294609069824},
         Vec3{-8.983691215515137, 3.9692935943603516, 4.1095991134643555}, Vec3{-8.173254013061523, 8.671293258666992, 3.920769691467285},
         Vec3{-1.4679031372070312, -11.436885833740234, -0.2489166259765625}, Vec3{8.50072956085205, -7.858786582946777, -5.968173980712891}},
        {Vec3{4.10931396484375, 4.453009605407715, -0.20311641693115234}, Vec3{1.205495834350586, -20.670122146606445, 2.284139633178711},
         Vec3{-1.1556777954101562, -7.734108924865723, 3.546900749206543}, Vec3{2.8283157348632812, -16.421459197998047, 10.842987060546875},
         Vec3{3.2979040145874023, 2.3286781311035156, -4.482540130615234}, Vec3{6.3599090576171875, -1.2178239822387695, -7.827645301818848}},
        {Vec3{-4.811925888061523, 11.265149116516113, -10.062553405761719}, Vec3{-10.81127643585205, -2.8425121307373047, 4.938322067260742},
         Vec3{-7.609164237976074, 3.1251401901245117, -0.04676342010498047}, Vec3{-0.49993228912353516, -1.9067840576171875, 8.655656814575195},
         Vec3{-9.967597961425781, 10.797285079956055, -11.921220779418945}, Vec3{-5.2179718017578125, -4.703105926513672, 4.812678337097168}}};
    for (size_t k = 0; k < pairs.size(); ++k) {
        INFO("pair " << k);
        const auto& p = pairs[k];
        const std::vector<Vec3> v(p.begin(), p.end());
        const Scene sc = *mesh_from_arrays("touch", v, {0, 1, 2, 3, 4, 5}, {0, 3, 6});
        const Camera cam = view(sc, {40, 30, 50}, {0, 0, 0});
        const LineDrawing d = draw(sc, cam);
        CHECK(d.count[size_t(LineKind::intersection)] == 0);
        CHECK(d.count[size_t(LineKind::boundary)] == 6);
    }
}
