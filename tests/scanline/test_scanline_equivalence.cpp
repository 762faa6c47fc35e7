// The scanline algorithm (both variants) against the z-buffer, id by id at every pixel centre:
// random scenes of concave facets with holes piercing each other, a closed mesh, a facet with
// 1,000 holes and a 10,000-vertex concave facet.
#include "scanline_testing.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::scantest;

namespace {

void check(const Comparison& c, ScanlineMode mode) {
    INFO("samples " << c.samples << " covered " << c.covered << " mismatches " << c.mismatches << " ties "
                    << c.ties << " first: " << c.first);
    CHECK(c.covered > 0);
    if (getenv("SCANTEST_VERBOSE")) printf("covered %zu mismatches %zu ties %zu\n", c.covered, c.mismatches, c.ties);
    CHECK(c.mismatches == c.ties);  // every disagreement is a depth tie
    CHECK(c.colour_diffs == 0);          // same visible facet, same colour (core's deferred shading)
    // The line z-buffer computes core fill's very depths: not even ties differ.
    if (mode == ScanlineMode::zbuf) CHECK(c.mismatches == 0);
}

}  // namespace

TEST_CASE("scanline equals the z-buffer on random concave facets with holes that pierce each other", "[scanline]") {
    for (uint64_t seed = 1; seed <= 12; ++seed) {
        const Scene scene = random_scene(seed, 8 + int(seed) * 3, 4);
        const Camera cam = camera_for(scene, 160 + int(seed) * 7, 120 + int(seed) * 5, seed % 3 == 0);
        for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
            INFO("seed " << seed << " mode " << (mode == ScanlineMode::span ? "span" : "zbuf"));
            check(compare(scene, cam, mode), mode);
        }
    }
}

TEST_CASE("scanline equals the z-buffer on a closed mesh, with Phong shading", "[scanline]") {
    const Scene scene = torus(48, 24, 1.0, 0.4);
    for (bool ortho : {false, true}) {
        const Camera cam = camera_for(scene, 256, 192, ortho);
        for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
            INFO("ortho " << ortho);
            check(compare(scene, cam, mode, ShadingMode::phong), mode);
        }
    }
}

TEST_CASE("the output does not depend on the thread count", "[scanline]") {
    const Scene scene = random_scene(99, 40, 3);
    const Camera cam = camera_for(scene, 200, 150);
    RenderContext ctx(scene, cam, ShadingMode::gouraud);
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
        Stats a, b;
        const SampleImage one = render_scanline(ctx, a, mode, 1);
        const SampleImage two = render_scanline(ctx, b, mode, 2);
        size_t covered = 0;
        for (int id : one.id) covered += id >= 0;
        CHECK(covered > 1000);
        CHECK(one.id == two.id);
        CHECK(one.color == two.color);
        CHECK(a["scanline"] == b["scanline"]);
    }
}

TEST_CASE("a facet with 1,000 holes, partly behind a piercing facet", "[scanline]") {
    Scene scene;
    std::vector<Ring2> rings{{{0, 0}, {50, 0}, {50, 40}, {0, 40}}};
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 25; ++j) {
            const double x = 0.5 + i * 1.25, y = 1 + j * 1.5;
            rings.push_back({{x, y}, {x, y + 0.75}, {x + 0.625, y + 0.75}, {x + 0.625, y}});  // clockwise
        }
    REQUIRE(rings.size() == 1001);
    scene.facets.push_back(planar_facet(0, rings, 0, 0, 0));
    scene.facets.push_back(planar_facet(1, {{{10, -5}, {40, -5}, {40, 45}, {10, 45}}}, 0.25, 0, -6));
    const Camera cam = camera_for(scene, 400, 320);
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
        Stats st;
        RenderContext ctx(scene, cam, ShadingMode::flat);
        const SampleImage img = render_scanline(ctx, st, mode);
        size_t hole = 0;
        for (int id : img.id) hole += id < 0;
        CHECK(hole > 1000);  // the background shows through the holes
        check(compare(scene, cam, mode), mode);
    }
}

TEST_CASE("a 10,000-vertex concave facet (a comb) pierced by another", "[scanline]") {
    Scene scene;
    Ring2 comb;
    const int teeth = 2500;  // 4 vertices per tooth
    for (int t = 0; t < teeth; ++t) {
        const double x = t * 0.016;
        comb.push_back({x, 0});
        comb.push_back({x, 10});
        comb.push_back({x + 0.008, 10});
        comb.push_back({x + 0.008, 1});
    }
    comb.push_back({teeth * 0.016, 0});  // closes the comb's base: 10,001 vertices
    REQUIRE(comb.size() >= 10000);
    scene.facets.push_back(planar_facet(0, {comb}, 0, 0.125, 0));
    scene.facets.push_back(planar_facet(1, {{{-1, 4}, {41, 4}, {41, 6}, {-1, 6}}}, 0.0, -0.25, 1.5));
    // (Kept small: core fill sorts the edges entering on one scanline by insertion, O(n^2) here.)
    const Camera cam = camera_for(scene, 640, 96);
    for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) check(compare(scene, cam, mode), mode);
}

TEST_CASE("transparent facets are composited as by the z-buffer", "[scanline]") {
    for (uint64_t seed = 21; seed <= 24; ++seed) {
        Scene scene = random_scene(seed, 16, 2);
        Material glass;
        glass.kt = 0.4;
        glass.color = {0.2, 0.5, 0.9};
        scene.materials.push_back(glass);
        for (size_t f = 0; f < scene.facets.size(); f += 3) scene.facets[f].material = 1;
        const Camera cam = camera_for(scene, 180, 140);
        for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
            INFO("seed " << seed);
            check(compare(scene, cam, mode, ShadingMode::gouraud), mode);
        }
    }
}

TEST_CASE("supersampled through core: ssaa and bartlett frames equal the z-buffer's", "[scanline]") {
    const Scene scene = random_scene(31, 20, 3);
    const Camera cam = camera_for(scene, 96, 72);
    for (const char* aa : {"ssaa:3", "bartlett:2"}) {
        RenderOptions opt;
        opt.aa = AntiAlias::parse(aa).value();
        opt.shading = ShadingMode::phong;
        const Frame z = render_samples(scene, cam, opt, [](const RenderContext& s, Stats& st) { return render_zbuffer(s, st); });
        const Frame l = render_samples(scene, cam, opt, [](const RenderContext& s, Stats& st) {
            return render_scanline(s, st, ScanlineMode::zbuf);
        });
        CHECK(z.color.data == l.color.data);
        CHECK(z.alpha.data == l.alpha.data);
        CHECK(z.ids.data == l.ids.data);
        const Frame c = render_samples(scene, cam, opt, [](const RenderContext& s, Stats& st) {
            return render_scanline(s, st, ScanlineMode::span);
        });
        CHECK(z.alpha.data == c.alpha.data);  // coverage is core fill's, sample for sample
        size_t differ = 0;
        for (size_t k = 0; k < z.ids.data.size(); ++k) differ += z.ids.data[k] != c.ids.data[k];
        CHECK(differ == 0);  // no depth tie in this scene
    }
}
