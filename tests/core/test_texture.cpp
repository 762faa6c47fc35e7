// Texture mapping: the inverse mapping against a closed-form plane, each filter's level choice
// and weights, wrap modes, the exact reference, and rendering (ids unchanged by textures).
#include "core/exact/exact_render.hpp"
#include "core/fill.hpp"
#include "core/io/image.hpp"
#include "core/render.hpp"
#include "core/shading.hpp"
#include "core/texture.hpp"
#include "core/zbuffer.hpp"
#include "io_test_util.hpp"
#include "scanline/scanline.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::test;

namespace {

// A w x h texture whose texel (i, j) is (i, j, i * h + j) / (w * h): every texel distinct.
Texture ramp(int w, int h, TextureWrap wrap = TextureWrap::repeat) {
    std::vector<Vec3> t(size_t(w) * h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) t[size_t(j) * w + i] = Vec3(i, j, i * h + j) / double(w * h);
    return Texture("ramp", w, h, std::move(t), wrap);
}

bool close(const Vec3& a, const Vec3& b, double tol = 1e-12) { return glm::length(a - b) <= tol; }

// A square [0, 4]^2 on z = 0 with uv = (x, y) / 4, seen in perspective at a grazing angle.
Scene textured_plane(int texture_size = 8) {
    Scene s;
    std::vector<Vec3> t(size_t(texture_size) * texture_size);
    for (int j = 0; j < texture_size; ++j)
        for (int i = 0; i < texture_size; ++i) t[size_t(j) * texture_size + i] = Vec3((i + j) % 2);
    s.textures.push_back(std::make_shared<Texture>("checker", texture_size, texture_size, std::move(t)));
    Material m;
    m.texture = 0;
    m.color = Vec3(1);
    m.ka = 1, m.kd = 0, m.ks = 0;
    s.materials.push_back(m);
    Facet f;
    f.id = 0;
    f.material = 1;
    f.rings = {{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}}};
    f.uvs = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    s.facets.push_back(f);
    s.objects.push_back(Object{"plane", Mat4(1.0), 0, 1});
    return s;
}

Camera grazing_camera(const Scene& s) {
    CameraSpec spec;
    spec.eye = Vec3(2, -1.5, 1.2);
    spec.target = Vec3(2, 2, 0);
    spec.up = Vec3(0, 0, 1);
    spec.width = 48, spec.height = 32;
    spec.fov_deg = 60;
    auto cam = make_camera(spec, s.bounds());
    REQUIRE(cam.ok());
    return *cam;
}

}  // namespace

TEST_CASE("the inverse mapping is the closed-form plane's under perspective", "[texture]") {
    const Scene s = textured_plane();
    const Camera cam = grazing_camera(s);
    RenderContext ctx(s, cam, ShadingMode::phong);
    const UvMap& map = ctx.uv_map(0);
    REQUIRE(map.valid);
    ScreenFacet sf;
    REQUIRE(ctx.project(0, sf));
    const Mat4 inv = glm::inverse(cam.viewproj);
    int samples = 0;
    fill(sf, cam.width, 0, cam.height, [&](int i, int j, double, const Attr& a) {
        // The ray through the pixel centre meets z = 0 at (X, Y): uv = (X, Y) / 4.
        const double nx = 2 * (i + 0.5) / cam.width - 1, ny = 1 - 2 * (j + 0.5) / cam.height;
        const Vec4 p = inv * Vec4(nx, ny, -1, 1), q = inv * Vec4(nx, ny, 1, 1);
        const Vec3 P = Vec3(p) / p.w, Q = Vec3(q) / q.w;
        const Vec3 X = P + (Q - P) * (-P.z / (Q.z - P.z));
        const Vec2 expect(X.x / 4, X.y / 4);
        CHECK(glm::length(a.uv - expect) < 1e-9);  // fill's u/w, v/w, 1/w interpolation
        CHECK(glm::length(map.uv(Vec2(i + 0.5, j + 0.5)) - expect) < 1e-9);
        // The Jacobian against central differences of the closed form (a smooth map).
        const UvJacobian J = map.jacobian(Vec2(i + 0.5, j + 0.5));
        const double h = 1e-4;
        const Vec2 dx = (map.uv(Vec2(i + 0.5 + h, j + 0.5)) - map.uv(Vec2(i + 0.5 - h, j + 0.5))) / (2 * h);
        const Vec2 dy = (map.uv(Vec2(i + 0.5, j + 0.5 + h)) - map.uv(Vec2(i + 0.5, j + 0.5 - h))) / (2 * h);
        CHECK(std::abs(J.du_dx - dx.x) < 1e-7);
        CHECK(std::abs(J.dv_dx - dx.y) < 1e-7);
        CHECK(std::abs(J.du_dy - dy.x) < 1e-7);
        CHECK(std::abs(J.dv_dy - dy.y) < 1e-7);
        ++samples;
    });
    CHECK(samples > 200);
}

TEST_CASE("wrap modes: repeat and clamp", "[texture]") {
    const Texture r = ramp(4, 2), c = ramp(4, 2, TextureWrap::clamp);
    CHECK(r.texel(-1, 0) == r.texel(3, 0));
    CHECK(r.texel(5, -3) == r.texel(1, 1));
    CHECK(c.texel(-1, 0) == c.texel(0, 0));
    CHECK(c.texel(9, 7) == c.texel(3, 1));
    CHECK(r.nearest(Vec2(1.3, 0.2)) == r.nearest(Vec2(0.3, 0.2)));
    CHECK(c.nearest(Vec2(1.3, 0.2)) == c.texel(3, 0));
    // Bilinear at a texel centre is the texel; half-way between two is their mean.
    CHECK(close(r.bilinear(Vec2(1.5 / 4, 0.5 / 2)), r.texel(1, 0)));
    CHECK(close(r.bilinear(Vec2(2.0 / 4, 0.5 / 2)), (r.texel(1, 0) + r.texel(2, 0)) * 0.5));
    // Across the seam: repeat mixes the last and the first column, clamp keeps the last.
    CHECK(close(r.bilinear(Vec2(1.0, 0.25)), (r.texel(3, 0) + r.texel(0, 0)) * 0.5));
    CHECK(close(c.bilinear(Vec2(1.0, 0.25)), c.texel(3, 0)));
}

TEST_CASE("mipmap: the level is log2 max(Cu, Cv), linear between two bilinear levels", "[texture]") {
    const Texture t = ramp(16, 16);
    REQUIRE(t.mip_levels() == 5);
    CHECK(t.level_width(2) == 4);
    // Cu = sqrt(f'x^2 + g'x^2) in texels: (3, 4) / 16 per pixel -> 5; Cv = 2 -> level log2(5).
    UvJacobian J{3.0 / 16, 0, 4.0 / 16, 2.0 / 16};
    CHECK(t.mip_level(J) == Approx(std::log2(5.0)).epsilon(1e-15));
    // Magnification: level 0; beyond the top: the 1 x 1 level.
    CHECK(t.mip_level(UvJacobian{0.5 / 16, 0, 0, 0.5 / 16}) == 0);
    CHECK(t.mip_level(UvJacobian{100, 0, 0, 0}) == 4);
    // C = 4: level 2 exactly, whose texels are the means of 4 x 4 blocks.
    const UvJacobian J4{4.0 / 16, 0, 0, 4.0 / 16};
    const Vec2 uv(2.5 / 4, 1.5 / 4);  // the centre of texel (2, 1) of level 2
    Vec3 block(0);
    for (int j = 4; j < 8; ++j)
        for (int i = 8; i < 12; ++i) block += t.texel(i, j);
    CHECK(close(t.mipmap(uv, J4), block / 16.0));
    // C = 2^2.5: half of level 2, half of level 3.
    const UvJacobian Jh{std::pow(2.0, 2.5) / 16, 0, 0, 0};
    CHECK(close(t.mipmap(uv, Jh), (t.mip_bilinear(2, uv) + t.mip_bilinear(3, uv)) * 0.5));
    // The last level is the mean of the texture.
    Vec3 mean(0);
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) mean += t.texel(i, j);
    CHECK(close(t.mip_bilinear(4, Vec2(0.3, 0.7)), mean / 256.0));
    CHECK(t.mip_bytes() == (256 + 64 + 16 + 4 + 1) * sizeof(Vec3));
}

TEST_CASE("ripmap: levels along u and v separately, bilinear between four textures", "[texture]") {
    const Texture t = ramp(16, 16);
    // Footprint 8 texels along u, 1 along v: p = 3, q = 0 (the mipmap would blur v by 8 too).
    const UvJacobian J{8.0 / 16, 0, 0, 1.0 / 16};
    CHECK(t.rip_levels(J) == Vec2(3, 0));
    CHECK(t.mip_level(J) == 3);
    // The extents along u and v are max(|f'x|, |f'y|) and max(|g'x|, |g'y|).
    CHECK(t.rip_levels(UvJacobian{2.0 / 16, 4.0 / 16, 0.5 / 16, 0}) == Vec2(2, 0));
    // T(3, 0) texel (0, 5) is the mean of texels (0..7, 5).
    Vec3 row(0);
    for (int i = 0; i < 8; ++i) row += t.texel(i, 5);
    CHECK(close(t.ripmap(Vec2(0.5 / 2, 5.5 / 16), J), row / 8.0));
    // Between levels: weights (1 - fp)(1 - fq), fp (1 - fq), ... with fp = fq = 0.5.
    const UvJacobian Jh{std::pow(2.0, 1.5) / 16, 0, 0, std::pow(2.0, 2.5) / 16};
    const Vec2 l = t.rip_levels(Jh);
    CHECK(l.x == Approx(1.5).epsilon(1e-15));
    CHECK(l.y == Approx(2.5).epsilon(1e-15));
    CHECK(t.rip_bytes() == 31 * 31 * sizeof(Vec3));  // (2^5 - 1)^2 texels: about 4x
}

TEST_CASE("sat: the exact mean over the footprint's bounding rectangle, wrapped", "[texture]") {
    const Texture r = ramp(4, 4), c = ramp(4, 4, TextureWrap::clamp);
    Vec3 mean(0);
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) mean += r.texel(i, j);
    mean /= 16.0;
    CHECK(close(r.box_mean(0, 4, 0, 4), mean));
    CHECK(close(r.box_mean(1, 2, 2, 3), r.texel(1, 2)));
    CHECK(close(r.box_mean(1, 1.5, 2, 3), r.texel(1, 2)));
    CHECK(close(r.box_mean(1.5, 2.5, 2, 3), (r.texel(1, 2) + r.texel(2, 2)) * 0.5));
    // Repeat: whole periods and the seam.
    CHECK(close(r.box_mean(-4, 8, 3, 15), mean));
    CHECK(close(r.box_mean(-1, 1, 0, 1), (r.texel(3, 0) + r.texel(0, 0)) * 0.5));
    // Clamp: the edge texels extend.
    CHECK(close(c.box_mean(-2, 0, 0, 1), c.texel(0, 0)));
    CHECK(close(c.box_mean(3, 6, -3, 1), c.texel(3, 0)));
    CHECK(close(c.box_mean(-1, 1, 0, 1), c.texel(0, 0)));
    // The sample: a footprint of 2 x 1 texels around uv.
    CHECK(close(r.sat(Vec2(2.0 / 4, 2.5 / 4), UvJacobian{2.0 / 4, 0, 0, 1.0 / 4}),
                (r.texel(1, 2) + r.texel(2, 2)) * 0.5));
}

TEST_CASE("exact: the mean of the nearest texels over a raster polygon", "[texture]") {
    const Texture t = ramp(8, 8);
    // An affine map: u = x / 4, v = y / 8 (a pixel covers 2 x 1 texels).
    UvMap m;
    m.m[0] = Vec3(0.25, 0, 0), m.m[1] = Vec3(0, 0.125, 0), m.m[2] = Vec3(0, 0, 1);
    m.valid = true;
    const Ring2 px{{1, 3}, {2, 3}, {2, 4}, {1, 4}};
    CHECK(close(t.exact_mean(m, px), (t.texel(2, 3) + t.texel(3, 3)) * 0.5));
    // A triangle over one texel and a half: areas 1/2 each side of the line s = 3... weights by area.
    const Ring2 tri{{1, 3}, {2, 3}, {1, 4}};  // s in [2, 4], t in [3, 4]: half-areas 3/4 and 1/4
    CHECK(close(t.exact_mean(m, tri), t.texel(2, 3) * 0.75 + t.texel(3, 3) * 0.25));
    // Projective: the mean of a constant texture is the constant.
    const Texture k("k", 4, 4, std::vector<Vec3>(16, Vec3(0.25, 0.5, 0.75)));
    UvMap p;
    p.m[0] = Vec3(0.3, 0.1, 0.2), p.m[1] = Vec3(-0.05, 0.4, 0.1), p.m[2] = Vec3(0.02, 0.05, 1);
    p.valid = true;
    CHECK(close(k.exact_mean(p, Ring2{{0, 0}, {3, 0}, {3, 2}, {0, 2}}), Vec3(0.25, 0.5, 0.75), 1e-12));
}

TEST_CASE("non-power-of-two textures are resampled once for the pyramids", "[texture]") {
    const Texture t = ramp(6, 3);
    CHECK(t.mip_levels() == 4);  // 8 x 4 -> 4 x 2 -> 2 x 1 -> 1 x 1
    CHECK(t.level_width(0) == 8);
    CHECK(t.level_height(0) == 4);
    CHECK(t.level_height(3) == 1);
    // The other filters read the texture as it is.
    CHECK(t.nearest(Vec2(5.5 / 6, 0.5 / 3)) == t.texel(5, 0));
}

TEST_CASE("a textured render: every filter keeps the ids, sample colours follow the texture", "[texture]") {
    Scene s = textured_plane();
    const Camera cam = grazing_camera(s);
    Scene plain = s;
    plain.materials[1].texture = -1;
    RenderOptions opt;
    opt.shading = ShadingMode::flat;
    opt.threads = 1;
    const SampleRenderer zb = [](const RenderContext& ctx, Stats& st) { return render_zbuffer(ctx, st, 1); };
    const Frame ref = render_samples(plain, cam, opt, zb);
    for (TextureFilter f : {TextureFilter::none, TextureFilter::bilinear, TextureFilter::mipmap, TextureFilter::ripmap,
                            TextureFilter::sat, TextureFilter::exact}) {
        opt.texture_filter = f;
        const Frame fr = render_samples(s, cam, opt, zb);
        CHECK(fr.ids.data == ref.ids.data);
        // The checkerboard is black and white: every colour in [0, 1], both extremes present
        // with the nearest texel.
        float lo = 1, hi = 0;
        for (float v : fr.color.data) lo = std::min(lo, v), hi = std::max(hi, v);
        CHECK(lo >= 0);
        CHECK(hi <= 1);
        if (f == TextureFilter::none) {
            CHECK(lo == 0);
            CHECK(hi == 1);
        }
    }
}

TEST_CASE("PNG textures: sRGB decoded to linear, v = 0 at the bottom row; bad files named", "[texture][io]") {
    const auto dir = temp_dir("texture_png");
    Image img(2, 2, 3);
    // Top row: red, green; bottom row: blue, mid grey 0.5 (linear, encoded to sRGB on writing).
    const float px[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0.5f}};
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c) img.at(k % 2, k / 2)[c] = px[k][c];
    auto png = encode_png(img);
    REQUIRE(png.ok());
    const std::string path = write_file(dir, "t.png", *png);
    auto t = load_texture(path);
    REQUIRE(t.ok());
    CHECK((*t)->texel(0, 1) == Vec3(1, 0, 0));
    CHECK((*t)->texel(0, 0) == Vec3(0, 0, 1));
    CHECK(std::abs((*t)->texel(1, 0).x - 0.5) < 5e-3);  // 8-bit sRGB round trip
    auto lin = load_texture(path, true);
    REQUIRE(lin.ok());
    CHECK(std::abs((*lin)->texel(1, 0).x - srgb_encode(0.5)) < 3e-3);
    auto missing = load_texture((dir / "none.png").string());
    REQUIRE(!missing.ok());
    CHECK_THAT(missing.error().what(), Catch::Contains("none.png"));
    const std::string junk = write_file(dir, "junk.png", "not a png at all");
    auto bad = load_texture(junk);
    REQUIRE(!bad.ok());
    CHECK_THAT(bad.error().what(), Catch::Contains("junk.png"));
}

TEST_CASE("exact coverage (aa exact): the texture over each exact visible piece", "[texture][exact]") {
    Scene s = textured_plane();
    const Camera cam = grazing_camera(s);
    RenderContext ctx(s, cam, ShadingMode::flat);
    Stats st;
    const VisibleMap map = scanline_exact_map(ctx, st);
    const Texture& tex = *s.textures[0];
    const UvMap& uvm = ctx.uv_map(0);
    ctx.set_texture_filter(TextureFilter::exact);
    const Frame fr = render_exact(map, ctx, 1);
    int whole = 0, split = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            const size_t p = size_t(y) * cam.width + x;
            if (map.begin(p) + 1 != map.end(p)) continue;  // one region: all of the pixel, or a part of it
            const VisibleRegion& r = map.regions[map.begin(p)];
            Ring2 ring;
            map.ring(p, r, ring);
            // Lit by the ambient term only: the colour is the texture's mean over the piece, times
            // ka Ia (the piece's own area weights it; the background fills the rest).
            const double a = map.area(p, r);
            const Vec3 expect = tex.exact_mean(uvm, ring) * s.materials[1].ka * a;
            const float* c = fr.color.at(x, y);
            CHECK(std::abs(c[0] - expect.x) < 1e-6);
            ++(a == 1 ? whole : split);
        }
    CHECK(whole > 100);
    CHECK(split > 10);
}
