// The counter's layers (shadowvol.hpp: shadow_count_images, `avis render --shadow-counts`) on a
// scene whose counts are known by construction, and their sum against the counter's shadow.
//
// Light L = (0, 10, 0). Occluder A: the square |x|, |z| <= 1 at y = 5; its volume below it holds
// the points with |x|, |z| < (10 - y) / 5. Occluder B: x in [-3.25, -2.75], |z| <= 0.25 at y = 2,
// whose volume holds -3.25 (10 - y) / 8 < x < -2.75 (10 - y) / 8 below it. Floor: |x|, |z| <= 40 at
// y = 0. Eye E = (0, 4, 0), inside A's volume only (C0 = 1), looking straight down (up -z, so the
// image's x is the world's x), 90 degrees, 64 x 64: the ray of pixel (i, 32) is
// E + s (a, -1, b), a = (i + 0.5 - 32) / 32, b = -1 / 64, and meets the floor at s = 4.
//   - It leaves A's volume through the plane x = (6 + s) / 5 at s = 6 / (5a - 1) when a > 0.2: in
//     front of the floor (facing away: back) when a > 0.5, behind it (hidden) when 0.2 < a < 0.5.
//   - Pixel 2 (a = -0.922): it leaves A's volume at s = 1.66 (back), enters B's through
//     x = -2.75 (6 + s) / 8 at s = 3.57 (facing the eye: front), meets the floor at x = -3.69 in B's
//     shadow and leaves B's volume behind it, at s = 4.73 (hidden).
// The floor's own volume is never counted on the floor, and its side planes
// |x| = 4 (10 - y) are never reached by these rays. A small triangle far below and out of view
// (its volume too) puts the far plane beyond y = -15: a polygon is counted inside the view volume only.
#include "shadow_testing.hpp"

#include "core/camera.hpp"
#include "core/render.hpp"
#include "shadowvol/shadowvol.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using avis::test::add;
using avis::test::point_light;
using avis::test::quad;

namespace {

Scene counts_scene() {
    Scene sc;
    add(sc, quad(0, {-40, 0, -40}, {-40, 0, 40}, {40, 0, 40}, {40, 0, -40}));
    add(sc, quad(0, {-1, 5, -1}, {-1, 5, 1}, {1, 5, 1}, {1, 5, -1}));
    add(sc, quad(0, {-3.25, 2, -0.25}, {-3.25, 2, 0.25}, {-2.75, 2, 0.25}, {-2.75, 2, -0.25}));
    Facet far;
    far.rings = {{{30, -20, 30}, {31, -20, 30}, {30, -20, 31}}};
    add(sc, far);
    sc.lights = {point_light({0, 10, 0})};
    return sc;
}

Camera counts_camera(const Scene& sc) {
    CameraSpec s;
    s.eye = {0, 4, 0};
    s.target = {0, 0, 0};
    s.up = {0, 0, -1};
    s.fov_deg = 90;
    s.width = 64;
    s.height = 64;
    return *make_camera(s, sc.bounds());
}

}  // namespace

TEST_CASE("shadow counts: C0, the polygons in front facing the eye and away, and those hidden behind", "[shadow][counts]") {
    const Scene sc = counts_scene();
    const Camera cam = counts_camera(sc);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    Stats st;
    auto img = shadow_count_images(ctx, 1, st);
    REQUIRE(img.ok());
    REQUIRE(img->counts.channels == 3);
    REQUIRE(img->hidden.channels == 1);
    auto at = [&](int i, int j) {
        const float* c = img->counts.at(i, j);
        return std::vector<int>{int(c[0]), int(c[1]), int(c[2]), int(img->hidden.at(i, j)[0])};
    };
    CHECK(at(32, 32) == std::vector<int>{1, 0, 0, 0});  // a = 0.016: in A's shadow, never leaves it
    CHECK(at(43, 32) == std::vector<int>{1, 0, 0, 1});  // a = 0.36: in A's shadow, leaves it behind the floor
    CHECK(at(56, 32) == std::vector<int>{1, 0, 1, 0});  // a = 0.77: leaves A's volume in front: lit
    CHECK(at(2, 32) == std::vector<int>{1, 1, 1, 1});   // leaves A, enters B, in B's shadow, leaves B behind

    // Every pixel: the eye is in A's volume only, and C0 + front - back > 0 is the counter's mask.
    ShadowOptions opt;
    opt.method = ShadowMethod::volume;
    auto sh = make_shadows(ctx, opt, st);
    REQUIRE(sh.ok());
    const test::Visible v = test::visible(ctx);
    std::vector<uint32_t> mask;
    (*sh)->classify(ctx, ctx.projected(), v.winner, v.depth, mask, st, 1);
    size_t shadowed = 0, lit = 0;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
            const std::vector<int> c = at(i, j);
            CHECK(c[0] == 1);
            const bool dark = c[0] + c[1] - c[2] > 0;
            CHECK(dark == bool(mask[size_t(j) * 64 + i] & 1u));
            (dark ? shadowed : lit) += 1;
        }
    CHECK(shadowed > 0);
    CHECK(lit > 0);
}
