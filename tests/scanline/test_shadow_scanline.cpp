// The shadow counter inside the scanline (scanline/shadow_count.hpp): shadow polygons as invisible
// polygons of the edge table and active edge list, counted along their spans. Checked sample by
// sample against the generic counter (Shadows::classify on the scanline's own winners and depths:
// the hand-made TestShadows, and shadowvol's VolumeShadows when it is built), against the ray-cast
// occlusion oracle away from shadow edges, and for having no effect on visibility.
#include "shadow_split_testing.hpp"

#include "core/zbuffer.hpp"
#include "scanline/scanline.hpp"
#include "shadowvol/shadowvol.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::shadowtest;

namespace {

Camera make_cam(const Scene& sc, int w, int h, Vec3 eye, Vec3 target) {
    CameraSpec s;
    s.eye = eye;
    s.target = target;
    s.width = w;
    s.height = h;
    s.fov_deg = 50;
    return *make_camera(s, sc.bounds());
}

// Scanline masks against classify() on the same winners and depths: must be equal everywhere
// (both evaluate core fill's depths over the same row blocks). Returns the shadowed samples.
size_t compare_with_classify(RenderContext& ctx, const ShadowsPtr& shp, ScanlineMode mode) {
    ctx.set_shadows(shp);
    const Shadows& sh = *shp;
    Stats st;
    const ScanlineSamples s = scanline_samples(ctx, st, mode, 2);
    REQUIRE(s.shadow.size() == s.winner.size());
    std::vector<uint32_t> mask;
    sh.classify(ctx, s.proj, s.winner, s.depth, mask, st, 3);
    size_t differ = 0, dark = 0;
    for (size_t k = 0; k < mask.size(); ++k) {
        differ += mask[k] != s.shadow[k];
        dark += s.shadow[k] != 0;
    }
    CHECK(differ == 0);
    CHECK(st["scanline"]["shadow_spans"].get<size_t>() > 0);
    return dark;
}

}  // namespace

TEST_CASE("scanline shadow counter equals the generic counter at every sample", "[shadow][scanline]") {
    const World w = two_occluders();
    const Vec3 eyes[] = {{0.5, -4, 3.5}, {-3.5, 0.75, 1.5}, {-0.25, -0.25, 0.75}};
    for (const Vec3& eye : eyes) {
        const Camera cam = make_cam(w.scene, 96, 72, eye, {0.25, 0.25, 0.25});
        RenderContext ctx(w.scene, cam, ShadingMode::flat);
        const ShadowsPtr sh =
            std::make_shared<TestShadows>(cam, hand_polygons(w, cam), std::vector<int>{volumes_containing(w, cam.eye)});
        for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) {
            INFO("eye " << to_string(eye) << (mode == ScanlineMode::span ? " span" : " zbuf"));
            CHECK(compare_with_classify(ctx, sh, mode) > 50);
        }
    }
}

TEST_CASE("scanline shadow counter: same visibility as without shadows, masks agree with the ray cast",
          "[shadow][scanline]") {
    const World w = two_occluders();
    const int W = 64, H = 48;
    const Camera cam = make_cam(w.scene, W, H, {0.5, -4, 3.5}, {0, 0, 0.25});
    RenderContext ctx(w.scene, cam, ShadingMode::flat);
    Stats st;
    const ScanlineSamples plain = scanline_samples(ctx, st, ScanlineMode::span);
    CHECK(plain.shadow.empty());
    ctx.set_shadows(std::make_shared<TestShadows>(cam, hand_polygons(w, cam), std::vector<int>{0}));
    const ScanlineSamples s = scanline_samples(ctx, st, ScanlineMode::span);
    CHECK(s.winner == plain.winner);
    CHECK(s.depth == plain.depth);
    // The ray cast from the visible point at each sample centre: equal except at samples next to
    // a shadow edge (where the pixel's exact split has both lit and shadowed area).
    Stats st2;
    const VisibleMap split = split_by_shadow_polygons(scanline_exact_map(ctx, st2), ctx, *ctx.shadows(), st2);
    const std::vector<double> area = shadowed_area(split);
    size_t differ = 0, dark = 0;
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            const size_t k = size_t(j) * W + i;
            if (s.winner[k] < 0) continue;
            const Vec3 x = ctx.attr_at(s.winner[k], {i + 0.5, j + 0.5}).world;
            const bool want = occluded(w, x, s.winner[k]);
            dark += want;
            if (want == bool(s.shadow[k] & 1u)) continue;
            ++differ;
            const double a = area[k];
            INFO("sample " << i << "," << j << " shadowed area " << a);
            CHECK((a > 0 && a < 1));  // only where a shadow edge crosses the pixel
        }
    CHECK(dark > 100);
    CHECK(differ < 10);
    // Shading honours the mask: the scanline's image has the shadow layer of light 0.
    Stats st3;
    const SampleImage img = render_scanline(ctx, st3, ScanlineMode::span);
    REQUIRE(img.shadow.size() == s.shadow.size());
    for (size_t k = 0; k < s.shadow.size(); ++k) CHECK(img.shadow[k] == ((s.shadow[k] & 1u) ? 1.f : 0.f));
}

TEST_CASE("scanline shadow counter equals make_shadows' classify on real volumes", "[shadow][scanline]") {
    // A closed sphere (silhouette volumes) and an open terrain-like pair of quads over a ground,
    // two lights: every sample's mask equals VolumeShadows::classify on the same winners/depths.
    Scene sc = gen::uv_sphere(12, 0.5, {0, 0, 0.75});
    auto quad = [&](Ring3 r) {
        Facet f;
        f.id = int(sc.facets.size());
        f.rings = {r};
        sc.facets.push_back(f);
    };
    quad({{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}});
    quad({{0.75, -1, 0.5}, {1.5, -1, 0.5}, {1.5, -0.25, 0.75}, {0.75, -0.25, 0.75}});
    Light a, b;
    a.position = {0.5, 0.25, 3};
    b.position = {-1.5, 1, 2.5};
    sc.lights = {a, b};
    for (const Vec3& eye : {Vec3(0.5, -4, 3), Vec3(-3, -2, 1.25)}) {
        const Camera cam = make_cam(sc, 120, 90, eye, {0, 0, 0.25});
        RenderContext ctx(sc, cam, ShadingMode::flat);
        Stats stats;
        ShadowOptions opt;
        opt.method = ShadowMethod::volume;
        auto sh = make_shadows(ctx, opt, stats);
        REQUIRE(sh.ok());
        for (ScanlineMode mode : {ScanlineMode::span, ScanlineMode::zbuf}) CHECK(compare_with_classify(ctx, *sh, mode) > 100);
    }
}
