// The exact coverage rasterizer (core/exact/exact_render.hpp) and the SVG output (core/exact/svg.hpp), on
// scenes whose front-to-back order is known without a BSP: facets parallel to the screen at
// distinct depths (sorted by depth) and convex closed meshes (front faces, then back faces).
#include "core/exact/coverage.hpp"
#include "core/predicates.hpp"
#include "core/exact/exact_render.hpp"
#include "core/exact/svg.hpp"
#include "core/zbuffer.hpp"
#include "oracle.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>

using namespace avis;

namespace {

// Projects the facets of the ctx's scene and adds them in `order` (front to back).
VisibleMap exact_map(const RenderContext& ctx, const std::vector<int>& order, std::vector<ScreenFacet>* projected = nullptr) {
    const Camera& cam = ctx.camera();
    CoverageAccumulator acc(cam.width, cam.height);
    for (int f : order) {
        ScreenFacet sf;
        if (!ctx.project(f, sf)) continue;
        acc.add(sf, ctx.material(f).transparent());
        if (projected) projected->push_back(sf);
    }
    return acc.finish();
}

// Front faces first (any order: a convex mesh's front faces never overlap), then back faces.
std::vector<int> convex_mesh_order(const Scene& sc, const Camera& cam) {
    std::vector<int> front, back;
    for (size_t f = 0; f < sc.facets.size(); ++f) {
        const Vec3 n = facet_normal(sc.facets[f]);
        const Vec3& p = sc.facets[f].rings[0][0];
        (glm::dot(n, cam.to_eye(p)) > 0 ? front : back).push_back(int(f));
    }
    front.insert(front.end(), back.begin(), back.end());
    return front;
}

// Random quads and triangles parallel to the screen (z = const), distinct depths; returns the
// facet indices nearest first.
Scene layered_scene(unsigned seed, int n, std::vector<int>& order, bool with_transparency) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.2, 1.2), s(0.2, 0.9);
    Scene sc;
    Material glass;
    glass.name = "glass";
    glass.color = {0.2, 0.4, 0.9};
    glass.kt = 0.4;
    sc.materials.push_back(glass);
    std::vector<std::pair<double, int>> depth;
    for (int k = 0; k < n; ++k) {
        const double z = -0.5 + 1.0 * k / n;  // larger z is nearer the eye at +z
        const Vec3 c(u(rng), u(rng), z);
        Facet f;
        f.id = k;
        f.material = with_transparency && k % 3 == 2 ? 1 : 0;
        if (k % 2) f.rings = {{c + Vec3(-s(rng), -s(rng), 0), c + Vec3(s(rng), -s(rng), 0), c + Vec3(0, s(rng), 0)}};
        else f.rings = {{c + Vec3(-s(rng), -s(rng), 0), c + Vec3(s(rng), -s(rng), 0), c + Vec3(s(rng), s(rng), 0),
                         c + Vec3(-s(rng), s(rng), 0)}};
        sc.facets.push_back(f);
        depth.push_back({-z, k});
    }
    std::sort(depth.begin(), depth.end());
    order.clear();
    for (auto& d : depth) order.push_back(d.second);
    return sc;
}

}  // namespace

TEST_CASE("exact colour and alpha are the oracle's areas times the flat colours", "[exact][render]") {
    for (unsigned seed : {1u, 2u, 3u}) {
        std::vector<int> order;
        Scene sc = layered_scene(seed, 7, order, seed != 1);
        const Camera cam = test::camera(sc, 12, 10, {0, 0, 5}, {0, 0, 0}, true);
        RenderContext ctx(sc, cam, ShadingMode::flat);
        std::vector<ScreenFacet> proj;
        const VisibleMap m = exact_map(ctx, order, &proj);
        const Frame fr = render_exact(m, ctx, 1);
        std::vector<bool> tr;
        for (const ScreenFacet& f : proj) tr.push_back(ctx.material(f.facet).transparent());
        const auto pieces = oracle::visible_pieces(proj, tr, cam.width, cam.height);
        std::vector<Vec3> want(size_t(cam.width) * cam.height, Vec3(0));
        std::vector<double> cover(want.size(), 0);
        for (const oracle::Piece& p : pieces) {
            Vec3 c = p.facet >= 0 ? ctx.color(p.facet, Attr{}) : sc.background;
            for (size_t l = p.layers.size(); l-- > 0;) {
                const double kt = ctx.material(p.layers[l]).kt;
                c = kt * ctx.color(p.layers[l], Attr{}) + (1 - kt) * c;
            }
            want[p.pixel] += p.area * c;
            cover[p.pixel] += p.area;
        }
        double worst_c = 0, worst_a = 0;
        for (size_t p = 0; p < want.size(); ++p) {
            const Vec3 c = want[p] + (1 - cover[p]) * sc.background;
            for (int ch = 0; ch < 3; ++ch) worst_c = std::max(worst_c, std::fabs(fr.color.data[p * 3 + ch] - c[ch]));
            worst_a = std::max(worst_a, std::fabs(fr.alpha.data[p] - cover[p]));
            CHECK(std::fabs(m.covered(p) - cover[p]) <= 1e-9);
        }
        INFO("seed " << seed);
        CHECK(worst_c <= 1e-6);  // float images
        CHECK(worst_a <= 1e-6);
    }
}

TEST_CASE("exact ids are the facets seen at the pixel centres (z-buffer at 1 spp)", "[exact][render]") {
    for (bool ortho : {false, true}) {
        Scene sc = test::sphere(9, 1.0);
        const Camera cam = test::camera(sc, 48, 40, {0.4, 0.5, 4}, {0, 0, 0}, ortho);
        RenderContext ctx(sc, cam, ShadingMode::flat);
        const VisibleMap m = exact_map(ctx, convex_mesh_order(sc, cam));
        const Frame fr = render_exact(m, ctx, 0);
        Stats st;
        const SampleImage zb = render_zbuffer(ctx, st, 1);
        size_t bad = 0;
        for (size_t p = 0; p < zb.id.size(); ++p) bad += int(fr.ids.data[p]) != zb.id[p];
        INFO("ortho " << ortho);
        CHECK(bad == 0);
    }
}

TEST_CASE("partition of unity inside the silhouette of a closed mesh", "[exact][unity]") {
    const int m = 12;
    Scene sc = test::sphere(m, 1.0);
    const Camera cam = test::camera(sc, 64, 64, {0, 0, 4}, {0, 0, 0}, true);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    const VisibleMap map = exact_map(ctx, convex_mesh_order(sc, cam));
    // The silhouette contains the disk of radius cos(pi/m)^2 (world units) about the centre.
    const Vec3 o = cam.raster(cam.clip(Vec3(0))), e = cam.raster(cam.clip(Vec3(1, 0, 0)));
    const double r = std::fabs(e.x - o.x) * std::pow(std::cos(M_PI / m), 2);
    size_t inside = 0;
    double worst = 0;
    for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
            bool in = true;
            for (const Vec2 c : {Vec2(i, j), Vec2(i + 1, j), Vec2(i + 1, j + 1), Vec2(i, j + 1)})
                in = in && glm::length(c - Vec2(o.x, o.y)) < r;
            if (!in) continue;
            ++inside;
            worst = std::max(worst, std::fabs(map.covered(size_t(j) * cam.width + i) - 1));
        }
    INFO("inside " << inside);
    CHECK(inside > 1000);
    CHECK(worst <= 1e-12);
}

TEST_CASE("supersampling converges to the exact image", "[exact][render]") {
    Scene sc = test::sphere(7, 1.0);
    const Camera cam = test::camera(sc, 40, 32);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    const VisibleMap map = exact_map(ctx, convex_mesh_order(sc, cam));
    const Frame ex = render_exact(map, ctx, 0);
    double prev = 1e9;
    for (int n : {1, 2, 4, 8}) {
        RenderOptions opt;
        opt.shading = ShadingMode::flat;
        opt.aa.mode = n == 1 ? AAMode::none : AAMode::ssaa;
        opt.aa.n = n;
        const Frame ss = render_samples(sc, cam, opt, [](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, 0); });
        double mean = 0, worst = 0;
        for (size_t p = 0; p < ex.alpha.data.size(); ++p) {
            const double d = std::fabs(ss.alpha.data[p] - ex.alpha.data[p]);
            mean += d;
            worst = std::max(worst, d);
            for (int ch = 0; ch < 3; ++ch) mean += std::fabs(ss.color.data[p * 3 + ch] - ex.color.data[p * 3 + ch]) / 3;
        }
        mean /= double(ex.alpha.data.size());
        INFO("n " << n << " mean " << mean << " worst alpha " << worst);
        CHECK(mean < prev);
        CHECK(mean * n <= 0.05);  // error bounded by c / n
        CHECK((n == 1 || worst <= 1.0 / n + 1e-6));
        prev = mean;
    }
}

TEST_CASE("transparent facets are composited over the opaque region behind them", "[exact][render]") {
    Scene sc;
    Material glass;
    glass.color = {0.1, 0.9, 0.2};
    glass.kt = 0.3;
    sc.materials.push_back(glass);
    Facet back, front;
    back.id = 0;
    back.rings = {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}};
    front.id = 1;
    front.material = 1;
    front.rings = {{{-0.5, -0.7, 0.5}, {0.8, -0.6, 0.5}, {0.1, 0.9, 0.5}}};
    sc.facets = {back, front};
    const Camera cam = test::camera(sc, 32, 32, {0, 0, 5}, {0, 0, 0}, true);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    const VisibleMap m = exact_map(ctx, {1, 0});
    const Frame fr = render_exact(m, ctx, 1);
    const Vec3 ct = ctx.color(1, Attr{}), co = ctx.color(0, Attr{});
    const Vec3 mix = 0.3 * ct + 0.7 * co;
    // Pixels wholly inside the triangle: the mix; wholly outside it but inside the square: opaque.
    std::vector<Vec2> tri;
    for (const Vec3& p : front.rings[0]) {
        const Vec3 r = cam.raster(cam.clip(p));
        tri.push_back({r.x, r.y});
    }
    if (exact::orient2d(tri[0], tri[1], tri[2]) < 0) std::swap(tri[1], tri[2]);
    size_t mixed = 0;
    for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i) {
            int in = 0;
            for (const Vec2 c : {Vec2(i, j), Vec2(i + 1, j), Vec2(i + 1, j + 1), Vec2(i, j + 1)}) {
                bool inside = true;
                for (int k = 0; k < 3; ++k) inside = inside && exact::orient2d(tri[k], tri[(k + 1) % 3], c) >= 0;
                in += inside;
            }
            if (in != 4) continue;
            ++mixed;
            const float* px = fr.color.at(i, j);
            for (int ch = 0; ch < 3; ++ch) CHECK(px[ch] == Approx(mix[ch]).margin(1e-6));
            CHECK(*fr.ids.at(i, j) == 1.f);
            CHECK(*fr.alpha.at(i, j) == Approx(1).margin(1e-6));
        }
    CHECK(mixed > 50);
}

TEST_CASE("SVG: one path per visible facet, its pixel pieces merged into one outline", "[exact][svg]") {
    Scene sc;
    Ring2 hull;
    const int k = 6;
    for (int q = 0; q < k; ++q) {
        const double a = 2 * M_PI * q / k + 0.2, b = 2 * M_PI * (q + 1) / k + 0.2;
        sc.facets.push_back(test::triangle(q, {0, 0, 0}, {std::cos(a), std::sin(a), 0}, {std::cos(b), std::sin(b), 0}));
    }
    const Camera cam = test::camera(sc, 40, 36, {0, 0, 5}, {0, 0, 0}, true);
    RenderContext ctx(sc, cam, ShadingMode::flat);
    std::vector<int> order(k);
    for (int q = 0; q < k; ++q) order[q] = q;
    const VisibleMap m = exact_map(ctx, order);
    const std::string svg = encode_svg(m, ctx);
    size_t paths = 0, pos = 0;
    while ((pos = svg.find("<path data-facet-id", pos)) != std::string::npos) {
        ++paths;
        const size_t d = svg.find(" d=\"", pos), e = svg.find('"', d + 4);
        const std::string path = svg.substr(d + 4, e - d - 4);
        // One triangle: its many per-pixel pieces merge into a single closed outline.
        CHECK(std::count(path.begin(), path.end(), 'M') == 1);
        pos = e;
    }
    CHECK(paths == size_t(k));
    CHECK(svg.find("<rect") != std::string::npos);
    const std::string file = "test_exact_render_out.svg";
    REQUIRE(write_svg(file, m, ctx).ok());
    std::ifstream in(file);
    std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(back == svg);
    std::remove(file.c_str());
}

TEST_CASE("Gouraud and Phong: a wholly covered pixel has the colour at its centre", "[exact][render]") {
    for (ShadingMode mode : {ShadingMode::gouraud, ShadingMode::phong})
        for (bool ortho : {true, false}) {
            Scene sc = test::sphere(6, 1.0);
            compute_vertex_normals(sc);
            const Camera cam = test::camera(sc, 40, 40, {0.3, 0.2, 4}, {0, 0, 0}, ortho);
            RenderContext ctx(sc, cam, mode);
            const VisibleMap m = exact_map(ctx, convex_mesh_order(sc, cam));
            const Frame fr = render_exact(m, ctx, 1);
            Stats st;
            const SampleImage zb = render_zbuffer(ctx, st, 1);
            size_t full = 0;
            double worst = 0;
            for (size_t p = 0; p < m.pixel_count(); ++p) {
                if (m.end(p) - m.begin(p) != 1 || m.regions[m.begin(p)].count != 0) continue;  // one whole-pixel region
                ++full;
                for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::fabs(fr.color.data[p * 3 + ch] - zb.color[p][ch]));
            }
            INFO("mode " << int(mode) << " ortho " << ortho << " full pixels " << full);
            CHECK(full > 100);
            CHECK(worst <= 1e-5);
        }
}
