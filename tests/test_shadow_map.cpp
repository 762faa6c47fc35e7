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
    Scene floor;
    add(floor, quad(0, {-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}));
    add_object(sc, floor);
    add_object(sc, box({-0.8, 0.4, -0.6}, {0.2, 1.2, 0.4}));
    Scene plate;
    add(plate, quad(0, {0.6, 1.6, -1.2}, {1.6, 1.6, -1.2}, {1.6, 1.6, 0.2}, {0.6, 1.6, 0.2}));
    add_object(sc, plate);
    return sc;
}

struct MapCompare {
    size_t stable = 0, differ = 0;
    size_t acne = 0;  // of which the map shadows a lit point
};

// Samples whose oracle answer does not change within `delta` (away from shadow edges), and how many
// of them the map gets wrong.
MapCompare map_vs_oracle(const Shader& sh, const Visible& v, const std::vector<uint32_t>& mask, double delta) {
    MapCompare r;
    const Camera& cam = sh.camera();
    for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
            const size_t k = size_t(j) * cam.width + i;
            if (v.winner[k] < 0) continue;
            const Vec3 p = world_at(cam, i + 0.5, j + 0.5, v.depth[k]);
            for (size_t l = 0; l < sh.lights().size(); ++l) {
                if (near_boundary(sh.scene(), sh.lights()[l], p, v.winner[k], delta)) continue;
                ++r.stable;
                const bool in = shadow::occlusion(sh.scene(), sh.lights()[l], p, v.winner[k]) == shadow::Occlusion::shadow;
                const bool m = (mask[k] >> l) & 1u;
                r.differ += in != m;
                r.acne += m && !in;
            }
        }
    return r;
}

}  // namespace

TEST_CASE("shadow map: the light's frame is aimed at the barycentre of the view pyramid", "[shadow][map]") {
    Scene sc = stage();
    sc.lights = {point_light({3, 6, 4})};
    const Camera cam = look(sc, 64, 48, {3, 3, 6}, {0, 0.5, 0});
    const Shader sh(sc, cam, ShadingMode::flat);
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
        Scene sc = stage();
        sc.lights = {c.light};
        const Camera cam = look(sc, 64, 48, {2.5, 3, 4.5}, {0, 0.5, 0});
        const Shader sh(sc, cam, ShadingMode::flat);
        Stats st;
        const ShadowMap map(sh, ShadowOptions{ShadowMethod::map, 1e-3, 1024}, st, 2);  // the default bias
        CHECK(st["shadows"]["cube_maps"] == c.cubes);
        const Visible v = visible(sh);
        std::vector<uint32_t> mask;
        map.classify(sh, ProjectedScene{}, v.winner, v.depth, mask, st, 2);
        const MapCompare r = map_vs_oracle(sh, v, mask, 0.05);
        INFO("stable " << r.stable << ", differ " << r.differ << ", acne " << r.acne);
        CHECK(r.stable > 1500);
        CHECK(r.differ == 0);
        // The volumes agree with the map there as well (both agree with the oracle).
        const shadow::VolumeShadows vs(sh, st);
        std::vector<uint32_t> vm;
        vs.classify(sh, ProjectedScene{}, v.winner, v.depth, vm, st, 2);
        CHECK(map_vs_oracle(sh, v, vm, 0.05).differ == 0);
    }
}

TEST_CASE("shadow map: error against the volumes falls as the resolution grows", "[shadow][map]") {
    Scene sc = stage();
    sc.lights = {point_light({1.5, 5, 2})};
    const Camera cam = look(sc, 96, 72, {2.5, 3, 4.5}, {0, 0.5, 0});
    const Shader sh(sc, cam, ShadingMode::flat);
    Stats st;
    const Visible v = visible(sh);
    const shadow::VolumeShadows vs(sh, st);
    std::vector<uint32_t> ref;
    vs.classify(sh, ProjectedScene{}, v.winner, v.depth, ref, st, 2);
    std::vector<size_t> differ;
    for (int size : {64, 256, 1024}) {
        const ShadowMap map(sh, ShadowOptions{ShadowMethod::map, 2e-3, size}, st, 2);
        std::vector<uint32_t> mask;
        map.classify(sh, ProjectedScene{}, v.winner, v.depth, mask, st, 2);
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
    Scene sc = stage();
    sc.lights = {point_light({1.5, 5, 2})};
    const Camera cam = look(sc, 32, 24, {2.5, 3, 4.5}, {0, 0.5, 0});
    const Shader sh(sc, cam, ShadingMode::flat);
    Stats st;
    const Visible v = visible(sh);
    std::vector<uint32_t> mask;
    const ShadowMap low(sh, ShadowOptions{ShadowMethod::map, 1e-3, 256}, st, 1);
    low.classify(sh, ProjectedScene{}, v.winner, v.depth, mask, st, 1);
    size_t n = 0;
    for (uint32_t m : mask) n += m != 0;
    CHECK(n > 20);
    const ShadowMap high(sh, ShadowOptions{ShadowMethod::map, 1.0, 256}, st, 1);
    high.classify(sh, ProjectedScene{}, v.winner, v.depth, mask, st, 1);
    for (uint32_t m : mask) CHECK(m == 0u);
}
