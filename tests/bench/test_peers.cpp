// The benchmark peers (bench/peers), built only with -DAVIS_BENCH_PEERS=ON: they must see avis's
// scene and camera. Rectangles parallel to the image plane under an orthographic camera whose edges
// fall on pixel boundaries (every sample of 1 spp and ssaa:2 is at least 1/4 pixel from an edge), so
// that Embree's and llvmpipe's ids and coverage must equal the z-buffer's exactly.
#include <catch2/catch.hpp>

#include "bench/peers/peers.hpp"

#include "core/render.hpp"
#include "core/zbuffer.hpp"

using namespace avis;

namespace {

Facet rect(int id, double x0, double y0, double x1, double y1, double z) {
    Facet f;
    f.id = id;
    f.rings = {{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}};
    return f;
}

// Three overlapping rectangles at depths -1, 0, 1 and an L-shaped hexagon (triangulated in several
// pieces); 4 pixels per world unit at 32x32, corners on multiples of 2 pixels.
Scene rectangles() {
    Scene s;
    s.facets.push_back(rect(0, -3, -3, 1, 1, 0));
    s.facets.push_back(rect(1, -1, -1, 3, 3, 1));
    s.facets.push_back(rect(2, -2, -2.5, 2, 0.5, -1));
    Facet l;
    l.id = 3;
    l.rings = {{{-3.5, 1.5, 0.5}, {-1.5, 1.5, 0.5}, {-1.5, 3, 0.5}, {-3, 3, 0.5}, {-3, 3.5, 0.5}, {-3.5, 3.5, 0.5}}};
    s.facets.push_back(l);
    return s;
}

Camera ortho_camera(const Scene& s) {
    CameraSpec spec;
    spec.eye = {0, 0, 4};
    spec.target = {0, 0, 0};
    spec.fov_deg = 90;  // h = 4 tan(45 deg) = 4: [-4, 4] maps onto 32 pixels
    spec.ortho = true;
    spec.width = spec.height = 32;
    return *make_camera(spec, s.bounds());
}

Frame zbuffer(const Scene& s, const Camera& cam, int n) {
    RenderOptions opt;
    opt.shading = ShadingMode::flat;
    opt.threads = 1;
    if (n > 1) opt.aa = AntiAlias{AAMode::ssaa, n};
    return render_samples(s, cam, opt, [](const RenderContext& sh, Stats& st) { return render_zbuffer(sh, st, 1); });
}

}  // namespace

TEST_CASE("peers: the triangle soup keeps every facet's id") {
    const Scene s = rectangles();
    const peers::TriangleSoup soup = peers::triangulate_scene(s);
    REQUIRE(soup.triangles() == 2 + 2 + 2 + 4);
    REQUIRE(soup.xyz.size() == 9 * soup.triangles());
    std::vector<int> count(4, 0);
    for (int id : soup.facet_id) ++count.at(id);
    CHECK(count == std::vector<int>{2, 2, 2, 4});
}

TEST_CASE("peers: agreement measures") {
    peers::PeerImage p;
    p.width = 2, p.height = 1;
    p.id = {3, -1};
    p.alpha = {1.f, 0.25f};
    Image ids(2, 1, 1), alpha(2, 1, 1);
    ids.data = {3.f, 0.f};
    alpha.data = {0.5f, 0.25f};
    CHECK(peers::ids_agreement(p, ids) == 0.5);
    CHECK(peers::alpha_mean_abs_diff(p, alpha) == 0.25);
    CHECK(std::isnan(peers::ids_agreement(p, Image(3, 1, 1))));
}

TEST_CASE("peers: Embree sees avis's view (ids at the centres, coverage at ssaa:n's samples)") {
    if (!peers::embree_built()) {
        auto e = peers::EmbreePeer::build({}, 1);
        REQUIRE_FALSE(e);
        CHECK(e.error().what().find("not built") != std::string::npos);
        return;
    }
    const Scene s = rectangles();
    const Camera cam = ortho_camera(s);
    auto emb = peers::EmbreePeer::build(peers::triangulate_scene(s), 1);
    REQUIRE(emb);
    for (int n : {1, 2}) {
        const Frame z = zbuffer(s, cam, n);
        const peers::EmbreePeer::Trace t = (*emb)->trace(cam, n);
        REQUIRE(t.image.width == 32);
        CHECK(peers::ids_agreement(t.image, z.ids) == 1.0);
        CHECK(peers::alpha_mean_abs_diff(t.image, z.alpha) == 0.0);
    }
    // The nearest rectangle wins where all three overlap: pixel (18, 14) is world (0.625, 0.375).
    const peers::EmbreePeer::Trace t = (*emb)->trace(cam, 1);
    CHECK(t.image.id[14 * 32 + 18] == 1);
    CHECK(t.image.id[0] == -1);
}

TEST_CASE("peers: llvmpipe sees avis's view (ids at 1 spp, MSAA coverage)") {
    if (!peers::gl_built()) {
        auto g = peers::GlPeer::create(32, 32, 1);
        REQUIRE_FALSE(g);
        CHECK(g.error().what().find("not built") != std::string::npos);
        return;
    }
    const Scene s = rectangles();
    const Camera cam = ortho_camera(s);
    auto g = peers::GlPeer::create(32, 32, 1);
    REQUIRE(g);
    (*g)->upload(peers::triangulate_scene(s));
    const Frame z = zbuffer(s, cam, 1);
    const peers::GlPeer::Frames one = (*g)->render(cam, 1, 1);
    CHECK(peers::ids_agreement(one.image, z.ids) == 1.0);
    CHECK(peers::alpha_mean_abs_diff(one.image, z.alpha) == 0.0);
    if ((*g)->max_samples() >= 4) {  // edges on pixel boundaries: every pixel is covered by all or none
        const peers::GlPeer::Frames ms = (*g)->render(cam, 4, 1);
        CHECK(ms.samples >= 4);
        CHECK(peers::alpha_mean_abs_diff(ms.image, z.alpha) == 0.0);
    }
    CHECK_FALSE(peers::GlPeer::create(1 << 20, 16, 1));  // beyond GL_MAX_RENDERBUFFER_SIZE: an error
}
