// The exact shadow split (shadowvol/exact_split.hpp): the shadowed area of every pixel against an
// exact rational oracle (tests/shadow_split_testing.hpp), the split as a partition of each region
// (lit + shadowed = the region's area), and the supersampled ray-cast shadow mask converging to it.
#include "shadow_split_testing.hpp"

#include "bsp/bsp.hpp"
#include "scanline/scanline.hpp"
#include "shadowvol/exact_split.hpp"
#include "shadowvol/shadowvol.hpp"
#include "shadowvol/volume_shadows.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avis;
using namespace avis::shadowtest;

namespace {

Camera make_cam(const Scene& sc, int w, int h, Vec3 eye, Vec3 target, bool ortho = false) {
    CameraSpec s;
    s.eye = eye;
    s.target = target;
    s.width = w;
    s.height = h;
    s.ortho = ortho;
    s.fov_deg = 50;
    return *make_camera(s, sc.bounds());
}

struct Case {
    const char* name;
    Vec3 eye, target;
    bool ortho;
    int c0;  // volumes containing the eye, checked against the ray cast
};

// The split of the exact map, compared with the oracle pixel by pixel; returns the shadowed area.
double check_against_oracle(const World& w, const Case& c, int W, int H) {
    const Camera cam = make_cam(w.scene, W, H, c.eye, c.target, c.ortho);
    const RenderContext ctx(w.scene, cam, ShadingMode::flat);
    const std::vector<ShadowPolygon> polys = hand_polygons(w, cam);
    if (!c.ortho) REQUIRE(volumes_containing(w, cam.eye) == c.c0);
    const TestShadows sh(cam, polys, {c.c0});
    Stats stats;
    const VisibleMap map = scanline_exact_map(ctx, stats);
    const VisibleMap split = split_by_shadow_polygons(map, ctx, sh, stats, 2);
    const std::vector<double> got = shadowed_area(split);
    const std::vector<double> want = shadowed_area(ctx, polys, c.c0);
    double total = 0, worst = 0;
    size_t worst_pixel = 0;
    for (size_t p = 0; p < got.size(); ++p) {
        total += want[p];
        if (std::fabs(got[p] - want[p]) > worst) worst = std::fabs(got[p] - want[p]), worst_pixel = p;
    }
    INFO(c.name << ": worst pixel " << worst_pixel % W << "," << worst_pixel / W << " got " << got[worst_pixel]
                << " want " << want[worst_pixel]);
    CHECK(worst <= 1e-9);
    // A partition: per pixel and facet the same area as before the split.
    const auto before = facet_area(map), after = facet_area(split);
    REQUIRE(before.size() == after.size());
    for (const auto& [k, a] : before) CHECK(std::fabs(after.at(k) - a) <= 1e-12);
    CHECK(split.layers.size() == map.layers.size());
    return total;
}

}  // namespace

TEST_CASE("exact shadow split: shadowed area per pixel equals the rational oracle", "[shadow][split]") {
    const World w = two_occluders();
    const Case cases[] = {
        {"eye outside every volume", {0.5, -4, 3.5}, {0, 0, 0.25}, false, 0},
        {"eye low, from the side", {-3.5, 0.75, 1.5}, {0.25, 0, 0.5}, false, 0},
        {"eye inside one volume", {-0.25, -0.25, 0.75}, {0.75, 0.75, 0}, false, 1},
        {"parallel camera", {0.5, -4, 3.5}, {0, 0, 0.25}, true, 0},
    };
    for (const Case& c : cases) {
        SECTION(c.name) {
            const double shadowed = check_against_oracle(w, c, 24, 18);
            CHECK(shadowed > 1.0);  // the scene does have shadows in view
        }
    }
}

TEST_CASE("exact shadow split: overlapping volumes count 2 and the occluders shadow each other", "[shadow][split]") {
    // Occluder 2 below occluder 1 across the light: the ground sees C = 2 where both volumes
    // overlap, and occluder 2 is itself partly in the shadow of occluder 1.
    World w = two_occluders();
    w.scene.facets[2].rings[0] = {{-0.75, -0.5, 0.5}, {0.5, -0.25, 0.5}, {-0.25, 0.75, 0.5}};
    const Camera cam = make_cam(w.scene, 20, 16, {0.5, -4, 3.5}, {0, 0, 0.25});
    const RenderContext ctx(w.scene, cam, ShadingMode::flat);
    const std::vector<ShadowPolygon> polys = hand_polygons(w, cam);
    const TestShadows sh(cam, polys, {0});
    Stats stats;
    const VisibleMap split = split_by_shadow_polygons(scanline_exact_map(ctx, stats), ctx, sh, stats);
    const std::vector<double> got = shadowed_area(split), want = shadowed_area(ctx, polys, 0);
    double worst = 0, on2 = 0;
    for (size_t p = 0; p < got.size(); ++p) worst = std::max(worst, std::fabs(got[p] - want[p]));
    CHECK(worst <= 1e-9);
    for (size_t p = 0; p < split.pixel_count(); ++p)
        for (uint32_t r = split.begin(p); r < split.end(p); ++r)
            if (split.regions[r].facet == 2 && split.regions[r].shadow) on2 += split.area(p, split.regions[r]);
    CHECK(on2 > 0.5);
    // The occluders themselves are never shadowed by their own volume: facet 1 sees no shadow.
    for (const VisibleRegion& r : split.regions)
        if (r.facet == 1) CHECK(r.shadow == 0);
}

TEST_CASE("exact shadow split: regions are cut only where the mask changes", "[shadow][split]") {
    const World w = two_occluders();
    const Camera cam = make_cam(w.scene, 32, 24, {0.5, -4, 3.5}, {0, 0, 0.25});
    const RenderContext ctx(w.scene, cam, ShadingMode::flat);
    const TestShadows sh(cam, hand_polygons(w, cam), {0});
    Stats stats;
    const VisibleMap map = scanline_exact_map(ctx, stats);
    const VisibleMap split = split_by_shadow_polygons(map, ctx, sh, stats);
    // Every pixel whose regions were not cut keeps its regions (same count); a cut pixel holds both
    // a lit and a shadowed piece of one facet.
    size_t cut = 0;
    for (size_t p = 0; p < map.pixel_count(); ++p) {
        if (split.end(p) - split.begin(p) == map.end(p) - map.begin(p)) continue;
        ++cut;
        bool lit = false, dark = false;
        for (uint32_t r = split.begin(p); r < split.end(p); ++r) (split.regions[r].shadow ? dark : lit) = true;
        CHECK((lit && dark));
    }
    CHECK(cut > 0);
    CHECK(stats["shadow_split"]["regions_split"].get<size_t>() > 0);
    // Without polygons nothing changes but the masks (C0 = 1: all shadowed).
    const TestShadows none(cam, {}, {1});
    const VisibleMap all = split_by_shadow_polygons(map, ctx, none, stats);
    REQUIRE(all.regions.size() == map.regions.size());
    for (const VisibleRegion& r : all.regions) CHECK(r.shadow == (r.facet >= 0 ? 1u : 0u));
}

TEST_CASE("exact shadow split: the supersampled ray-cast mask converges to the exact one", "[shadow][split]") {
    const World w = two_occluders();
    const int W = 16, H = 12;
    const Camera cam = make_cam(w.scene, W, H, {0.5, -4, 3.5}, {0, 0, 0.25});
    const RenderContext ctx(w.scene, cam, ShadingMode::flat);
    const TestShadows sh(cam, hand_polygons(w, cam), {0});
    Stats stats;
    const VisibleMap split = split_by_shadow_polygons(scanline_exact_map(ctx, stats), ctx, sh, stats);
    const std::vector<double> exact = shadowed_area(split);
    // n x n samples per pixel: the visible facet from the map, the world point on it, and the
    // segment to the light against every occluder (exact predicates).
    auto error = [&](int n) {
        double e = 0;
        for (int j = 0; j < H; ++j)
            for (int i = 0; i < W; ++i) {
                const size_t p = size_t(j) * W + i;
                int dark = 0;
                for (int b = 0; b < n; ++b)
                    for (int a = 0; a < n; ++a) {
                        const Vec2 q(i + (a + 0.5) / n, j + (b + 0.5) / n);
                        for (uint32_t r = split.begin(p); r < split.end(p); ++r) {
                            const VisibleRegion& reg = split.regions[r];
                            if (reg.facet < 0 || !split.contains(p, reg, q)) continue;
                            dark += occluded(w, ctx.attr_at(reg.facet, q).world, reg.facet);
                            break;
                        }
                    }
                e += std::fabs(double(dark) / (n * n) - exact[p]);
            }
        return e / (W * H);
    };
    const double e1 = error(1), e4 = error(4), e16 = error(16), e32 = error(32);
    INFO("mean |ssaa - exact| per pixel: n=1 " << e1 << ", 4 " << e4 << ", 16 " << e16 << ", 32 " << e32);
    CHECK(e1 > 0);
    CHECK(e4 < 0.6 * e1);
    CHECK(e16 < 0.6 * e4);
    CHECK(e32 < 0.004);
}

TEST_CASE("exact shadow split: with make_shadows' volumes, regions agree with the exact count at their centroid",
          "[shadow][split]") {
    // shadowvol's volumes of a UV sphere over a ground: every split piece must have the mask of the
    // ray cast (segment to the light against every other facet, exact) at its centroid, except
    // pieces too thin to hold one reliably. Regression: this scene once failed at pixel (21, 13),
    // where a quad clipped by facet 301's plane one ulp from a vertex projected with a reflex spike
    // and was taken as clockwise (now the hull of the projected vertices); and on the scanline
    // sweep's map, which labels a region of pixel (19, 9) with facet 188 where facet 189 is seen.
    Scene sc = gen::uv_sphere(10, 0.5, {0, 0, 0.75});
    Facet g;
    g.id = int(sc.facets.size());
    g.rings = {{{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}};
    sc.facets.push_back(g);
    Light l;
    l.position = {0.5, 0.25, 3};
    sc.lights = {l};
    const Camera cam = make_cam(sc, 40, 30, {0.5, -4, 3}, {0, 0, 0.25});
    const RenderContext ctx(sc, cam, ShadingMode::flat);
    Stats stats;
    ShadowOptions opt;
    opt.method = ShadowMethod::volume;
    auto sh = make_shadows(ctx, opt, stats);
    REQUIRE(sh.ok());
    // The BSP's exact map (front-to-back coverage): independent of the scanline sweep.
    auto tree = build_bsp(sc);
    REQUIRE(tree.ok());
    const VisibleMap split = split_by_shadow_polygons(bsp_exact_map(*tree, ctx, stats), ctx, **sh, stats);
    CHECK(stats["shadow_split"]["twins_cancelled"].get<size_t>() > 0);
    size_t checked = 0, wrong = 0;
    for (size_t p = 0; p < split.pixel_count(); ++p)
        for (uint32_t r = split.begin(p); r < split.end(p); ++r) {
            const VisibleRegion& reg = split.regions[r];
            if (reg.facet < 0 || split.area(p, reg) < 1e-3) continue;
            const Vec3 x = ctx.attr_at(reg.facet, split.centroid(p, reg)).world;
            bool dark = false;
            for (size_t f = 0; f < sc.facets.size() && !dark; ++f)
                if (int(f) != reg.facet)
                    for (const Ring3& t : sc.facets[f].rings)
                        if (t.size() == 3 && crosses(x, l.position, t)) dark = true;
            ++checked;
            if (dark != bool(reg.shadow & 1u))
                WARN("pixel " << p % 40 << "," << p / 40 << " facet " << reg.facet << " area " << split.area(p, reg)
                              << " ray cast " << dark << " mask " << reg.shadow);
            wrong += dark != bool(reg.shadow & 1u);
        }
    INFO(wrong << " of " << checked << " pieces");
    CHECK(checked > 500);
    CHECK(wrong == 0);
}

namespace {

// The world point whose raster position is (x, y) at ndc depth z.
Vec3 unproject(const Camera& cam, double x, double y, double z) {
    const Vec4 w = glm::inverse(cam.viewproj) * Vec4(2.0 * x / cam.width - 1.0, 1.0 - 2.0 * y / cam.height, z, 1.0);
    return Vec3(w) / w.w;
}

ShadowPolygon raster_polygon(const Camera& cam, std::vector<Vec2> r, double z, int sign) {
    ShadowPolygon p;
    p.light = 0;
    p.volume = 0;
    p.caster = -1;
    p.sign = sign;
    for (const Vec2& q : r) p.ring.push_back(unproject(cam, q.x, q.y, z));
    return p;
}

}  // namespace

TEST_CASE("exact shadow split: polygons covering regions wholly, touching them at a vertex or missing them",
          "[shadow][split]") {
    // The split counts a polygon that covers a region without cutting it, and skips one with a
    // region strictly outside one of its edge lines: a wrong decision there shows against the
    // rational oracle. Polygons are given in raster coordinates (at pixel corners, so that they
    // touch pixels at a vertex or along an edge up to an ulp of unprojection), parallel to the
    // near plane in front of a ground quad.
    Scene sc;
    Facet g;
    g.id = 0;
    g.rings = {{{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}}};
    sc.facets.push_back(g);
    const int W = 12, H = 10;
    for (bool ortho : {true, false}) {
        SECTION(ortho ? "parallel camera from above" : "perspective camera from the side") {
            const Camera cam = ortho ? make_cam(sc, W, H, {0, 0.001, 4}, {0, 0, 0}, true)
                                     : make_cam(sc, W, H, {0.5, -4, 3.5}, {0, 0, 0});
            const RenderContext ctx(sc, cam, ShadingMode::flat);
            Stats stats;
            const VisibleMap map = scanline_exact_map(ctx, stats);
            for (int c0 : {0, 1}) {
                const std::vector<ShadowPolygon> polys = {
                    raster_polygon(cam, {{1.5, 1.5}, {9.5, 1.5}, {9.5, 8.5}, {1.5, 8.5}}, -0.5, 1),  // covers pixels
                    raster_polygon(cam, {{3, 2}, {7, 2}, {5, 6}}, -0.25, -1),  // inside the first, vertices at corners
                    raster_polygon(cam, {{10, 5}, {11.5, 4}, {11.5, 6}}, -0.5, 1),   // touches (9, 4), (9, 5) at a vertex
                    raster_polygon(cam, {{0.25, 9.75}, {4, 6}, {0.25, 6}}, -0.5, 1), // box over pixels it misses
                    raster_polygon(cam, {{2, 0}, {12, 0}, {12, 1}, {2, 1}}, -0.5, -1),  // along row 0's pixel edges
                };
                const TestShadows sh(cam, polys, {c0});
                Stats st;
                const VisibleMap split = split_by_shadow_polygons(map, ctx, sh, st, 2);
                const std::vector<double> got = shadowed_area(split), want = shadowed_area(ctx, polys, c0);
                double worst = 0;
                size_t at = 0;
                for (size_t p = 0; p < got.size(); ++p)
                    if (std::fabs(got[p] - want[p]) > worst) worst = std::fabs(got[p] - want[p]), at = p;
                INFO("c0 " << c0 << ": worst pixel " << at % W << "," << at / W << " got " << got[at] << " want "
                           << want[at]);
                CHECK(worst <= 1e-9);
                CHECK(st["shadow_split"]["candidates_covering_region"].get<size_t>() > 10);
                CHECK(st["shadow_split"]["candidates_outside_region"].get<size_t>() > 0);
                const auto before = facet_area(map), after = facet_area(split);
                for (const auto& [k, a] : before) CHECK(std::fabs(after.at(k) - a) <= 1e-12);
            }
        }
    }
}

TEST_CASE("start counts: the raster-box filter of near caps gives the exact sum at every point",
          "[shadow][split][near]") {
    // VolumeShadows::start_count tests exactly only the near caps whose cone's raster box holds the
    // point; ShadowVolumes::start_count tests them all. An eye next to the boundary of a sphere's
    // shadow (so that the near rectangle meets it: many caps per pixel), a point light and a
    // directional one, compared on a grid of raster points finer than the pixels and at corners.
    Scene sc = gen::uv_sphere(12, 0.5, {0, 0, 0.75});
    Facet g;
    g.id = int(sc.facets.size());
    g.rings = {{{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}};
    sc.facets.push_back(g);
    for (bool directional : {false, true}) {
        SECTION(directional ? "directional light" : "point light") {
            Light l;
            l.kind = directional ? Light::Kind::directional : Light::Kind::point;
            l.position = directional ? Vec3(0.25, 0.125, 1) : Vec3(0.5, 0.25, 3);
            sc.lights = {l};
            // Along a line through the sphere's shadow, the first eye whose near rectangle meets a
            // boundary.
            const Vec3 c(0, 0, 0.75), to_light = directional ? glm::normalize(l.position)
                                                              : glm::normalize(l.position - c);
            const Vec3 side = glm::normalize(glm::cross(to_light, Vec3(1, 0, 0)));
            size_t tested = 0, boxed = 0;
            for (int k = 0; k < 200 && tested == 0; ++k) {
                const Vec3 eye = c - to_light * 1.25 + side * (0.40 + 0.001 * k);
                const Camera cam = make_cam(sc, 24, 18, eye, c);
                const RenderContext ctx(sc, cam, ShadingMode::flat);
                Stats st;
                const shadow::VolumeShadows vs(ctx, st);
                if (vs.volumes().per_pixel[0].empty()) continue;
                boxed = st["shadows"]["per_pixel_caps_boxed"].get<size_t>();
                for (int j = 0; j <= 4 * 18; ++j)
                    for (int i = 0; i <= 4 * 24; ++i) {
                        const double x = i * 0.25 + (j % 3) * 0.01, y = j * 0.25 + (i % 5) * 0.007;
                        const int want = vs.volumes().start_count(0, shadow::near_point(cam, x, y));
                        if (vs.start_count(0, x, y) != want) FAIL_CHECK("eye step " << k << " at " << x << "," << y);
                        ++tested;
                    }
                INFO("eye step " << k << ": " << st["shadows"]["per_pixel_caps"] << " caps per pixel, " << boxed
                                 << " boxed");
                CHECK(boxed > 0);
            }
            CHECK(tested > 0);
        }
    }
}
