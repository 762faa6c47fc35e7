// The depth sort (--algo depthsort, Newell, Newell & Sancha) against the z-buffer, sample by
// sample at the pixel centres (a disagreement is forgiven only at an exact depth tie,
// core/depth_tie.hpp): random concave facets with holes piercing each other (cut by each other's
// planes), cyclic triples (swapped, marked, then cut), a chain of moves, the shared degenerate
// scenes, piercing quads, a closed torus, transparency and volume shadows.
#include "bsp/depthsort.hpp"
#include "bsp/internal/view_depth.hpp"
#include "degenerate_scenes.hpp"
#include "scanline_testing.hpp"
#include "shadowvol/shadowvol.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::scantest;

namespace {

// Compares with the z-buffer; returns the depth sort's statistics.
Stats check_scene(const Scene& scene, const Camera& cam, ShadingMode shading = ShadingMode::flat) {
    const DepthSortInput in = prepare_depthsort(scene).value();
    Stats st;
    const RenderContext ctx(scene, cam, shading);
    const Comparison c = compare_with_zbuffer(
        ctx, [&](const RenderContext& x, Stats& s) { return render_depthsort(in, x, s); }, "depthsort");
    INFO("covered " << c.covered << " mismatches " << c.mismatches << " ties " << c.ties << " first: " << c.first);
    CHECK(c.covered > 0);
    CHECK(c.mismatches == c.ties);
    // Flat shading is constant per facet; Phong and Gouraud interpolate over the cut fragments,
    // whose rounding differs from the whole facet's.
    if (shading == ShadingMode::flat) CHECK(c.colour_diffs == 0);
    render_depthsort(in, ctx, st);
    CHECK(st["depthsort"]["unresolved"] == 0);
    return st["depthsort"];
}

SampleImage render(const Scene& scene, const Camera& cam, int threads = 0) {
    const DepthSortInput in = prepare_depthsort(scene).value();
    const RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    return render_depthsort(in, ctx, st, threads);
}

}  // namespace

TEST_CASE("depth sort: random concave facets with holes, piercing each other", "[depthsort]") {
    long long splits = 0;
    for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
        const Scene s = random_scene(seed, 14, 3);
        splits += check_scene(s, camera_for(s, 160, 120))["splits"].get<long long>();
        splits += check_scene(s, camera_for(s, 131, 77, true))["splits"].get<long long>();
    }
    CHECK(splits > 0);  // interpenetrating facets are cut
    const Scene s = random_scene(9, 10, 2);
    check_scene(s, camera_for(s, 120, 90), ShadingMode::phong);
}

TEST_CASE("depth sort: cyclic overlaps are swapped, found cyclic and cut", "[depthsort]") {
    // Three slabs each over the next, steep enough that each one's plane cuts the others: the
    // first pair that fails every test is cut at once.
    const Scene s = degenerate::cyclic_slabs();
    for (const Camera& cam : {degenerate::grid_camera(s), camera_for(s, 200, 200)})
        CHECK(check_scene(s, cam)["splits"].get<long long>() > 0);
    CHECK(degenerate::slabs_seen_cyclically(s, [&](const Scene& x) { return render(x, degenerate::grid_camera(s)); }));
    // Five concave stars (triangulated into 13 pieces) whose pieces overlap cyclically with one
    // plane of a pair not cutting the other: moved to the head, marked, met again, then cut.
    const Scene r = random_scene(142, 5, 0);
    const Stats st = check_scene(r, camera_for(r, 100, 100));
    CHECK(st["swaps"].get<long long>() > 0);
    CHECK(st["cycles"].get<long long>() > 0);
    CHECK(st["splits"].get<long long>() > 0);
}

TEST_CASE("depth sort: the scan after moves tests every moved fragment", "[depthsort]") {
    // Sorted farthest first: a long tilted A, B, D, C. A overlaps C in front of it: C moves to the
    // head. C lies over D: D moves to the head. D's depths are all beyond C's, yet B (sorted
    // before D, behind D where they overlap) must still be drawn first: the moved fragments are in
    // no depth order, so the depth-extent test must not end the scan at C.
    Scene s;
    s.facets.push_back(planar_facet(0, {{{-2.5, 0.5}, {6, 1}, {-2.5, 1.5}}}, -0.125, 0, -1.3125));  // A
    s.facets.push_back(degenerate::rect(1, -4, -4, -3, -2, -1.75));                                 // B
    s.facets.push_back(degenerate::rect(2, -4, 0, -2, 2, -1.25));                                   // C
    s.facets.push_back(degenerate::rect(3, -4, -3, -3, 1, -1.5));                                   // D
    const Camera cam = degenerate::grid_camera(s);
    const Stats st = check_scene(s, cam);
    CHECK(st["swaps"].get<long long>() >= 3);
    CHECK(st["splits"].get<long long>() == 0);
    const SampleImage img = render(s, cam);
    size_t d_over_b = 0;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
            const double x = (i + 0.5) / 4 - 8, y = 8 - (j + 0.5) / 4;
            if (x > -4 && x < -3 && y > -3 && y < -2) d_over_b += img.id[j * 64 + i] == 3;
        }
    CHECK(d_over_b == 16);
}

TEST_CASE("depth sort: view depths are bounded rigorously and compared exactly", "[depthsort]") {
    // Test 1 and the sort key use these bounds; points a few ulps apart in depth are compared
    // exactly (a shared vertex at the nearest depth of one fragment and the farthest of another).
    const Scene s = random_scene(3, 4, 0);
    const Camera cam = camera_for(s, 64, 48);
    const bsp::ViewDepth d(cam);
    using Q = CGAL::Gmpq;
    auto exact = [&](const Vec3& p) { return Q(d.a) * Q(p.x) + Q(d.b) * Q(p.y) + Q(d.c) * Q(p.z) + Q(d.t); };
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int k = 0; k < 2000; ++k) {
        const Vec3 p{u(g), u(g), u(g)};
        Vec3 q = p;
        q[k % 3] = std::nextafter(q[k % 3], k % 2 ? 10.0 : -10.0);  // one ulp away
        double lo = INFINITY, hi = -INFINITY;
        d.range(p, lo, hi);
        CHECK(Q(lo) <= exact(p));
        CHECK(exact(p) <= Q(hi));
        const bsp::VertexFilter box{p, Vec3(1e-9, 2e-9, 0)};
        double blo = INFINITY, bhi = -INFINITY;
        d.range(box, blo, bhi);
        CHECK(Q(blo) <= exact(p) - Q(std::fabs(d.a)) * Q(1e-9) - Q(std::fabs(d.b)) * Q(2e-9));
        CHECK(exact(p) + Q(std::fabs(d.a)) * Q(1e-9) + Q(std::fabs(d.b)) * Q(2e-9) <= Q(bhi));
        CHECK(d.compare(p, q) == CGAL::sign(exact(p) - exact(q)));
        CHECK(d.compare(p, p) == 0);
    }
}

TEST_CASE("depth sort: degenerate scenes", "[depthsort][degenerate]") {
    {
        const Scene s = degenerate::zero_area_scene();
        const Camera cam = degenerate::grid_camera(s);
        check_scene(s, cam);
        CHECK(degenerate::square_pixels(render(s, cam)) == 40 * 40);
    }
    {
        const Scene s = degenerate::duplicated(random_scene(7, 6, 2));
        check_scene(s, camera_for(s, 160, 120));
    }
    {
        const Scene s = degenerate::coplanar_and_t_junction();
        const Camera cam = degenerate::grid_camera(s);
        check_scene(s, cam);
        CHECK(degenerate::t_junction_gaps(render(s, cam)) == 0);
    }
    {
        const Scene s = degenerate::eye_plane_scene();
        check_scene(s, degenerate::eye_plane_camera(s, 160, 120));
    }
}

TEST_CASE("depth sort: piercing quads, holey concave facets and a closed torus", "[depthsort]") {
    const Scene p = gen::piercing_quads(4);
    CHECK(check_scene(p, camera_for(p, 150, 110))["splits"].get<long long>() > 0);
    const Scene h = gen::holey_facets(3);
    check_scene(h, camera_for(h, 150, 110));
    check_scene(h, camera_for(h, 90, 90, true));
    const Scene t = torus(16, 10);
    check_scene(t, camera_for(t, 160, 120));
}

TEST_CASE("depth sort: transparent facets composite in depth order", "[depthsort]") {
    Scene s = random_scene(11, 12, 2);
    Material glass;
    glass.kt = 0.4;
    s.materials.push_back(glass);
    for (size_t f = 0; f < s.facets.size(); f += 3) s.facets[f].material = 1;
    // Ids (the nearest facet, transparent or not) as the z-buffer's; colours are composited in
    // the sorted order, which may differ from the z-buffer's per-sample order only at ties.
    const DepthSortInput in = prepare_depthsort(s).value();
    const Camera cam = camera_for(s, 140, 100);
    const RenderContext ctx(s, cam, ShadingMode::phong);
    const Comparison c = compare_with_zbuffer(
        ctx, [&](const RenderContext& x, Stats& st) { return render_depthsort(in, x, st); }, "depthsort");
    INFO(c.first);
    CHECK(c.mismatches == c.ties);
}

TEST_CASE("depth sort: volume shadows, the z-buffer's masks", "[depthsort][shadow]") {
    Scene sc = gen::uv_sphere(12, 0.5, {0, 0, 0.75});
    Facet ground;
    ground.id = int(sc.facets.size());
    ground.rings = {{{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}};
    sc.facets.push_back(ground);
    Light a;
    a.position = {0.5, 0.25, 3};
    sc.lights = {a};
    CameraSpec spec;
    spec.eye = {0.5, -4, 3};
    spec.target = {0, 0, 0.25};
    spec.up = {0, 0, 1};
    spec.width = 120;
    spec.height = 90;
    const Camera cam = make_camera(spec, sc.bounds()).value();
    RenderContext ctx(sc, cam, ShadingMode::flat);
    Stats stats;
    ShadowOptions opt;
    opt.method = ShadowMethod::volume;
    auto sh = make_shadows(ctx, opt, stats);
    REQUIRE(sh.ok());
    ctx.set_shadows(*sh);
    const DepthSortInput in = prepare_depthsort(sc).value();
    Stats st;
    const SampleImage z = render_zbuffer(ctx, st);
    const SampleImage d = render_depthsort(in, ctx, st);
    REQUIRE(d.shadow.size() == z.shadow.size());
    size_t shadowed = 0, mismatches = 0;
    for (size_t k = 0; k < z.id.size(); ++k) {
        if (z.id[k] != d.id[k]) {
            ++mismatches;
            continue;
        }
        CHECK(z.shadow[k] == d.shadow[k]);
        shadowed += z.shadow[k] > 0;
    }
    CHECK(mismatches == 0);
    CHECK(shadowed > 100);
}

TEST_CASE("depth sort: statistics add up and the output does not depend on the thread count", "[depthsort]") {
    const Scene s = random_scene(5, 20, 2);
    const Camera cam = camera_for(s, 150, 100);
    const DepthSortInput in = prepare_depthsort(s).value();
    const RenderContext ctx(s, cam, ShadingMode::flat);
    Stats a, b;
    const SampleImage one = render_depthsort(in, ctx, a, 1);
    const SampleImage all = render_depthsort(in, ctx, b, 0);
    CHECK(one.id == all.id);
    CHECK(one.color == all.color);
    CHECK(a["depthsort"] == b["depthsort"]);
    const Stats& d = a["depthsort"];
    long long passed = 0;
    for (const auto& [k, v] : d["passed"].items())
        if (k != "depth_extents") passed += v.get<long long>();
    CHECK(passed + d["failed_all"].get<long long>() == d["pairs_tested"].get<long long>());
    CHECK(d["fragments"].get<long long>() == d["pieces"].get<long long>() + 2 * d["splits"].get<long long>());
}
