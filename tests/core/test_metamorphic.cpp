// Metamorphic robustness tests: transformations of the input that must not change what
// is seen. Translating scene and camera together (by 2^k and by 1e6), reordering the facets,
// re-triangulating planar facets and splitting them into coplanar pieces keep the facet id at
// every sample, up to exact depth ties (core/depth_tie.hpp); for the translations, where the
// rounding of the translation and of the view transform changes the projected scene, a changed
// id must be exactly right on each render's own projected scene.
#include "support.hpp"

#include "bsp/bsp.hpp"
#include "core/depth_tie.hpp"
#include "core/samples.hpp"
#include "core/zbuffer.hpp"
#include "scanline/scanline.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

using namespace avis;

namespace {

enum class Algo { zbuffer, scanline, bsp };
const Algo kAlgos[] = {Algo::zbuffer, Algo::scanline, Algo::bsp};
const char* name(Algo a) { return a == Algo::zbuffer ? "zbuffer" : a == Algo::scanline ? "scanline" : "bsp"; }

Camera cam_of(const Scene& sc, Vec3 eye, Vec3 target, int w = 96, int h = 72) {
    CameraSpec s;
    s.eye = eye;
    s.target = target;
    s.width = w;
    s.height = h;
    auto c = make_camera(s, sc.bounds());
    REQUIRE(c.ok());
    return *c;
}

SampleImage render(const Scene& sc, const Camera& cam, Algo a) {
    const RenderContext sh(sc, cam, ShadingMode::flat);
    Stats st;
    if (a == Algo::zbuffer) return render_zbuffer(sh, st, 1);
    if (a == Algo::scanline) return render_scanline(sh, st, ScanlineMode::span, 1);
    auto tree = build_bsp(sc);
    REQUIRE(tree.ok());
    return render_bsp(*tree, sh, st, 1);
}

// Samples where the ids differ and the difference is not an exact tie of `ref`'s projection.
size_t real_differences(const Scene& ref_scene, const Camera& cam, const SampleImage& a, const SampleImage& b) {
    const RenderContext sh(ref_scene, cam, ShadingMode::flat);
    const ProjectedScene proj = project_scene(sh);
    const DepthTieRule rule(ref_scene, proj);
    size_t n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const size_t k = size_t(y) * a.width + x;
            if (a.id[k] != b.id[k] && !rule.classify(x, y, a.id[k], b.id[k]).tie()) ++n;
        }
    return n;
}

// True when id_a is exactly right against id_b at the centre of (x, y) on `rule`'s projected
// scene: an exact tie; or id_a's facet covers the sample and id_b's is farther or does not cover
// it; or id_a is the background and id_b's facet does not cover it.
bool right_against(const DepthTieRule& rule, int x, int y, int id_a, int id_b) {
    const SampleTruth t = rule.classify(x, y, id_a, id_b);
    if (t.tie()) return true;
    if (id_a < 0) return !t.b_covers;
    return t.a_covers && (!t.b_covers || t.order < 0);
}

// Samples where the ids of two renders of different inputs differ and one of them is wrong on its
// own projected scene by the exact rule. Where both are right, the inputs themselves differ there
// (rounding moved an edge or a piercing line across the sample centre).
size_t wrong_differences(const Scene& sa, const Camera& ca, const SampleImage& a, const Scene& sb, const Camera& cb,
                         const SampleImage& b) {
    const RenderContext sha(sa, ca, ShadingMode::flat), shb(sb, cb, ShadingMode::flat);
    const ProjectedScene pa = project_scene(sha), pb = project_scene(shb);
    const DepthTieRule ra(sa, pa), rb(sb, pb);
    size_t n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const size_t k = size_t(y) * a.width + x;
            if (a.id[k] == b.id[k]) continue;
            if (right_against(ra, x, y, a.id[k], b.id[k]) && right_against(rb, x, y, b.id[k], a.id[k])) continue;
            UNSCOPED_INFO("sample " << x << "," << y << ": " << a.id[k] << " vs " << b.id[k]);
            ++n;
        }
    return n;
}

// A grid of tilted quads whose coordinates are multiples of 1/64 (exactly planar: two edges
// parallel to x; midpoints and translations by 2^k up to 2^40 are exact), each piercing its
// neighbours, over a floor quad.
Scene dyadic_quads(int n) {
    Scene sc;
    int id = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n, s = 2.0 / n, t = ((i + j) % 2 ? 0.25 : -0.25);
            Facet q;
            q.id = id++;
            q.rings = {{{x - s / 4, y - s / 4, -t}, {x + s * 1.25, y - s / 4, -t}, {x + s * 1.25, y + s * 1.25, t},
                        {x - s / 4, y + s * 1.25, t}}};
            sc.facets.push_back(q);
        }
    Facet floor;
    floor.id = id;
    floor.rings = {{{-1.5, -1.5, -0.5}, {1.5, -1.5, -0.5}, {1.5, 1.5, -0.5}, {-1.5, 1.5, -0.5}}};
    sc.facets.push_back(floor);
    return sc;
}

Scene translated(Scene sc, const Vec3& t) {
    for (Facet& f : sc.facets)
        for (Ring3& r : f.rings)
            for (Vec3& p : r) p += t;
    return sc;
}

}  // namespace

TEST_CASE("metamorphic: translating scene and camera together by 2^k and by 1e6", "[metamorphic][translate]") {
    const Vec3 eye(0.75, 1.25, 3.5), target(0, 0, 0);
    for (const Scene& sc : {dyadic_quads(6), test::random_triangles(40, 5), gen::icosphere(2)}) {
        const Camera cam = cam_of(sc, eye, target);
        const SampleImage base = render(sc, cam, Algo::zbuffer);
        for (double t : {8.0, 1024.0, 1048576.0, 1e6}) {
            const Vec3 d(t, -t, t);
            const Scene moved = translated(sc, d);
            const Camera mcam = cam_of(moved, eye + d, target + d);
            for (Algo a : kAlgos) {
                const SampleImage img = render(moved, mcam, a);
                INFO(name(a) << " translated by " << t);
                // lookAt computes s.p - s.eye, not s.(p - eye), and p + d rounds: the projected scene
                // changes with the coordinates, so a sample within that rounding of an edge or a
                // piercing line may change its id; then each render must be exactly right on its
                // own projected scene.
                CHECK(wrong_differences(sc, cam, base, moved, mcam, img) == 0);
            }
        }
    }
}

TEST_CASE("metamorphic: reordering the facets changes nothing but exact ties", "[metamorphic][reorder]") {
    for (const Scene& sc : {dyadic_quads(5), test::random_triangles(60, 9), gen::holey_facets(12), gen::terrain(6, 3)}) {
        const Camera cam = cam_of(sc, {0.5, 2.5, 3.0}, sc.bounds().center());
        const SampleImage base = render(sc, cam, Algo::zbuffer);
        Scene rev = sc, shuf = sc;
        std::reverse(rev.facets.begin(), rev.facets.end());
        std::mt19937 rng(11);
        std::shuffle(shuf.facets.begin(), shuf.facets.end(), rng);
        for (const Scene* p : {&rev, &shuf})
            for (Algo a : kAlgos) {
                INFO(name(a) << (p == &rev ? " reversed" : " shuffled"));
                const SampleImage img = render(*p, cam, a);
                CHECK(real_differences(sc, cam, base, img) == 0);
            }
    }
}

TEST_CASE("metamorphic: re-triangulating planar quads and splitting them into coplanar pieces", "[metamorphic][split]") {
    const Scene sc = dyadic_quads(6);
    Scene tri_a, tri_b, quarters;
    for (const Facet& f : sc.facets) {
        const Ring3& r = f.rings[0];
        auto piece = [&](Scene& out, Ring3 ring) {
            Facet g = f;
            g.rings = {std::move(ring)};
            out.facets.push_back(g);
        };
        piece(tri_a, {r[0], r[1], r[2]});
        piece(tri_a, {r[0], r[2], r[3]});
        piece(tri_b, {r[0], r[1], r[3]});
        piece(tri_b, {r[1], r[2], r[3]});
        // Four quads through the exact midpoints (dyadic coordinates: the midpoints are exact).
        const Vec3 m01 = (r[0] + r[1]) * 0.5, m12 = (r[1] + r[2]) * 0.5, m23 = (r[2] + r[3]) * 0.5,
                   m30 = (r[3] + r[0]) * 0.5, c = (r[0] + r[2]) * 0.5;
        piece(quarters, {r[0], m01, c, m30});
        piece(quarters, {m01, r[1], m12, c});
        piece(quarters, {c, m12, r[2], m23});
        piece(quarters, {m30, c, m23, r[3]});
    }
    for (const Vec3& eye : {Vec3(0.75, 1.25, 3.5), Vec3(-2.0, 0.5, 2.0), Vec3(0.0, 3.0, 0.5)}) {
        const Camera cam = cam_of(sc, eye, {0, 0, 0});
        const SampleImage base = render(sc, cam, Algo::zbuffer);
        for (const Scene* p : {&tri_a, &tri_b, &quarters})
            for (Algo a : kAlgos) {
                INFO(name(a) << " variant " << (p == &tri_a ? "tri_a" : p == &tri_b ? "tri_b" : "quarters") << " eye "
                             << eye.x << "," << eye.y << "," << eye.z);
                const SampleImage img = render(*p, cam, a);
                // The pieces tile the facet exactly and carry its id; their depth planes are the facet's
                // plane up to the rounding of the projection, so a sample within that rounding of a
                // piercing line may change its id: then both renders must be exactly right on their
                // own projected scenes.
                CHECK(wrong_differences(sc, cam, base, *p, cam, img) == 0);
            }
    }
}
