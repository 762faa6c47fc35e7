// Object-space shadow fragments (bsp/shadow_fragments.hpp): the exact shadowed area per pixel and
// facet of the map split by the fragments equals the shadow-volume split's (shadowvol's counter)
// and the rational oracle's, on small generated scenes with the degenerate cases of the method: a
// light in a facet's plane, a light inside a closed mesh, open and non-manifold meshes, a
// directional light, several lights, the eye inside a shadow, a parallel camera.
#include "shadow_split_testing.hpp"
#include "shadow_testing.hpp"

#include "bsp/bsp.hpp"
#include "bsp/shadow_fragments.hpp"
#include "scanline/scanline.hpp"
#include "shadowvol/shadowvol.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avis;
using namespace avis::shadowtest;
using avis::test::add_floor;
using avis::test::add_object;
using avis::test::box;
using avis::test::directional_light;
using avis::test::point_light;

namespace {

Facet tri(Vec3 a, Vec3 b, Vec3 c) {
    Facet f;
    f.rings = {{a, b, c}};
    return f;
}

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

// Shadowed area of light j per (pixel, facet).
std::map<std::pair<size_t, int>, double> shadowed_by_facet(const VisibleMap& m, int j) {
    std::map<std::pair<size_t, int>, double> out;
    for (size_t p = 0; p < m.pixel_count(); ++p)
        for (uint32_t r = m.begin(p); r < m.end(p); ++r) {
            const VisibleRegion& reg = m.regions[r];
            if (reg.facet >= 0) out[{p, reg.facet}] += (reg.shadow >> j & 1u) ? m.area(p, reg) : 0.0;
        }
    return out;
}

std::shared_ptr<const ShadowFragments> fragments_of(const RenderContext& ctx) {
    auto f = shadow_fragments(ctx.scene(), ctx.lights());
    REQUIRE(f.ok());
    return *f;
}

// The ray-cast oracle at every region of `m` of area >= 1e-3 px^2 (point lights): its mask bit j
// is set when the segment from the world point at its centroid to light j crosses a facet other
// than its own (exact orient3d on the facets' fan triangles). Returns the regions checked.
size_t check_against_ray_cast(const RenderContext& ctx, const VisibleMap& m) {
    const Scene& sc = ctx.scene();
    size_t checked = 0;
    for (size_t p = 0; p < m.pixel_count(); ++p)
        for (uint32_t r = m.begin(p); r < m.end(p); ++r) {
            const VisibleRegion& reg = m.regions[r];
            if (reg.facet < 0 || m.area(p, reg) < 1e-3) continue;
            const Vec3 x = ctx.attr_at(reg.facet, m.centroid(p, reg)).world;
            for (size_t j = 0; j < ctx.lights().size(); ++j) {
                const Light& l = ctx.lights()[j];
                if (l.kind != Light::Kind::point) continue;
                bool dark = false;
                for (size_t f = 0; f < sc.facets.size() && !dark; ++f)
                    if (int(f) != reg.facet)
                        for (const Ring3& t : sc.facets[f].rings)
                            for (size_t k = 1; k + 1 < t.size() && !dark; ++k)
                                dark = crosses(x, l.position, {t[0], t[k], t[k + 1]});
                INFO("pixel " << p % m.width << "," << p / m.width << " facet " << reg.facet << " light " << j);
                CHECK(dark == bool(reg.shadow >> j & 1u));
            }
            ++checked;
        }
    return checked;
}

// The fragments' split and the counter's split of the same exact map: the same shadowed area per
// pixel and facet for every light, to 1e-9 px^2; the fragments' split partitions each region and
// agrees with the ray cast. Returns the total shadowed area of light 0 (0 without `counter`).
double check_against_counter(const Scene& sc, const Camera& cam, bool counter = true) {
    const RenderContext ctx(sc, cam, ShadingMode::flat);
    Stats stats;
    ShadowOptions opt;
    opt.method = ShadowMethod::volume;
    auto vol = make_shadows(ctx, opt, stats);
    REQUIRE(vol.ok());
    const ShadowsPtr obj = make_fragment_shadows(ctx, fragments_of(ctx), stats);
    auto tree = build_bsp(sc);
    REQUIRE(tree.ok());
    const VisibleMap map = bsp_exact_map(*tree, ctx, stats);
    const VisibleMap a = (*vol)->split(map, ctx, stats), b = obj->split(map, ctx, stats);
    {  // one worker against three: the same regions, bit for bit
        const VisibleMap b1 = obj->split(map, ctx, stats, 1), b3 = obj->split(map, ctx, stats, 3);
        REQUIRE(b3.regions.size() == b.regions.size());
        CHECK(b3.points == b.points);
        REQUIRE(b1.regions.size() == b.regions.size());
        CHECK(b1.points == b.points);
        for (size_t r = 0; r < b.regions.size(); ++r) {
            CHECK(b1.regions[r].facet == b.regions[r].facet);
            CHECK(b1.regions[r].shadow == b.regions[r].shadow);
        }
    }
    CHECK(check_against_ray_cast(ctx, b) > 20);
    if (!counter) return 0;
    double total = 0;
    for (int j = 0; j < int(ctx.lights().size()); ++j) {
        const auto sa = shadowed_by_facet(a, j), sb = shadowed_by_facet(b, j);
        REQUIRE(sa.size() == sb.size());
        double worst = 0;
        for (const auto& [k, v] : sa) {
            REQUIRE(sb.count(k));
            if (std::fabs(sb.at(k) - v) > 1e-9 && worst <= 1e-9)
                WARN("pixel " << k.first % cam.width << "," << k.first / cam.width << " facet " << k.second << " counter "
                              << v << " fragments " << sb.at(k));
            worst = std::max(worst, std::fabs(sb.at(k) - v));
            if (j == 0) total += v;
        }
        INFO("light " << j);
        CHECK(worst <= 1e-9);
    }
    const auto before = facet_area(map), after = facet_area(b);
    REQUIRE(before.size() == after.size());
    for (const auto& [k, v] : before) CHECK(std::fabs(after.at(k) - v) <= 1e-12);
    return total;
}

}  // namespace

TEST_CASE("shadow fragments: the shadowed area per pixel equals the rational oracle", "[shadow][fragments]") {
    const World w = two_occluders();
    struct Case {
        const char* name;
        Vec3 eye, target;
        bool ortho;
        int c0;
    };
    const Case cases[] = {
        {"eye outside every volume", {0.5, -4, 3.5}, {0, 0, 0.25}, false, 0},
        {"eye low, from the side", {-3.5, 0.75, 1.5}, {0.25, 0, 0.5}, false, 0},
        {"eye inside one volume", {-0.25, -0.25, 0.75}, {0.75, 0.75, 0}, false, 1},
        {"parallel camera", {0.5, -4, 3.5}, {0, 0, 0.25}, true, 0},
    };
    for (const Case& c : cases) {
        SECTION(c.name) {
            const Camera cam = make_cam(w.scene, 24, 18, c.eye, c.target, c.ortho);
            const RenderContext ctx(w.scene, cam, ShadingMode::flat);
            Stats stats;
            const ShadowsPtr sh = make_fragment_shadows(ctx, fragments_of(ctx), stats);
            const VisibleMap map = scanline_exact_map(ctx, stats);
            const VisibleMap split = sh->split(map, ctx, stats);
            const std::vector<double> got = shadowed_area(split);
            const std::vector<double> want = shadowed_area(ctx, hand_polygons(w, cam), c.c0);
            double worst = 0, total = 0;
            for (size_t p = 0; p < got.size(); ++p) worst = std::max(worst, std::fabs(got[p] - want[p])), total += want[p];
            CHECK(worst <= 1e-9);
            CHECK(total > 1.0);
            CHECK(check_against_counter(w.scene, cam) > 1.0);
        }
    }
}

TEST_CASE("shadow fragments: overlapping shadows and occluders shadowing each other", "[shadow][fragments]") {
    World w = two_occluders();
    w.scene.facets[2].rings[0] = {{-0.75, -0.5, 0.5}, {0.5, -0.25, 0.5}, {-0.25, 0.75, 0.5}};
    const Camera cam = make_cam(w.scene, 20, 16, {0.5, -4, 3.5}, {0, 0, 0.25});
    CHECK(check_against_counter(w.scene, cam) > 1.0);
    const RenderContext ctx(w.scene, cam, ShadingMode::flat);
    const auto f = fragments_of(ctx);
    const LightFragments& lf = f->per_light[0];
    // Facet 1 (nearest the light) is wholly lit, facet 2 partly shadowed by it.
    for (uint32_t k = lf.facet_first[1]; k < lf.facet_first[2]; ++k) CHECK_FALSE(lf.fragments[k].shadowed);
    bool shadowed2 = false, lit2 = false;
    for (uint32_t k = lf.facet_first[2]; k < lf.facet_first[3]; ++k) (lf.fragments[k].shadowed ? shadowed2 : lit2) = true;
    CHECK(shadowed2);
    CHECK(lit2);
}

TEST_CASE("shadow fragments: degenerate lights and meshes agree with the counter", "[shadow][fragments]") {
    SECTION("a light in a facet's plane, and on the line of an edge") {
        Scene sc;
        add_floor(sc, 0, 2);
        Scene wall;
        // The plane x = 0.25 holds the light: the wall casts nothing and is still shadowed.
        avis::test::add(wall, avis::test::quad(0, {0.25, 0.25, -0.5}, {0.25, 0.25, 0.5}, {0.25, 1, 0.5}, {0.25, 1, -0.5}));
        // A triangle with an edge whose line passes through the light.
        avis::test::add(wall, tri({-1, 1, 0}, {-0.5, 1.5, 0}, {-1, 1.25, 0.5}));
        avis::test::add(wall, avis::test::quad(0, {-0.5, 1.75, -0.5}, {0.5, 1.75, -0.5}, {0.5, 1.75, 0.25}, {-0.5, 1.75, 0.25}));
        add_object(sc, wall);
        sc.lights = {point_light({0.25, 2.25, 0})};
        const Camera cam = make_cam(sc, 28, 20, {1.5, 3, 3.5}, {0, 0.5, 0});
        CHECK(check_against_counter(sc, cam) > 1.0);
    }
    SECTION("a light inside a closed mesh") {
        Scene sc;
        add_floor(sc, -1.5, 3);
        add_object(sc, box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
        sc.lights = {point_light({0.125, 0.0625, 0.25})};
        // Against the ray cast only: the eye is in the volume of the face it looks through, and
        // the counter's C0 counts that volume on the face itself, which it shadows (the ray cast
        // and the fragments see it lit).
        const Camera cam = make_cam(sc, 24, 18, {2, 2.5, 3}, {0, -0.5, 0});
        check_against_counter(sc, cam, false);
        // From inside the box: its inner faces are lit.
        const Camera in = make_cam(sc, 16, 12, {-0.25, -0.25, -0.25}, {0.5, 0.25, 0.5});
        check_against_counter(sc, in, false);
    }
    SECTION("an open box and a non-manifold fan of triangles") {
        Scene sc;
        add_floor(sc, 0, 3);
        add_object(sc, box({-1, 0.5, -0.5}, {0, 1.25, 0.5}, true));
        Scene fan;
        for (int k = 0; k < 3; ++k) {
            const double a = 2.0944 * k;
            avis::test::add(fan, tri({0.5, 1, 0}, {0.5, 2, 0}, {0.5 + 0.75 * std::cos(a), 1.5, 0.75 * std::sin(a)}));
        }
        add_object(sc, fan);
        sc.lights = {point_light({0.25, 3.5, 0.5})};
        const Camera cam = make_cam(sc, 30, 22, {2, 4, 4}, {0, 0.5, 0});
        CHECK(check_against_counter(sc, cam) > 1.0);
    }
    SECTION("a directional light and several lights, parallel camera") {
        Scene sc = gen::uv_sphere(8, 0.5, {0, 0, 1});  // centre (0, 1, 0) once y and z are swapped
        for (Facet& f : sc.facets)
            for (Ring3& r : f.rings)
                for (Vec3& v : r) std::swap(v.y, v.z);
        add_floor(sc, 0, 3);
        sc.lights = {directional_light({0.25, 1, 0.5}), point_light({-1, 3, 0.5}), point_light({1, 2.5, -1})};
        const Camera cam = make_cam(sc, 26, 20, {1, 4, 3}, {0, 0.5, 0}, true);
        CHECK(check_against_counter(sc, cam) > 1.0);
    }
    SECTION("the eye inside a shadow") {
        Scene sc;
        add_floor(sc, 0, 3);
        add_object(sc, box({-0.75, 1.5, -0.75}, {0.75, 1.75, 0.75}));
        sc.lights = {point_light({0.1, 4, 0.2})};
        const Camera cam = make_cam(sc, 24, 18, {0.25, 0.75, 0.25}, {2, 0, 1});
        CHECK(check_against_counter(sc, cam) > 1.0);
    }
}

TEST_CASE("shadow fragments: the fragments of a facet partition it, and the cache is per light", "[shadow][fragments]") {
    Scene sc = gen::uv_sphere(6, 0.5, {0, 0, 1});
    add_floor(sc, 0, 2);
    sc.lights = {point_light({0.5, 0.25, 3})};
    auto f = shadow_fragments(sc, sc.lights);
    REQUIRE(f.ok());
    const LightFragments& lf = (*f)->per_light[0];
    REQUIRE(lf.facet_first.size() == sc.facets.size() + 1);
    CHECK(lf.lit > 0);
    CHECK(lf.shadowed > 0);
    CHECK(same_lights(**f, sc.lights));
    std::vector<Light> other = sc.lights;
    other[0].position.x += 1;
    CHECK_FALSE(same_lights(**f, other));
    // Area of each facet's fragments (Newell's vector area) equals the facet's.
    auto area = [](const Vec3* v, size_t n) {
        Vec3 a(0);
        for (size_t k = 0; k < n; ++k) a += glm::cross(v[k], v[(k + 1) % n]);
        return 0.5 * glm::length(a);
    };
    for (size_t i = 0; i < sc.facets.size(); ++i) {
        double sum = 0;
        for (uint32_t k = lf.facet_first[i]; k < lf.facet_first[i + 1]; ++k)
            sum += area(lf.points.data() + lf.fragments[k].first, lf.fragments[k].count);
        const Ring3& r = sc.facets[i].rings[0];
        const double want = area(r.data(), r.size());
        CHECK(std::fabs(sum - want) <= 1e-12 * (1 + want));
    }
}

TEST_CASE("shadow fragments: the light pass's cells change the cut, not the shadowed area", "[shadow][fragments]") {
    // A bumpy sphere on a floor (about 800 facets) lit by a point light beside it, by a point light
    // among the facets' planes (inside the sphere's box) and by a directional light: cells of 16
    // pieces (about 50 cells, pieces and the floor cut by their planes) against one cell. The
    // shadowed area of every facet is the same to 1e-12 relative.
    Scene sc = gen::bumpy_sphere(800);
    add_floor(sc, -1.5, 4);
    const std::vector<Light> lights = {point_light({2.5, 3, 1.5}), point_light({0.1, 0.2, 0.05}), directional_light({0.3, 1, 0.4})};
    auto area = [](const Vec3* v, size_t n) {
        Vec3 a(0);
        for (size_t k = 0; k < n; ++k) a += glm::cross(v[k], v[(k + 1) % n]);
        return 0.5 * glm::length(a);
    };
    for (const Light& l : lights) {
        LightPassOptions one, small;
        one.cell_pieces = size_t(1) << 30;
        small.cell_pieces = 16;
        auto a = light_fragments(sc, l, one), b = light_fragments(sc, l, small);
        REQUIRE(a.ok());
        REQUIRE(b.ok());
        CHECK(a->cells == 1);
        CHECK(b->cells > 20);
        CHECK(b->shadowed > 0);
        CHECK(b->lit > 0);
        double total = 0;
        for (size_t f = 0; f < sc.facets.size(); ++f) {
            double sa = 0, sb = 0, all = 0;
            for (uint32_t k = a->facet_first[f]; k < a->facet_first[f + 1]; ++k)
                if (a->fragments[k].shadowed) sa += area(a->points.data() + a->fragments[k].first, a->fragments[k].count);
            for (uint32_t k = b->facet_first[f]; k < b->facet_first[f + 1]; ++k) {
                const double x = area(b->points.data() + b->fragments[k].first, b->fragments[k].count);
                all += x;
                if (b->fragments[k].shadowed) sb += x;
            }
            total += sb;
            CHECK(std::fabs(sa - sb) <= 1e-12 * (1 + all));
        }
        CHECK(total > 0);
    }
}
