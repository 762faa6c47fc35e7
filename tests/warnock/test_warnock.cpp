// Warnock's area subdivision (--algo warnock) against the z-buffer, sample by sample at the pixel
// centres (a disagreement is forgiven only at an exact depth tie, core/depth_tie.hpp): random
// concave facets with holes piercing each other, the shared degenerate scenes, cyclic triples,
// piercing quads, a closed torus, transparency and volume shadows; the exact window categories
// and the replica of core/fill's samples it relies on.
#include "degenerate_scenes.hpp"
#include "scanline_testing.hpp"
#include "shadowvol/shadowvol.hpp"
#include "warnock/warnock.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::scantest;

namespace {

SampleRenderer warnock_renderer(int threads = 0) {
    return [threads](const RenderContext& c, Stats& st) { return render_warnock(c, st, threads); };
}

Comparison check_scene(const Scene& scene, const Camera& cam, ShadingMode shading = ShadingMode::flat) {
    const RenderContext ctx(scene, cam, shading);
    const Comparison c = compare_with_zbuffer(ctx, warnock_renderer(), "warnock");
    INFO("covered " << c.covered << " mismatches " << c.mismatches << " ties " << c.ties << " first: " << c.first);
    CHECK(c.covered > 0);
    CHECK(c.mismatches == c.ties);
    CHECK(c.colour_diffs == 0);
    return c;
}

SampleImage render(const Scene& scene, const Camera& cam, Stats* stats = nullptr, int threads = 0) {
    const RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    return render_warnock(ctx, stats ? *stats : st, threads);
}

}  // namespace

TEST_CASE("window categories are decided exactly", "[warnock]") {
    // A 10 x 10 square with a 4 x 4 hole, in raster space.
    ScreenFacet f;
    auto ring = [](std::initializer_list<Vec2> pts) {
        ScreenRing r;
        for (const Vec2& p : pts) {
            ScreenVertex v;
            v.p = Vec3(p, 0.5);
            r.push_back(v);
        }
        return r;
    };
    f.rings = {ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}}), ring({{3, 3}, {3, 7}, {7, 7}, {7, 3}})};
    const double box[4] = {0, 0, 10, 10};
    using warnock::Category;
    CHECK(warnock::classify(f, box, 1, 1, 2, 2) == Category::surrounding);
    CHECK(warnock::classify(f, box, 4, 4, 6, 6) == Category::disjoint);       // inside the hole
    CHECK(warnock::classify(f, box, 3, 3, 7, 7) == Category::intersecting);   // the hole's edges are on it
    CHECK(warnock::classify(f, box, 11, 0, 12, 1) == Category::disjoint);
    CHECK(warnock::classify(f, box, 10, 4, 12, 5) == Category::intersecting); // touches the right edge
    CHECK(warnock::classify(f, box, -1, -1, 11, 11) == Category::contained);
    CHECK(warnock::classify(f, box, 2, 2, 8, 8) == Category::intersecting);
    // A corner of the window exactly on the square's corner only: the closed sets meet.
    CHECK(warnock::classify(f, box, 10, 10, 11, 11) == Category::intersecting);
    // A window past the diagonal edge of a triangle, within its bounding box.
    ScreenFacet t;
    t.rings = {ring({{0, 0}, {8, 0}, {0, 8}})};
    const double tbox[4] = {0, 0, 8, 8};
    CHECK(warnock::classify(t, tbox, 5, 5, 6, 6) == Category::disjoint);
    CHECK(warnock::classify(t, tbox, 4, 4, 5, 5) == Category::intersecting);  // (4, 4) is on the edge
    CHECK(warnock::classify(t, tbox, 1, 1, 2, 2) == Category::surrounding);
}

TEST_CASE("fill_sample is core fill's coverage and depth, bit for bit", "[warnock]") {
    const Scene s = random_scene(3, 10, 3);
    const Camera cam = camera_for(s, 97, 61);
    const RenderContext ctx(s, cam, ShadingMode::flat);
    const ProjectedScene proj = project_scene(ctx);
    size_t covered = 0;
    for (int f : proj.opaque) {
        std::vector<double> z(size_t(cam.width) * cam.height, std::nan(""));
        parallel_rows(cam.height, 1, [&](int y0, int y1) {
            fill(proj.facets[f], cam.width, y0, y1, [&](int i, int j, double d, const Attr&) { z[size_t(j) * cam.width + i] = d; },
                 false);
        });
        for (int j = 0; j < cam.height; ++j)
            for (int i = 0; i < cam.width; ++i) {
                double d = 0;
                const bool in = warnock::fill_sample(proj.facets[f], cam.width, i, j, d);
                const double ref = z[size_t(j) * cam.width + i];
                REQUIRE(in == !std::isnan(ref));
                if (in) {
                    CHECK(d == ref);
                    ++covered;
                }
            }
    }
    CHECK(covered > 1000);
}

TEST_CASE("random concave facets with holes, piercing each other", "[warnock]") {
    for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
        const Scene s = random_scene(seed, 14, 3);
        check_scene(s, camera_for(s, 160, 120));
        check_scene(s, camera_for(s, 131, 77, true));
    }
    const Scene s = random_scene(9, 10, 2);
    check_scene(s, camera_for(s, 120, 90), ShadingMode::phong);
}

TEST_CASE("degenerate scenes: zero-area facets, duplicates, coplanar overlaps, T-junctions, the eye plane",
          "[warnock][degenerate]") {
    {
        const Scene s = degenerate::zero_area_scene();
        const Camera cam = degenerate::grid_camera(s);
        check_scene(s, cam);
        CHECK(degenerate::square_pixels(render(s, cam)) == 40 * 40);
    }
    {
        const Scene s = degenerate::duplicated(random_scene(7, 6, 2));
        const Camera cam = camera_for(s, 160, 120);
        check_scene(s, cam);
        for (int id : render(s, cam).id) CHECK((id == -1 || id % 2 == 0));  // the first of two duplicates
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

TEST_CASE("cyclic triples: three slabs each above the next", "[warnock]") {
    const Scene s = degenerate::cyclic_slabs();
    const Camera cam = degenerate::grid_camera(s);
    check_scene(s, cam);
    check_scene(s, camera_for(s, 200, 200));
    CHECK(degenerate::slabs_seen_cyclically(s, [&](const Scene& x) { return render(x, cam); }));
}

TEST_CASE("piercing quads, holey concave facets and a closed torus", "[warnock]") {
    const Scene p = gen::piercing_quads(4);
    check_scene(p, camera_for(p, 150, 110));
    const Scene h = gen::holey_facets(3);
    check_scene(h, camera_for(h, 150, 110));
    check_scene(h, camera_for(h, 90, 90, true));
    const Scene t = torus(16, 10);
    Stats st;
    check_scene(t, camera_for(t, 160, 120));
    render(t, camera_for(t, 160, 120), &st);
    // A closed mesh has no window with a single facet but many resolved by a surrounding facet.
    CHECK(st["warnock"]["windows_by_outcome"]["surrounding_in_front"].get<long long>() > 0);
}

TEST_CASE("transparent facets composite over the winners as with the z-buffer", "[warnock]") {
    Scene s = random_scene(11, 12, 2);
    Material glass;
    glass.kt = 0.4;
    s.materials.push_back(glass);
    for (size_t f = 0; f < s.facets.size(); f += 3) s.facets[f].material = 1;
    check_scene(s, camera_for(s, 140, 100), ShadingMode::phong);
}

TEST_CASE("volume shadows: the z-buffer's masks on the same winners", "[warnock][shadow]") {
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
    Stats st;
    const SampleImage z = render_zbuffer(ctx, st);
    const SampleImage w = render_warnock(ctx, st);
    REQUIRE(w.shadow.size() == z.shadow.size());
    size_t shadowed = 0, mismatches = 0;
    for (size_t k = 0; k < z.id.size(); ++k) {
        if (z.id[k] != w.id[k]) {
            ++mismatches;
            continue;
        }
        CHECK(z.shadow[k] == w.shadow[k]);
        CHECK(z.color[k] == w.color[k]);
        shadowed += z.shadow[k] > 0;
    }
    CHECK(mismatches == 0);
    CHECK(shadowed > 100);
}

TEST_CASE("statistics add up and the output does not depend on the thread count", "[warnock]") {
    const Scene s = random_scene(5, 20, 2);
    const Camera cam = camera_for(s, 150, 100);
    Stats a, b;
    const SampleImage one = render(s, cam, &a, 1);
    const SampleImage all = render(s, cam, &b, 0);
    CHECK(one.id == all.id);
    CHECK(one.color == all.color);
    CHECK(a["warnock"] == b["warnock"]);
    long long windows = 0, outcomes = 0;
    for (long long n : a["warnock"]["windows_by_depth"].get<std::vector<long long>>()) windows += n;
    for (const auto& [k, v] : a["warnock"]["windows_by_outcome"].items()) outcomes += v.get<long long>();
    CHECK(windows == a["warnock"]["windows"].get<long long>());
    CHECK(outcomes == windows);
    CHECK(a["warnock"]["windows_by_depth"][0] == 1);  // the whole raster
}
