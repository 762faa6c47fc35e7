// The z-buffer reference: ids against the independent ray caster (up to exact depth ties),
// transparency, ties,
// supersampling filters and thread-count independence.
#include "support.hpp"

#include "core/depth_tie.hpp"
#include "core/raycast.hpp"
#include "core/zbuffer.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace avis;
using namespace avis::test;

namespace {
SampleImage zb(const Scene& sc, const Camera& cam, int threads = 0, ShadingMode m = ShadingMode::flat) {
    RenderContext sh(sc, cam, m);
    Stats st;
    return render_zbuffer(sh, st, threads);
}
SampleImage rc(const Scene& sc, const Camera& cam) {
    RenderContext sh(sc, cam, ShadingMode::flat);
    Stats st;
    return render_raycast(sh, st);
}
// Samples where the ids of a and b differ other than at an exact depth tie (core/depth_tie.hpp on
// the projected scene). The ray caster works in world space, independently of the projection:
// it can only disagree with the projected scene's truth within rounding of an edge or a
// piercing line, which no pixel centre of these scenes is.
size_t untied(const Scene& sc, const Camera& cam, const SampleImage& a, const SampleImage& b) {
    const RenderContext sh(sc, cam, ShadingMode::flat);
    const ProjectedScene proj = project_scene(sh);
    const DepthTieRule rule(sc, proj);
    size_t n = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const size_t k = size_t(y) * cam.width + x;
            if (a.id[k] == b.id[k]) continue;
            const SampleTruth t = rule.classify(x, y, a.id[k], b.id[k]);
            if (t.tie()) continue;
            UNSCOPED_INFO("sample " << x << "," << y << ": " << a.id[k] << " vs " << b.id[k] << " (" << t.str() << ")");
            ++n;
        }
    return n;
}
}  // namespace

TEST_CASE("z-buffer ids match a brute-force ray caster on random scenes", "[zbuffer]") {
    for (unsigned seed = 1; seed <= 6; ++seed) {
        const Scene sc = random_triangles(40, seed);
        for (bool ortho : {false, true}) {
            const Camera cam = camera(sc, 96, 80, {0.7 * seed - 2, 0.5, 3.5}, {0, 0, 0}, ortho);
            INFO("seed " << seed << " ortho " << ortho);
            CHECK(untied(sc, cam, zb(sc, cam), rc(sc, cam)) == 0);
        }
    }
}

TEST_CASE("z-buffer on a closed sphere: ids match the ray caster, no holes in the silhouette", "[zbuffer]") {
    const Scene sc = sphere(24);
    const Camera cam = camera(sc, 128, 128, {0.3, 0.4, 3});
    const SampleImage a = zb(sc, cam), b = rc(sc, cam);
    CHECK(untied(sc, cam, a, b) == 0);
    // Every sample whose ray passes well inside the silhouette is covered.
    const Vec3 c = cam.raster(cam.clip(Vec3(0)));
    size_t inside = 0;
    for (int j = 0; j < 128; ++j)
        for (int i = 0; i < 128; ++i) {
            if (glm::length(Vec2(i + 0.5, j + 0.5) - Vec2(c)) < 30) {
                ++inside;
                CHECK(a.id[size_t(j) * 128 + i] >= 0);
            }
        }
    CHECK(inside > 1000);
}

TEST_CASE("facets crossing the eye plane are clipped, never wrapped around", "[zbuffer][clip]") {
    Scene sc;
    // A large floor that passes under and behind the eye, and a wall in front.
    Facet floor;
    floor.id = 0;
    floor.rings = {{{-10, -1, -10}, {10, -1, -10}, {10, -1, 10}, {-10, -1, 10}}};
    sc.facets.push_back(floor);
    sc.facets.push_back(triangle(1, {-1, -1.5, -3}, {1, -1.5, -3}, {0, 1, 2}));  // pierces the eye plane
    CameraSpec s;
    s.eye = {0, 0, 0};
    s.target = {0, 0, -1};
    s.width = s.height = 64;
    const Camera cam = *make_camera(s, sc.bounds());
    const SampleImage a = zb(sc, cam), b = rc(sc, cam);
    CHECK(untied(sc, cam, a, b) == 0);
    // Nothing of the floor may appear in the upper half of the image (it lies below the eye).
    for (int j = 0; j < 31; ++j)
        for (int i = 0; i < 64; ++i) CHECK(a.id[size_t(j) * 64 + i] != 0);
}

TEST_CASE("transparent facets composite I = Kt Ir + (1 - Kt) I_behind, in depth order", "[zbuffer][transparency]") {
    Scene sc;
    Material glass;
    glass.color = {0.2, 0.4, 0.9};
    glass.kt = 0.4;
    Material red;
    red.color = {0.9, 0.1, 0.1};
    red.kt = 0.7;
    sc.materials = {Material{}, glass, red};
    Facet back;
    back.id = 0;
    back.rings = {{{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}}};
    sc.facets.push_back(back);
    // The nearer transparent facet comes first in the scene: order must come from depth.
    Facet near = back, mid = back;
    near.id = 1;
    near.material = 2;
    for (Vec3& p : near.rings[0]) p.z = 0.5;
    mid.id = 2;
    mid.material = 1;
    for (Vec3& p : mid.rings[0]) p.z = 0;
    sc.facets.push_back(near);
    sc.facets.push_back(mid);
    const Camera cam = camera(sc, 32, 32, {0, 0, 4});
    RenderContext sh(sc, cam, ShadingMode::flat);
    Stats st;
    const SampleImage img = render_zbuffer(sh, st);
    const size_t k = 16 * 32 + 16;
    const Vec3 expect = 0.7 * sh.color(1, {}) + 0.3 * (0.4 * sh.color(2, {}) + 0.6 * sh.color(0, {}));
    CHECK(glm::length(img.color[k] - expect) < 1e-12);
    CHECK(img.id[k] == 1);  // the nearest facet, transparent or not
    CHECK(img.cover[k] == 1);
}

TEST_CASE("equal depths keep the facet first in the scene", "[zbuffer]") {
    Scene sc;
    sc.facets.push_back(triangle(0, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
    sc.facets.push_back(triangle(1, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
    const Camera cam = camera(sc, 32, 32, {0, 0, 3});
    const SampleImage img = zb(sc, cam);
    size_t covered = 0;
    for (int id : img.id) {
        CHECK(id != 1);
        covered += id == 0;
    }
    CHECK(covered > 100);
}

TEST_CASE("output does not depend on the thread count", "[zbuffer][threads]") {
    const Scene sc = random_triangles(60, 9);
    const Camera cam = camera(sc, 120, 90);
    const SampleImage a = zb(sc, cam, 1, ShadingMode::phong), b = zb(sc, cam, 2, ShadingMode::phong);
    CHECK(a.id == b.id);
    for (size_t k = 0; k < a.color.size(); ++k) REQUIRE(a.color[k] == b.color[k]);
}

TEST_CASE("supersampling: box and Bartlett weights, ids at the pixel centre", "[zbuffer][aa]") {
    Scene sc;
    sc.facets.push_back(triangle(0, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}));
    const Camera cam = camera(sc, 24, 24, {0, 0, 3});
    const SampleRenderer algo = [](const RenderContext& s, Stats& st) { return render_zbuffer(s, st); };
    RenderOptions one;
    const Frame f1 = render_samples(sc, cam, one, algo);
    for (int n : {2, 3, 4, 5}) {
        for (AAMode mode : {AAMode::ssaa, AAMode::bartlett}) {
            RenderOptions o;
            o.aa.mode = mode;
            o.aa.n = n;
            const Frame f = render_samples(sc, cam, o, algo);
            INFO("n=" << n << " mode " << int(mode));
            CHECK(f.ids.data == f1.ids.data);  // the pixel-centre sample, odd or even n
            for (float a : f.alpha.data) {
                CHECK(a >= 0);
                CHECK(a <= 1);
            }
        }
    }
    // Bartlett 3x3 weights are [1 2 1] x [1 2 1] / 16: check on one edge pixel by hand.
    RenderOptions b3;
    b3.aa = *AntiAlias::parse("bartlett:3");
    RenderOptions s3;
    s3.aa = *AntiAlias::parse("ssaa:3");
    const Frame fb = render_samples(sc, cam, b3, algo), fs = render_samples(sc, cam, s3, algo);
    const Camera c3 = cam.scaled(3);
    RenderContext sh(sc, c3, ShadingMode::phong);
    Stats st;
    const SampleImage s = render_zbuffer(sh, st);
    size_t checked = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            double wb = 0, ws = 0;
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i) {
                    const double c = s.cover[size_t(3 * y + j) * s.width + 3 * x + i];
                    wb += c * (i == 1 ? 2 : 1) * (j == 1 ? 2 : 1) / 16.0;
                    ws += c / 9.0;
                }
            CHECK(*fb.alpha.at(x, y) == Approx(wb).margin(1e-6));
            CHECK(*fs.alpha.at(x, y) == Approx(ws).margin(1e-6));
            checked += wb > 0 && wb < 1;
        }
    CHECK(checked > 10);
}

TEST_CASE("antialiasing modes (--aa) parse", "[aa]") {
    CHECK(AntiAlias::parse("none")->mode == AAMode::none);
    CHECK(AntiAlias::parse("exact")->mode == AAMode::exact);
    CHECK(AntiAlias::parse("ssaa:4")->n == 4);
    CHECK(AntiAlias::parse("bartlett:5")->mode == AAMode::bartlett);
    for (const char* bad : {"", "ssaa", "ssaa:", "ssaa:0", "ssaa:17", "ssaa:3x", "box:2", "bartlett:-1"})
        CHECK_FALSE(AntiAlias::parse(bad).ok());
}

TEST_CASE("supersampling in bands of rows gives the pixels of the whole sample grid", "[zbuffer][aa]") {
    // Random triangles, every third one transparent, at a height whose last band is partial.
    Scene sc = random_triangles(80, 21);
    Material glass;
    glass.kt = 0.4;
    glass.color = {0.2, 0.6, 0.9};
    sc.materials.push_back(glass);
    for (size_t k = 0; k < sc.facets.size(); k += 3) sc.facets[k].material = 1;
    const Camera cam = camera(sc, 53, 70);
    int calls = 0;
    const SampleRenderer banded = [&](const RenderContext& c, Stats& st) {
        ++calls;
        return render_zbuffer(c, st);
    };
    // The same renderer on a context without bands: the whole grid at once.
    const SampleRenderer whole = [](const RenderContext& c, Stats& st) {
        RenderContext all(c.scene(), c.camera(), c.mode());
        return render_zbuffer(all, st);
    };
    for (ShadingMode m : {ShadingMode::flat, ShadingMode::phong})
        for (const char* aa : {"ssaa:2", "ssaa:3", "bartlett:4", "ssaa:5"}) {
            RenderOptions o;
            o.shading = m;
            o.aa = *AntiAlias::parse(aa);
            calls = 0;
            const Frame a = render_samples(sc, cam, o, banded), b = render_samples(sc, cam, o, whole);
            INFO(aa << " shading " << int(m));
            CHECK(calls > 2);  // rendered in bands (plus the 1-spp ids pass for even n)
            CHECK(a.color.data == b.color.data);
            CHECK(a.alpha.data == b.alpha.data);
            CHECK(a.ids.data == b.ids.data);
        }
}

TEST_CASE("the compact projection: the full one's triangles, rows and lists; its facets projected again", "[zbuffer]") {
    // A camera inside the random triangles' box, so that some triangles are clipped (kept whole)
    // and others are inside (compact).
    const Scene sc = random_triangles(60, 3);
    const Camera cam = camera(sc, 64, 48, {0.3, 0.4, 2.2}, {0.3, 0, 0}, false);
    const RenderContext ctx(sc, cam, ShadingMode::phong);
    const ProjectedScene full = project_scene(ctx), compact = project_scene(ctx, ProjectMode::compact);
    CHECK(full.opaque == compact.opaque);
    CHECK(full.transparent == compact.transparent);
    CHECK(full.ylo == compact.ylo);
    CHECK(full.yhi == compact.yhi);
    REQUIRE(full.tri.size() == compact.tri.size());
    int kept = 0, light = 0;
    for (int f : full.opaque) {
        for (int k = 0; k < 3; ++k) {
            const Vec3 a = full.tri[size_t(f) * 3 + k], b = compact.tri[size_t(f) * 3 + k];
            CHECK(((a.x == b.x && a.y == b.y && a.z == b.z) || (std::isnan(a.x) && std::isnan(b.x))));
        }
        CHECK(compact.facets[size_t(f)].id == full.facets[size_t(f)].id);
        if (!compact.facets[size_t(f)].rings.empty()) {
            ++kept;
            continue;
        }
        ++light;
        ScreenFacet again;
        REQUIRE(ctx.project(f, again));
        REQUIRE(again.rings.size() == full.facets[size_t(f)].rings.size());
        for (size_t v = 0; v < again.rings[0].size(); ++v) {
            const ScreenVertex &p = again.rings[0][v], &q = full.facets[size_t(f)].rings[0][v];
            CHECK((p.p == q.p && p.inv_w == q.inv_w && p.attr_w.normal == q.attr_w.normal && p.attr_w.world == q.attr_w.world));
        }
    }
    CHECK(kept > 0);
    CHECK(light > 0);
    // The z-buffer (compact, through its context) and the same pass over the full projection agree.
    const SampleImage img = zb(sc, cam, 1, ShadingMode::phong);
    std::vector<double> depth(size_t(cam.width) * cam.height, std::numeric_limits<double>::infinity());
    std::vector<int> winner(depth.size(), -1);
    for (int f : full.opaque)
        fill(full.facets[size_t(f)], cam.width, 0, cam.height, [&](int i, int j, double z, const Attr&) {
            const size_t k = size_t(j) * cam.width + i;
            if (z < depth[k]) depth[k] = z, winner[k] = f;
        }, false);
    for (size_t k = 0; k < winner.size(); ++k) CHECK(img.id[k] == (winner[k] < 0 ? -1 : full.facets[size_t(winner[k])].id));
}
