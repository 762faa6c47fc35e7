// Transforms and projection: the pinned camera (core/camera.hpp) and the classic viewing parameters.
#include "support.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

using namespace avis;

namespace {
Bounds unit_box() { return Bounds{Vec3(-1), Vec3(1)}; }
bool same(const Mat4& a, const Mat4& b) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (a[i][j] != b[i][j]) return false;
    return true;
}
}  // namespace

TEST_CASE("camera is glm::lookAt and glm::perspective with the vertical fov", "[camera]") {
    CameraSpec s;
    s.eye = {1, 2, 6};
    s.target = {0.1, -0.2, 0};
    s.up = {0, 1, 0};
    s.fov_deg = 50;
    s.width = 640;
    s.height = 480;
    auto cam = make_camera(s, unit_box());
    REQUIRE(cam.ok());
    CHECK(same(cam->view, glm::lookAt(s.eye, s.target, s.up)));
    CHECK(same(cam->proj, glm::perspective(glm::radians(50.0), 640.0 / 480.0, cam->near, cam->far)));
    // The target projects to the image centre; "up" is towards row 0.
    const Vec3 c = cam->raster(cam->clip(s.target));
    CHECK(c.x == Approx(320).margin(1e-9));
    CHECK(c.y == Approx(240).margin(1e-9));
    CHECK(cam->raster(cam->clip(s.target + Vec3(0, 0.5, 0))).y < 240);
    CHECK(cam->raster(cam->clip(s.target + glm::cross(s.target - s.eye, s.up))).x > 320);
    // The whole box is between near and far.
    for (int i = 0; i < 8; ++i) {
        const Vec3 p = cam->raster(cam->clip(unit_box().corner(i)));
        CHECK(p.z > -1);
        CHECK(p.z < 1);
    }
}

TEST_CASE("parallel projection (--ortho) is glm::ortho with h = |target - eye| tan(fov/2)", "[camera]") {
    CameraSpec s;
    s.eye = {0, 0, 5};
    s.target = {0, 0, 1};
    s.fov_deg = 40;
    s.width = 300;
    s.height = 200;
    s.ortho = true;
    auto cam = make_camera(s, unit_box());
    REQUIRE(cam.ok());
    const double h = 4 * std::tan(glm::radians(20.0)), a = 1.5;
    CHECK(same(cam->proj, glm::ortho(-h * a, h * a, -h, h, cam->near, cam->far)));
    // A point at the top edge of the view maps to row 0, whatever its depth.
    CHECK(cam->raster(cam->clip({0, h, 0.5})).y == Approx(0).margin(1e-9));
    CHECK(cam->raster(cam->clip({0, h, -0.9})).y == Approx(0).margin(1e-9));
}

TEST_CASE("fitted camera sees all 8 corners of the bounds, never cut by near or far", "[camera]") {
    for (bool ortho : {false, true})
        for (Bounds b : {unit_box(), Bounds{Vec3(-10, 0, -0.1), Vec3(30, 1, 0.1)}, Bounds{Vec3(1e6), Vec3(1e6 + 1e-3)}}) {
            CameraSpec s = fit_camera(b, 400, 300, 40, ortho);
            auto cam = make_camera(s, b);
            REQUIRE(cam.ok());
            for (int i = 0; i < 8; ++i) {
                const Vec4 c = cam->clip(b.corner(i));
                CHECK(c.w > 0);
                const Vec3 p = cam->raster(c);
                CHECK(p.x >= 0);
                CHECK(p.x <= 400);
                CHECK(p.y >= 0);
                CHECK(p.y <= 300);
                CHECK(p.z > -1);
                CHECK(p.z < 1);
            }
        }
}

TEST_CASE("eye inside the bounds: near is a small fraction of the scene, what is behind is clipped", "[camera]") {
    CameraSpec s;
    s.eye = {0, 0, 0};
    s.target = {0, 0, -1};
    auto cam = make_camera(s, unit_box());
    REQUIRE(cam.ok());
    CHECK(cam->near > 0);
    CHECK(cam->near < 0.01 * unit_box().diagonal());
    CHECK(cam->far >= 1.0);
    const Vec4 behind = cam->clip({0, 0, 0.5});
    CHECK(behind.w < 0);
}

TEST_CASE("classic viewing parameters give the same view as the equivalent look-at", "[camera]") {
    CameraSpec look;
    look.eye = {2, 1, 5};
    look.target = {0, 0, 0};
    look.fov_deg = 40;
    look.width = look.height = 256;
    auto a = make_camera(look, unit_box());
    REQUIRE(a.ok());
    const double d = glm::length(look.eye - look.target);
    const double h = d * std::tan(glm::radians(20.0));
    CameraSpec cl = look;
    ViewingParams v;
    v.vrp = look.target;
    v.cop = look.eye;
    v.vpn = glm::normalize(look.eye - look.target);
    v.vup = {0, 1, 0};
    v.umin = -h;
    v.umax = h;
    v.vmin = -h;
    v.vmax = h;
    v.f = 2;
    v.b = 2;
    cl.classic = v;
    auto b = make_camera(cl, unit_box());
    REQUIRE(b.ok());
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 50; ++i) {
        const Vec3 p(u(rng), u(rng), u(rng));
        const Vec3 ra = a->raster(a->clip(p)), rb = b->raster(b->clip(p));
        CHECK(ra.x == Approx(rb.x).margin(1e-9));
        CHECK(ra.y == Approx(rb.y).margin(1e-9));
    }
    // An off-axis window shifts the image: the VRP is no longer at the centre.
    cl.classic->umin = 0;
    cl.classic->umax = 2 * h;
    auto c = make_camera(cl, unit_box());
    REQUIRE(c.ok());
    CHECK(c->raster(c->clip(look.target)).x == Approx(0).margin(1e-9));
    // Parallel projection along -VPN.
    cl.classic->parallel = true;
    REQUIRE(make_camera(cl, unit_box()).ok());
}

TEST_CASE("camera errors are values", "[camera]") {
    CameraSpec s;
    s.eye = s.target = {1, 1, 1};
    CHECK_FALSE(make_camera(s, unit_box()).ok());
    s.eye = {1, 1, 5};
    s.up = {0, 0, 1};
    s.target = {1, 1, 0};
    CHECK_FALSE(make_camera(s, unit_box()).ok());
    s.up = {0, 1, 0};
    s.width = 0;
    CHECK_FALSE(make_camera(s, unit_box()).ok());
    s.width = 10;
    s.eye.x = std::nan("");
    CHECK_FALSE(make_camera(s, unit_box()).ok());
    CameraSpec c;
    c.classic = ViewingParams{};
    c.classic->vpn = {0, 0, 0};
    CHECK_FALSE(make_camera(c, unit_box()).ok());
}

TEST_CASE("homogeneous transforms compose and invert", "[camera][transform]") {
    const Vec3 axis = glm::normalize(Vec3(1, 2, 3));
    const Mat4 m = glm::translate(Mat4(1.0), Vec3(1, -2, 3)) * glm::rotate(Mat4(1.0), 0.7, axis) *
                   glm::scale(Mat4(1.0), Vec3(2, 3, 4));
    const Mat4 inv = glm::inverse(m);
    const Vec4 p(0.3, -0.4, 0.5, 1);
    const Vec4 q = inv * (m * p);
    CHECK(q.x == Approx(p.x));
    CHECK(q.y == Approx(p.y));
    CHECK(q.z == Approx(p.z));
    // A rotation about an axis keeps the axis and the length.
    const Vec3 r = Vec3(glm::rotate(Mat4(1.0), 1.1, axis) * Vec4(axis, 0));
    CHECK(glm::length(r - axis) < 1e-12);
    const Vec3 x = Vec3(glm::rotate(Mat4(1.0), glm::radians(90.0), Vec3(0, 0, 1)) * Vec4(1, 0, 0, 0));
    CHECK(glm::length(x - Vec3(0, 1, 0)) < 1e-12);
}
