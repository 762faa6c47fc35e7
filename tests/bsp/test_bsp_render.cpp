// The BSP's traversal and painter's rendering: the back-to-front order agrees with depth for every
// pair of overlapping fragments (random, piercing and cyclically overlapping triangles); the
// painter's ids equal the z-buffer's at every pixel centre except exact depth ties, on random scenes, a
// closed mesh and degenerate scenes; the output does not depend on the thread count.
#include "bsp_testing.hpp"
#include "degenerate_scenes.hpp"

#include "core/depth_tie.hpp"
#include "core/samples.hpp"
#include "core/zbuffer.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::test;

namespace {

// Convex polygon clipping (Sutherland-Hodgman) in 2D, both counter-clockwise.
Ring2 clip_convex(Ring2 subject, const Ring2& clip) {
    for (size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
        const Vec2 a = clip[i], b = clip[(i + 1) % clip.size()];
        auto inside = [&](const Vec2& p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) >= 0; };
        Ring2 out;
        for (size_t k = 0; k < subject.size(); ++k) {
            const Vec2 p = subject[k], q = subject[(k + 1) % subject.size()];
            if (inside(p)) out.push_back(p);
            if (inside(p) != inside(q)) {
                const double dp = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
                const double dq = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
                out.push_back(p + (q - p) * (dp / (dp - dq)));
            }
        }
        subject = std::move(out);
    }
    return subject;
}

// Checks the order property for every pair of fragments; returns the number of pairs tested.
size_t check_order(const BspTree& t, const Camera& cam) {
    const std::vector<uint32_t> order = bsp_order(t, BspView::of(cam), BspOrder::back_to_front);
    REQUIRE(order.size() == t.fragments.size());
    std::vector<Ring3> world;
    std::vector<Ring2> screen;
    for (uint32_t f : order) {
        world.push_back(fragment_ring(t, t.fragments[f]));
        Ring2 r;
        for (const Vec3& p : world.back()) {
            const Vec4 c = cam.clip(p);
            REQUIRE(c.w > 0);
            r.push_back(Vec2(cam.raster(c)));
        }
        if (signed_area(r) < 0) std::reverse(r.begin(), r.end());
        screen.push_back(r);
    }
    size_t tested = 0;
    for (size_t a = 0; a < order.size(); ++a)
        for (size_t b = a + 1; b < order.size(); ++b) {
            const Ring2 overlap = clip_convex(screen[a], screen[b]);
            if (overlap.size() < 3 || std::abs(signed_area(overlap)) < 1e-3) continue;
            Vec2 c(0);
            for (const Vec2& p : overlap) c += p;
            c /= double(overlap.size());
            const double da = ray_depth(cam, c, world[a]), db = ray_depth(cam, c, world[b]);
            INFO("fragments " << order[a] << " (facet " << t.fragments[order[a]].facet << ") then " << order[b]
                              << " (facet " << t.fragments[order[b]].facet << ") at " << c.x << "," << c.y);
            CHECK(da >= db - 1e-9 * std::abs(db));  // drawn first = farther
            ++tested;
        }
    return tested;
}

SampleImage bsp_image(const BspTree& t, const Scene& sc, const Camera& cam, int threads = 0) {
    RenderContext sh(sc, cam, ShadingMode::phong);
    Stats st;
    return render_bsp(t, sh, st, threads);
}
SampleImage zb_image(const Scene& sc, const Camera& cam) {
    RenderContext sh(sc, cam, ShadingMode::phong);
    Stats st;
    return render_zbuffer(sh, st, 1);
}

// Samples where the ids differ and the difference is not an exact depth tie (core/depth_tie.hpp,
// on the projected scene both renderers share).
size_t untied_mismatches(const Scene& sc, const Camera& cam, const SampleImage& a, const SampleImage& b) {
    const RenderContext sh(sc, cam, ShadingMode::phong);
    const ProjectedScene proj = project_scene(sh);
    const DepthTieRule rule(sc, proj);
    size_t bad = 0;
    for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
            const size_t s = size_t(j) * cam.width + i;
            if (a.id[s] == b.id[s]) continue;
            const SampleTruth truth = rule.classify(i, j, a.id[s], b.id[s]);
            if (truth.tie()) continue;
            UNSCOPED_INFO("sample " << i << "," << j << ": bsp " << a.id[s] << " zbuffer " << b.id[s] << " ("
                                    << truth.str() << ", a = bsp)");
            ++bad;
        }
    return bad;
}

size_t compare_with_zbuffer(const Scene& sc, const Camera& cam, const std::string& h = "minsplit:5") {
    const BspTree t = bsp_of(sc, h);
    return untied_mismatches(sc, cam, bsp_image(t, sc, cam), zb_image(sc, cam));
}

// Three long triangles overlapping each other in a cycle (no depth order of whole facets exists).
void add_cycle(Scene& sc, Vec3 c, double s) {
    const int id = int(sc.facets.size());
    for (int k = 0; k < 3; ++k) {
        const double a = 2 * M_PI * k / 3;
        const Vec3 u(std::cos(a), std::sin(a), 0), v(-std::sin(a), std::cos(a), 0);
        const Vec3 p = c + s * (-1.0 * u + 0.3 * v) + Vec3(0, 0, 0.2 * s), q = c + s * (1.2 * u + 0.3 * v) - Vec3(0, 0, 0.2 * s);
        sc.facets.push_back(triangle(id + k, p, q, c + s * (0.1 * u + 0.6 * v)));
    }
}

}  // namespace

TEST_CASE("back-to-front order agrees with depth on every overlapping pair", "[bsp][order]") {
    for (unsigned seed = 1; seed <= 5; ++seed) {
        Scene sc = random_triangles(24, seed);
        add_cycle(sc, {0.2, -0.1, 0.3}, 0.9);
        for (const char* h : {"first", "minsplit:5", "balanced:3"}) {
            const BspTree t = bsp_of(sc, h, seed);
            for (bool ortho : {false, true})
                for (Vec3 eye : {Vec3(0.4, 0.5, 5), Vec3(-3, 2, -3.5), Vec3(4, -1, 1)}) {
                    INFO("seed " << seed << " " << h << " ortho " << ortho << " eye " << to_string(eye));
                    const Camera cam = camera(sc, 120, 100, eye, {0, 0, 0}, ortho);
                    CHECK(check_order(t, cam) > 20);
                }
        }
    }
}

TEST_CASE("front-to-back is the reverse of back-to-front; the visitor sees facet and ring", "[bsp][order]") {
    const Scene sc = random_triangles(30, 11);
    const BspTree t = bsp_of(sc);
    const BspView v = BspView::of(camera(sc, 64, 64, {1, 2, 4}));
    std::vector<uint32_t> b2f = bsp_order(t, v, BspOrder::back_to_front), f2b = bsp_order(t, v, BspOrder::front_to_back);
    std::reverse(f2b.begin(), f2b.end());
    // Equal up to the order of fragments within one node (coplanar: never overlapping in depth).
    REQUIRE(b2f.size() == f2b.size());
    for (size_t i = 0; i < b2f.size(); ++i) CHECK(t.fragments[b2f[i]].node == t.fragments[f2b[i]].node);
    size_t n = 0;
    traverse_bsp(t, v, BspOrder::front_to_back, [&](const BspFragment& f) {
        CHECK(f.facet >= 0);
        CHECK(fragment_ring(t, f).size() >= 3);
        ++n;
    });
    CHECK(n == t.fragments.size());
}

TEST_CASE("bsp ids equal z-buffer ids except depth ties: random scenes", "[bsp][zbuffer]") {
    for (unsigned seed = 1; seed <= 6; ++seed) {
        Scene sc = random_triangles(40, seed);
        add_cycle(sc, {0, 0, 0.5}, 0.8);
        for (bool ortho : {false, true}) {
            INFO("seed " << seed << " ortho " << ortho);
            CHECK(compare_with_zbuffer(sc, camera(sc, 96, 80, {0.7 * seed - 2, 0.5, 3.5}, {0, 0, 0}, ortho)) == 0);
        }
    }
}

TEST_CASE("bsp ids equal z-buffer ids on a closed mesh, from outside and inside", "[bsp][zbuffer]") {
    Scene sc = sphere(20);
    const Scene inner = sphere(9, 0.4, {0.2, 0.1, 0.3});
    for (Facet f : inner.facets) {
        f.id = int(sc.facets.size());
        sc.facets.push_back(f);
    }
    for (const char* h : {"minsplit:5", "balanced:5", "random"}) {
        INFO(h);
        CHECK(compare_with_zbuffer(sc, camera(sc, 128, 128, {0.3, 0.4, 3}), h) == 0);
        CHECK(compare_with_zbuffer(sc, camera(sc, 128, 128, {0.1, -0.2, 0.8}, {0.2, 0.1, 0.3}), h) == 0);
    }
}

TEST_CASE("transparent facets composite in painter's order like the z-buffer's per-sample sort", "[bsp][transparency]") {
    Scene sc;
    sc.materials.push_back(Material{});
    sc.materials.back().kt = 0.4;
    sc.materials.back().color = {0.2, 0.9, 0.3};
    for (int k = 0; k < 4; ++k) {
        const double z = 0.4 * k - 0.6;
        sc.facets.push_back(polygon(k, {{{-1 + 0.2 * k, -1, z}, {1, -1 + 0.1 * k, z + 0.1}, {0.2 * k, 1, z - 0.05}}}));
        sc.facets.back().material = k % 2;
    }
    const Camera cam = camera(sc, 64, 64, {0.2, 0.3, 4});
    const BspTree t = bsp_of(sc);
    const SampleImage a = bsp_image(t, sc, cam), b = zb_image(sc, cam);
    double worst = 0;
    for (size_t s = 0; s < a.color.size(); ++s)
        if (a.id[s] == b.id[s]) worst = std::max(worst, glm::length(a.color[s] - b.color[s]));
    CHECK(untied_mismatches(sc, cam, a, b) == 0);
    CHECK(worst < 1e-9);
}

TEST_CASE("bsp output does not depend on the thread count", "[bsp][threads]") {
    const Scene sc = random_triangles(80, 5);
    const Camera cam = camera(sc, 100, 90, {1, 1, 4});
    const BspTree t = bsp_of(sc);
    const SampleImage a = bsp_image(t, sc, cam, 1), b = bsp_image(t, sc, cam, 2), c = bsp_image(t, sc, cam, 0);
    CHECK(a.id == b.id);
    CHECK(a.color == b.color);
    CHECK(a.id == c.id);
    CHECK(a.color == c.color);
}

TEST_CASE("degenerate scenes render like the z-buffer", "[bsp][degenerate]") {
    SECTION("all facets coplanar (overlaps are exact ties)") {
        Scene sc;
        std::mt19937 rng(4);
        std::uniform_real_distribution<double> u(-1, 1);
        for (int i = 0; i < 40; ++i) sc.facets.push_back(triangle(i, {u(rng), u(rng), 0}, {u(rng), u(rng), 0}, {u(rng), u(rng), 0}));
        const BspTree t = bsp_of(sc);
        CHECK(t.nodes.size() == 1);
        CHECK(t.fragments.size() == 40 - t.stats.zero_area);
        const Camera cam = camera(sc, 80, 80, {0.3, 0.2, 3});
        const SampleImage a = bsp_image(t, sc, cam), b = zb_image(sc, cam);
        CHECK(a.cover == b.cover);
        CHECK(untied_mismatches(sc, cam, a, b) == 0);
    }
    SECTION("duplicated facets") {
        Scene sc = random_triangles(20, 8);
        for (int i = 0; i < 20; ++i) {
            Facet f = sc.facets[i];
            f.id = 20 + i;
            if (i % 2) std::reverse(f.rings[0].begin(), f.rings[0].end());
            sc.facets.push_back(f);
        }
        CHECK(compare_with_zbuffer(sc, camera(sc, 90, 90, {0.5, 0.8, 3.5})) == 0);
    }
    SECTION("the eye on a partition plane") {
        Scene sc = random_triangles(20, 9);
        sc.facets.push_back(triangle(20, {-2, 0.1, -2}, {2, 0.1, -2}, {0, 0.1, 2}));  // plane y = 0.1
        const Vec3 eye(0.3, 0.1, 4);
        const BspTree t = bsp_of(sc, "first");
        const Camera cam = camera(sc, 90, 90, eye);
        CHECK(check_order(t, cam) > 10);
        CHECK(untied_mismatches(sc, cam, bsp_image(t, sc, cam), zb_image(sc, cam)) == 0);
        // Also the eye on the plane of a facet that is not the root.
        const Facet& f = sc.facets[3];
        const Vec3 e2 = f.rings[0][0] + 3.0 * (f.rings[0][1] - f.rings[0][0]) + 2.0 * (f.rings[0][2] - f.rings[0][0]);
        const Camera cam2 = camera(sc, 90, 90, e2);
        CHECK(untied_mismatches(sc, cam2, bsp_image(t, sc, cam2), zb_image(sc, cam2)) == 0);
    }
    SECTION("slivers and T-junctions") {
        Scene sc;
        sc.facets.push_back(triangle(0, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
        sc.facets.push_back(triangle(1, {-1, -1, 0}, {0, -1, 0}, {-0.5, -2, 0.1}));  // T-junction at (0,-1,0)
        sc.facets.push_back(triangle(2, {0, -1, 0}, {1, -1, 0}, {0.5, -2, 0.1}));
        sc.facets.push_back(triangle(3, {-1, 0.3, -0.5}, {1, 0.3 + 1e-9, 0.5}, {1, 0.3, 0.5}));  // sliver piercing 0
        sc.facets.push_back(triangle(4, {-0.9, -1.5, -0.4}, {0.9, 0.8, 0.45}, {0.9, 0.8 + 1e-12, 0.45}));
        const BspTree t = bsp_of(sc, "first");
        CHECK(t.stats.splits > 0);
        CHECK(compare_with_zbuffer(sc, camera(sc, 100, 100, {0.2, 0.3, 3}), "first") == 0);
        CHECK(compare_with_zbuffer(sc, camera(sc, 100, 100, {0.2, 0.3, 3})) == 0);
    }
    SECTION("coordinates of magnitude 1e12 and 1e-12") {
        for (double scale : {1e12, 1e-12}) {
            Scene sc = random_triangles(30, 12);
            for (Facet& f : sc.facets)
                for (Vec3& p : f.rings[0]) p = p * scale + Vec3(3 * scale, 0, 0);
            INFO("scale " << scale);
            const BspTree t = bsp_of(sc);
            CHECK(t.stats.splits > 0);
            const Camera cam = camera(sc, 90, 90, scale * Vec3(3.4, 0.5, 4), scale * Vec3(3, 0, 0));
            CHECK(check_order(t, cam) > 10);
            CHECK(untied_mismatches(sc, cam, bsp_image(t, sc, cam), zb_image(sc, cam)) == 0);
        }
    }
    SECTION("a non-manifold fan: many facets sharing one edge") {
        Scene sc;
        for (int k = 0; k < 24; ++k) {
            const double a = 2 * M_PI * k / 24 + 0.05;
            sc.facets.push_back(triangle(k, {0, -1, 0}, {0, 1, 0}, {std::cos(a), 0.3 * std::sin(3.0 * a), std::sin(a)}));
        }
        CHECK(compare_with_zbuffer(sc, camera(sc, 100, 100, {0.5, 1.2, 3})) == 0);
        CHECK(compare_with_zbuffer(sc, camera(sc, 100, 100, {0.5, 1.2, 3}), "first") == 0);
    }
}

TEST_CASE("the shared degenerate scenes render like the z-buffer", "[bsp][degenerate]") {
    // tests/degenerate_scenes.hpp, with the cameras the scanline and exact tests use.
    const Scene t = degenerate::coplanar_and_t_junction();
    CHECK(compare_with_zbuffer(t, degenerate::grid_camera(t)) == 0);
    CHECK(compare_with_zbuffer(t, degenerate::grid_camera(t), "first") == 0);
    const Scene c = degenerate::cyclic_slabs();
    CHECK(compare_with_zbuffer(c, degenerate::grid_camera(c)) == 0);
    CHECK(compare_with_zbuffer(c, scantest::camera_for(c, 200, 200)) == 0);
    const Scene e = degenerate::eye_plane_scene();
    CHECK(compare_with_zbuffer(e, degenerate::eye_plane_camera(e, 200, 150)) == 0);
}
