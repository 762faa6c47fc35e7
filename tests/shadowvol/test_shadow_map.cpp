// The shadow map (course: the two-pass z-buffer, "Si Zl > Z_Buffer_Ecl[xl][yl] alors le point est
// ombragé"): the light's frame aimed at the barycentre of the view pyramid's corners, the cube-map
// fallback, the bias, and agreement with the exact occlusion oracle (and the volumes) away from
// shadow edges.
#include "shadow_testing.hpp"

#include "shadowvol/shadow_map.hpp"
#include "shadowvol/volume_shadows.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::test;
using shadow::ShadowMap;

namespace {

Scene stage() {
    Scene sc;
    add_floor(sc);
    add_object(sc, box({-0.8, 0.4, -0.6}, {0.2, 1.2, 0.4}));
    Scene plate;
    add(plate, quad(0, {0.6, 1.6, -1.2}, {1.6, 1.6, -1.2}, {1.6, 1.6, 0.2}, {0.6, 1.6, 0.2}));
    add_object(sc, plate);
    return sc;
}

// The stage lit by `light`, seen at w x h from (2.5, 3, 4.5) with a flat-shaded render context, and its visible
// samples.
struct StageView {
    Scene sc;
    Camera cam;
    RenderContext sh;
    Stats st;
    Visible v;
    StageView(const Light& light, int w, int h)
        : sc(lit_stage(light)), cam(camera(sc, w, h, {2.5, 3, 4.5}, {0, 0.5, 0})), sh(sc, cam, ShadingMode::flat),
          v(visible(sh)) {}
    static Scene lit_stage(const Light& light) {
        Scene sc = stage();
        sc.lights = {light};
        return sc;
    }
};

struct MapCompare {
    size_t stable = 0, differ = 0;
    size_t acne = 0;  // of which the map shadows a lit point
};

// Samples whose oracle answer does not change within `delta` (away from shadow edges), and how many
// of them the map gets wrong.
MapCompare map_vs_oracle(const RenderContext& sh, const Visible& v, const std::vector<uint32_t>& mask, double delta) {
    MapCompare r;
    for_each_visible(sh.camera(), v, [&](size_t k, const Vec3& p, int winner) {
        for (size_t l = 0; l < sh.lights().size(); ++l) {
            if (near_boundary(sh.scene(), sh.lights()[l], p, winner, delta)) continue;
            ++r.stable;
            const bool in = shadow::occlusion(sh.scene(), sh.lights()[l], p, winner) == shadow::Occlusion::shadow;
            const bool m = (mask[k] >> l) & 1u;
            r.differ += in != m;
            r.acne += m && !in;
        }
    });
    return r;
}

}  // namespace

TEST_CASE("shadow map: the light's frame is aimed at the barycentre of the view pyramid", "[shadow][map]") {
    Scene sc = stage();
    sc.lights = {point_light({3, 6, 4})};
    const Camera cam = camera(sc, 64, 48, {3, 3, 6}, {0, 0.5, 0});
    const RenderContext sh(sc, cam, ShadingMode::flat);
    Stats st;
    const ShadowMap map(sh, ShadowOptions{ShadowMethod::map, 1e-3, 256}, st, 1);
    REQUIRE(map.views()[0].size() == 1);
    CHECK(st["shadows"]["cube_maps"] == 0);
    Vec3 B(0);
    const Mat4 inv = glm::inverse(cam.viewproj);
    for (int i = 0; i < 8; ++i) {
        const Vec4 w = inv * Vec4((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1, 1);
        B += Vec3(w) / w.w / 8.0;
    }
    const Camera& lc = map.views()[0][0].cam;
    const Vec3 b = Vec3(lc.view * Vec4(B, 1));
    CHECK(std::abs(b.x) < 1e-9 * glm::length(b));
    CHECK(std::abs(b.y) < 1e-9 * glm::length(b));
    CHECK(b.z < 0);
    // Every corner of the pyramid is inside the light's view.
    for (int i = 0; i < 8; ++i) {
        const Vec4 w = inv * Vec4((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1, 1);
        const Vec4 c = lc.clip(Vec3(w) / w.w);
        CHECK(std::abs(c.x) <= c.w);
        CHECK(std::abs(c.y) <= c.w);
    }
}

TEST_CASE("shadow map agrees with the oracle away from shadow edges", "[shadow][map]") {
    struct Case {
        const char* name;
        Light light;
        int cubes;
    };
    const std::vector<Case> cases = {{"point light", point_light({1.5, 5, 2}), 0},
                                     {"directional light", directional_light({-0.3, 1, 0.4}), 0},
                                     {"point light inside the view pyramid: cube map", point_light({0.5, 2.4, 1.5}), 1}};
    for (const Case& c : cases) {
        INFO(c.name);
        StageView view(c.light, 64, 48);
        auto& [sc, cam, sh, st, v] = view;
        const ShadowMap map(sh, ShadowOptions{ShadowMethod::map, 1e-3, 1024}, st, 2);  // the default bias
        CHECK(st["shadows"]["cube_maps"] == c.cubes);
        const MapCompare r = map_vs_oracle(sh, v, masks_of(map, sh, v, st, 2), 0.05);
        INFO("stable " << r.stable << ", differ " << r.differ << ", acne " << r.acne);
        CHECK(r.stable > 1500);
        CHECK(r.differ == 0);
        // The volumes agree with the map there as well (both agree with the oracle).
        const shadow::VolumeShadows vs(sh, st);
        CHECK(map_vs_oracle(sh, v, masks_of(vs, sh, v, st, 2), 0.05).differ == 0);
    }
}

TEST_CASE("shadow map: error against the volumes falls as the resolution grows", "[shadow][map]") {
    StageView view(point_light({1.5, 5, 2}), 96, 72);
    auto& [sc, cam, sh, st, v] = view;
    const shadow::VolumeShadows vs(sh, st);
    const std::vector<uint32_t> ref = masks_of(vs, sh, v, st, 2);
    std::vector<size_t> differ;
    for (int size : {64, 256, 1024}) {
        const ShadowMap map(sh, ShadowOptions{ShadowMethod::map, 2e-3, size}, st, 2);
        const std::vector<uint32_t> mask = masks_of(map, sh, v, st, 2);
        size_t d = 0;
        for (size_t k = 0; k < mask.size(); ++k) d += mask[k] != ref[k];
        differ.push_back(d);
    }
    INFO(differ[0] << " " << differ[1] << " " << differ[2]);
    CHECK(differ[0] > differ[1]);
    CHECK(differ[1] > differ[2]);
    CHECK(differ[2] < ref.size() / 100);
}

TEST_CASE("shadow map: a bias as deep as the scene lights everything", "[shadow][map]") {
    StageView view(point_light({1.5, 5, 2}), 32, 24);
    auto& [sc, cam, sh, st, v] = view;
    const ShadowMap low(sh, ShadowOptions{ShadowMethod::map, 1e-3, 256}, st, 1);
    const std::vector<uint32_t> mask = masks_of(low, sh, v, st, 1);
    size_t n = 0;
    for (uint32_t m : mask) n += m != 0;
    CHECK(n > 20);
    const ShadowMap high(sh, ShadowOptions{ShadowMethod::map, 1.0, 256}, st, 1);
    for (uint32_t m : masks_of(high, sh, v, st, 1)) CHECK(m == 0u);
}
