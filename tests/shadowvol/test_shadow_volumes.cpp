// Shadow volumes and the counter (course: OMBRES PORTEES, volumes d'ombre): the course's worked
// example with every count C checked, the exact C0 (eye outside, inside one and inside two volumes;
// a near plane crossing a volume boundary), a light in a facet's plane, open and closed meshes,
// and the counter against the exact ray-cast occlusion oracle at every sample.
#include "shadow_testing.hpp"
#include "support.hpp"

#include "core/generators.hpp"
#include "shadowvol/predicates.hpp"
#include "shadowvol/shadowvol.hpp"
#include "shadowvol/volume_shadows.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace avis;
using namespace avis::test;
using shadow::VolumeShadows;

namespace {

// The worked example on one ray. The light is at L = (0, 10, -10); two occluders Q1 (y = 5) and Q2
// (y = 2.5), wide in x, cast volumes that cross the ray y = 0 (the eye looks down -z along it) in
// z intervals; a wall at z = -20 receives what is left. Q1 spans z in [-9, -8] and shades z in
// [-8, -6] of the ray ("disjoint") or spans [-9, -7] and shades [-8, -4] ("overlapping"); Q2 spans
// [-5.5, -4] -> [-4, -2], or [-7, -4] -> [-6, -2]. (Shadow of height y at height 0 from L:
// z0 = -10 + (z + 10) * 10 / (10 - y).)
Scene course_scene(bool overlapping) {
    Scene sc;
    const double q1a = overlapping ? -9 : -9, q1b = overlapping ? -7 : -8;
    const double q2a = overlapping ? -7 : -5.5, q2b = -4;
    add(sc, quad(0, {-10, 5, q1a}, {10, 5, q1a}, {10, 5, q1b}, {-10, 5, q1b}));      // Q1
    add(sc, quad(0, {-10, 2.5, q2a}, {10, 2.5, q2a}, {10, 2.5, q2b}, {-10, 2.5, q2b}));  // Q2
    add(sc, quad(0, {-30, -30, -20}, {30, -30, -20}, {30, 30, -20}, {-30, 30, -20}));  // the wall
    // A speck far behind the eyes, so that they are inside the scene's bounds (near is then small).
    add(sc, triangle(0, {29, -29, 5}, {29.1, -29, 5}, {29, -29.1, 5}));
    sc.lights = {point_light({0, 10, -10})};
    return sc;
}

// The flat-shaded render context of a scene seen by `cam` and its shadow volumes, built with the stats `st`.
struct VolumeRun {
    RenderContext sh;
    Stats st;
    VolumeShadows vs;
    VolumeRun(const Scene& sc, const Camera& cam) : sh(sc, cam, ShadingMode::flat), vs(sh, st) {}
    // The counter's masks at the visible samples (two threads) against the exact oracle.
    OracleCompare vs_oracle() { return shadows_vs_oracle(vs, sh, st); }
};

struct RayCase {
    double z;   // the point (0, 0, z) on the ray
    int count;  // its hand-computed C
};

// Counts C at points of the central ray (an 11 x 11 raster: pixel (5, 5)'s centre is ndc (0, 0)).
void check_ray(bool overlapping, double eye_z, int c0, const std::vector<RayCase>& cases) {
    INFO("overlapping " << overlapping << ", eye at z = " << eye_z);
    const Scene sc = course_scene(overlapping);
    const Camera cam = camera(sc, 11, 11, {0, 0, eye_z}, {0, 0, eye_z - 1});
    VolumeRun run(sc, cam);
    const VolumeShadows& vs = run.vs;
    CHECK(vs.volumes().eye_count[0] == c0);             // C0: volumes containing the eye
    CHECK(vs.start_count(0, 5.5, 5.5) == c0);           // ... and the ray's start on the near plane
    CHECK(vs.volumes().per_pixel[0].empty());
    INFO("near = " << cam.near);
    CHECK(run.st["shadows"]["volumes_containing_eye"] == c0);
    for (const RayCase& rc : cases) {
        INFO("P = (0, 0, " << rc.z << ")");
        const Vec3 p(0, 0, rc.z);
        std::vector<int> winner(121, -1);
        std::vector<double> depth(121, 1.0);
        winner[5 * 11 + 5] = 2;  // seen in front of the wall: no polygon of the wall counts
        depth[5 * 11 + 5] = cam.raster(cam.clip(p)).z;
        REQUIRE(depth[5 * 11 + 5] > -1);  // beyond the near plane
        CHECK(vs.counts(0, winner, depth, 1)[5 * 11 + 5] == rc.count);  // rasterized counter
        CHECK(vs.count_at(0, p) == rc.count);                            // exact count at p
        const bool shadowed = shadow::occlusion(sc, sc.lights[0], p) == shadow::Occlusion::shadow;
        CHECK(shadowed == (rc.count > 0));                               // the oracle
    }
}

}  // namespace

TEST_CASE("course example: eye outside every volume", "[shadow][course]") {
    // P1: C0 = 0, C = 0 + 1 = 1 (inside the first volume met).
    // P2: C0 = 0, C = 0 + 1 - 1 + 1 = 1 (through one volume, into the next).
    // P3: C0 = 0, C = 0 + 1 - 1 + 1 - 1 = 0 (behind both).
    check_ray(false, 0, 0, {{-1, 0}, {-3, 1} /*P1*/, {-5, 0}, {-7, 1} /*P2*/, {-9, 0} /*P3*/});
    // Overlapping volumes: inside both, C = 0 + 1 + 1 = 2; past the first, 0 + 1 + 1 - 1 = 1.
    check_ray(true, 0, 0, {{-1, 0}, {-3, 1}, {-5, 2}, {-7, 1}, {-9, 0}});
}

TEST_CASE("course example: eye inside one volume", "[shadow][course]") {
    // P5: C0 = 1, C = 1 + 0 = 1 (still in the volume of the eye).
    // Leaving it: 1 - 1 = 0; into the next: 1 - 1 + 1 = 1; out of it: 1 - 1 + 1 - 1 = 0.
    check_ray(false, -3, 1, {{-3.5, 1} /*P5*/, {-5, 0}, {-7, 1}, {-9, 0}});
    // P6: C0 = 1, C = 1 + 1 = 2 (entering a second volume).
    check_ray(true, -3, 1, {{-3.5, 1} /*P5*/, {-5, 2} /*P6*/, {-7, 1}, {-9, 0}});
    // The course's P4 (C0 = 1, C = 1 - 1 - 1 = -1) would leave two volumes while the eye is inside
    // only one of them: with closed volumes every exit along the ray follows an entry or is counted
    // in C0, so C >= 0 always; P4 would need C0 = 2 (then C = 2 - 1 - 1 = 0, see below).
}

TEST_CASE("course example: eye inside two volumes", "[shadow][course]") {
    // C0 = 2; leaving one: 2 - 1 = 1; leaving both: 2 - 1 - 1 = 0 (the corrected P4).
    check_ray(true, -5, 2, {{-5.5, 2}, {-7, 1}, {-9, 0}});
}

TEST_CASE("polygon signs and C0 are exact predicates on input points", "[shadow]") {
    const Scene sc = course_scene(true);
    const Camera cam = camera(sc, 11, 11, {0, 0, 0}, {0, 0, -1});
    VolumeRun run(sc, cam);
    const VolumeShadows& vs = run.vs;
    // Four per-facet volumes (the scene is open): four quads and a cap each for the quads, three
    // and a cap for the speck.
    REQUIRE(vs.volumes().volumes.size() == 4);
    CHECK(vs.polygons().size() == 19);
    CHECK(run.st["shadows"]["open_fallback"] == 1);
    const Vec3 L = sc.lights[0].position;
    for (size_t k = 0; k < vs.polygons().size(); ++k) {
        const ShadowPolygon& p = vs.polygons()[k];
        // The caster's centre (a constructed point, far from every plane used here) is inside the
        // volume's side of each quad's plane; caps have the light's side outside.
        Vec3 c(0);
        for (const Vec3& q : sc.facets[p.caster].rings[0]) c += q / double(sc.facets[p.caster].rings[0].size());
        if (vs.volumes().quad[k]) {
            const int in = shadow::orient(L, p.ring[0], p.ring[1], c), eye = shadow::orient(L, p.ring[0], p.ring[1], cam.eye);
            CHECK(p.sign == (eye == in ? -1 : 1));
        } else {
            const int l = shadow::orient(p.ring[0], p.ring[1], p.ring[2], L);
            const int eye = shadow::orient(p.ring[0], p.ring[1], p.ring[2], cam.eye);
            CHECK(p.sign == (eye == l ? 1 : -1));
        }
    }
}

TEST_CASE("near plane crossing a volume boundary: C0 per pixel", "[shadow][near]") {
    // Q2's volume boundary through the light and Q2's edge z = -4 meets the ray y = 0 at z = -2 and
    // is the plane z = -2 - 0.8 y. Put the eye just in front of it so that the near rectangle
    // straddles it.
    const Scene sc = course_scene(true);
    Camera cam = camera(sc, 41, 31, {0, 0, -2}, {0, 0, -3});
    cam = camera(sc, 41, 31, {0, 0, -2 + cam.near}, {0, 0, -3 + cam.near});
    VolumeRun run(sc, cam);
    REQUIRE(run.vs.volumes().per_pixel[0].size() == 1);
    CHECK(run.st["shadows"]["per_pixel_volumes"] == 1);
    // The start count at each pixel centre is exactly whether its near point is in Q2's shadow.
    int inside = 0, outside = 0;
    for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
            const Vec3 n = shadow::near_point(cam, i + 0.5, j + 0.5);
            const auto o = shadow::occlusion(sc, sc.lights[0], n);
            REQUIRE(o != shadow::Occlusion::tie);
            const int c0 = run.vs.start_count(0, i + 0.5, j + 0.5);
            CHECK(c0 == (o == shadow::Occlusion::shadow ? 1 : 0));
            (c0 ? inside : outside)++;
        }
    CHECK(inside > 0);
    CHECK(outside > 0);
    // The wall behind is lit (the occluders' shadows fall towards +z): where the ray starts inside
    // Q2's volume (C0 = 1), the counter must leave it through Q2's polygons (C = 0).
    const Visible v = visible(run.sh);
    const OracleCompare r = compare_with_oracle(run.sh, v, masks_of(run.vs, run.sh, v, run.st, 1), 1e-6);
    CHECK(r.samples == size_t(cam.width) * cam.height);
    CHECK(r.shadowed == 0);
    CHECK(r.differ == 0);
}

TEST_CASE("a light in a facet's plane: the facet casts nothing, consistently", "[shadow][degenerate]") {
    Scene sc;
    add(sc, quad(0, {-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}));         // floor, facing +y
    add(sc, quad(0, {0, 0.5, -1}, {0, 0.5, 1}, {0, 2, 1}, {0, 2, -1}));        // a fin in the plane x = 0
    add(sc, quad(0, {-1, 1, -1}, {-0.5, 1, -1}, {-0.5, 1, 1}, {-1, 1, 1}));    // a plate beside it
    sc.lights = {point_light({0, 4, 0.3})};                                  // in the fin's plane
    const Camera cam = camera(sc, 64, 48, {2.5, 3, 5}, {0, 0.5, 0});
    VolumeRun run(sc, cam);
    CHECK(run.st["shadows"]["pieces_in_light_plane"] == 1);
    for (const ShadowPolygon& p : run.vs.polygons()) CHECK(p.caster != 1);
    const OracleCompare r = run.vs_oracle();
    CHECK(r.shadowed > 50);
    CHECK(r.differ == r.near);
    CHECK(r.differ <= r.samples / 100);
}

TEST_CASE("closed meshes use silhouettes, open ones fall back per facet; both match the oracle", "[shadow][mesh]") {
    for (const bool open : {false, true}) {
        INFO((open ? "open box" : "closed box"));
        Scene sc;
        add_floor(sc);
        add_object(sc, box({-0.5, 0.5, -0.5}, {0.5, 1.5, 0.5}, open));
        sc.lights = {point_light({1.2, 4, 0.7}), directional_light({-0.4, 1, 0.3})};
        const Camera cam = camera(sc, 64, 48, {2, 3.5, 5}, {0, 0.5, 0});
        VolumeRun run(sc, cam);
        CHECK(run.st["shadows"]["closed_meshes"] == (open ? 0 : 2));
        CHECK(run.st["shadows"]["silhouette_edges"] == (open ? 0u : 12u));  // 6 per light for a box
        const OracleCompare r = run.vs_oracle();
        CHECK(r.shadowed > 100);
        CHECK(r.differ == r.near);
        CHECK(r.differ <= r.samples / 100);
    }
}

TEST_CASE("a light inside a closed mesh: per-facet volumes", "[shadow][mesh]") {
    Scene sc;
    add_object(sc, box({-2, -2, -2}, {2, 2, 2}));
    Scene inner;
    add(inner, quad(0, {-0.5, 0, -0.5}, {0.5, 0, -0.5}, {0.5, 0, 0.5}, {-0.5, 0, 0.5}));
    add_object(sc, inner);
    sc.lights = {point_light({0.1, 1, 0.2})};
    const Camera cam = camera(sc, 48, 48, {0.3, 0.4, 1.5}, {0, -1, 0});  // inside the box too
    VolumeRun run(sc, cam);
    CHECK(run.st["shadows"]["light_inside_closed"] == 1);
    const OracleCompare r = run.vs_oracle();
    CHECK(r.shadowed > 50);
    CHECK(r.differ == r.near);
}

TEST_CASE("counter against the ray-cast oracle on random scenes", "[shadow][oracle]") {
    for (unsigned seed : {1u, 2u, 3u}) {
        for (const bool ortho : {false, true}) {
            INFO("seed " << seed << (ortho ? " ortho" : " perspective"));
            Scene sc = gen::random_triangles(25, seed, 0.6);
            add(sc, quad(0, {-2, -1.2, -2}, {-2, -1.2, 2}, {2, -1.2, 2}, {2, -1.2, -2}));
            std::mt19937 rng(seed);
            std::uniform_real_distribution<double> u(-1, 1);
            sc.lights = {point_light({u(rng), 3, u(rng)}), point_light({2.5, u(rng), 1.5}),
                         directional_light({u(rng), 1, u(rng)})};
            const Camera cam = camera(sc, 48, 40, {0.7, 1.5, 4}, {0, -0.3, 0}, ortho);
            const RenderContext sh(sc, cam, ShadingMode::flat);
            Stats st;
            auto made = make_shadows(sh, ShadowOptions{ShadowMethod::volume}, st);
            REQUIRE(made.ok());
            const Visible v = visible(sh);
            const std::vector<uint32_t> mask = masks_of(**made, sh, v, st, 2);
            const OracleCompare r = compare_with_oracle(sh, v, mask, 1e-6);
            CHECK(r.shadowed > 100);
            CHECK(r.differ == r.near);
            CHECK(r.differ <= r.samples / 200);
            CHECK(masks_of(**made, sh, v, st, 1) == mask);  // the same masks with one thread
        }
    }
}

TEST_CASE("closed icosphere and torus: silhouette counts match the oracle", "[shadow][mesh]") {
    for (int which = 0; which < 2; ++which) {
        Scene sc;
        add_floor(sc, -1.5);
        add_object(sc, which == 0 ? gen::icosphere(2) : gen::torus(16, 8));
        sc.lights = {point_light({1, 4, 2})};
        const Camera cam = camera(sc, 64, 48, {1.5, 2.5, 4.5}, {0, -0.5, 0});
        VolumeRun run(sc, cam);
        CHECK(run.st["shadows"]["closed_meshes"] == 1);
        const OracleCompare r = run.vs_oracle();
        CHECK(r.shadowed > 100);
        CHECK(r.differ == r.near);
        CHECK(r.differ <= r.samples / 100);
    }
}

TEST_CASE("make_shadows: too many lights is an error", "[shadow]") {
    Scene sc = course_scene(false);
    for (int i = 0; i < kMaxShadowLights; ++i) sc.lights.push_back(point_light({0, 10 + i, -10}));
    const Camera cam = camera(sc, 8, 8, {0, 0, 0}, {0, 0, -1});
    const RenderContext sh(sc, cam, ShadingMode::flat);
    Stats st;
    const auto r = make_shadows(sh, ShadowOptions{ShadowMethod::volume}, st);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("at most 32") != std::string::npos);
    const auto none = make_shadows(sh, ShadowOptions{ShadowMethod::none}, st);
    REQUIRE(none.ok());
    CHECK(*none == nullptr);
}

TEST_CASE("orient on points at infinity", "[shadow][predicates]") {
    using shadow::HPoint;
    using shadow::orient;
    const HPoint a = HPoint::finite({0, 0, 0}), b = HPoint::finite({1, 0, 0}), c = HPoint::finite({0, 1, 0});
    CHECK(orient(a, b, c, HPoint::finite({0.3, 0.2, 1})) == 1);
    CHECK(orient(a, b, c, HPoint::finite({0.3, 0.2, -1e-300})) == -1);
    CHECK(orient(a, b, c, HPoint::at_infinity({5, -3, 1e-200})) == 1);  // the direction's side
    CHECK(orient(a, b, c, HPoint::at_infinity({5, -3, 0})) == 0);
    // The plane through a direction and an edge: orient(L, a, b, x) with L at infinity.
    const HPoint L = HPoint::at_infinity({0, 0, 1});
    CHECK(orient(L, a, b, c) == -orient(a, b, c, L));  // a cyclic shift of four arguments: odd
    CHECK(orient(L, a, b, HPoint::finite({7, 0, 123})) == 0);
    // Near-degenerate: one ulp off the plane.
    CHECK(orient(a, b, c, HPoint::finite({1e17, 1e17, std::nextafter(0.0, 1.0)})) == 1);
}

TEST_CASE("regression: caps whose cone passes through the near rectangle are not counted per pixel", "[shadow][near]") {
    // Found on fandisk at 400x300 with the light behind the eye: the near plane lies just before the
    // mesh and the cones from the light through the caps cross the near rectangle on the light's
    // side of the caps. Per-half-space tests alone left 5097 of 6276 caps per pixel (37 s of
    // classify); on this icosphere they leave 36.
    Scene sc;
    add_object(sc, gen::icosphere(3));
    sc.lights = {point_light({3.5, 0.5, 2.5})};
    const Camera cam = camera(sc, 64, 48, {0.6, 0.5, 1.9}, {0, 0, 0});
    REQUIRE(cam.near > 0.5);  // close to the sphere
    VolumeRun run(sc, cam);
    CHECK(run.st["shadows"]["closed_meshes"] == 1);
    CHECK(run.st["shadows"]["per_pixel_caps"] == 0);
    const OracleCompare r = run.vs_oracle();
    CHECK(r.shadowed > 20);
    CHECK(r.differ == r.near);
}

TEST_CASE("a light in the plane of a closed mesh's face: silhouettes stay consistent", "[shadow][degenerate]") {
    Scene sc;
    add_floor(sc);
    add_object(sc, box({-0.5, 0.5, -0.5}, {0.5, 1.5, 0.5}));
    sc.lights = {point_light({2.0, 1.5, 0.3}),   // in the plane of the top face (y = 1.5)
                 point_light({0.5, 3.0, 2.0})};  // in the plane of the +x face
    const Camera cam = camera(sc, 64, 48, {2, 3.5, 5}, {0, 0.5, 0});
    VolumeRun run(sc, cam);
    CHECK(run.st["shadows"]["closed_meshes"] == 2);
    CHECK(run.st["shadows"]["pieces_in_light_plane"] == 2);
    const OracleCompare r = run.vs_oracle();
    CHECK(r.shadowed > 100);
    // Every point of the top face is an exact tie for the first light: its segment to the light lies
    // in the face's plane and runs along the box's top edges. Only ties may differ.
    CHECK(r.differ == r.near);
}
