// The exact Warnock variant (--aa exact --algo warnock) with the other exact producers
// (tests/exact_producers.hpp: per (pixel, facet, transparent layers) within 1e-9 px^2 and, on
// small scenes, the exact rational oracle) on random concave facets with holes piercing each
// other, piercing quads, holey facets, a closed torus and transparent facets; its map does not
// depend on the thread count. The shared degenerate scenes are test_exact_degenerate's.
#include "exact_producers.hpp"
#include "scanline_testing.hpp"
#include "warnock/warnock.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::exacttest;
using scantest::camera_for;
using scantest::random_scene;

TEST_CASE("exact warnock: random concave facets with holes, piercing each other", "[warnock][exact]") {
    long long cuts = 0;
    for (uint64_t seed : {1, 2, 3}) {
        const Scene s = random_scene(seed, 8, 2);
        // The rational oracle on one seed (it dominates the time under the sanitizers).
        cuts += check_producers(s, camera_for(s, 40, 30), seed == 1)["warnock_exact"]["pair_cuts"].get<long long>();
        check_producers(s, camera_for(s, 64, 48, true), false);
    }
    CHECK(cuts > 0);  // piercing lines cut regions
}

TEST_CASE("exact warnock: piercing quads, holey facets, a torus", "[warnock][exact]") {
    const Scene p = gen::piercing_quads(3);
    check_producers(p, camera_for(p, 48, 36), false);
    const Scene h = gen::holey_facets(3);
    check_producers(h, camera_for(h, 60, 45), false);
    const Scene t = scantest::torus(12, 8);
    const Stats st = check_producers(t, camera_for(t, 80, 60), false);
    CHECK(st["warnock_exact"]["surrounding_in_front"].get<long long>() > 0);
}

TEST_CASE("exact warnock: transparent facets are layers over what lies behind", "[warnock][exact]") {
    Scene s = random_scene(11, 8, 1);
    Material glass;
    glass.kt = 0.4;
    s.materials.push_back(glass);
    for (size_t f = 0; f < s.facets.size(); f += 3) s.facets[f].material = 1;
    check_producers(s, camera_for(s, 40, 30), true);
}

TEST_CASE("exact warnock: the map does not depend on the thread count", "[warnock][exact]") {
    const Scene s = random_scene(4, 12, 2);
    const Camera cam = camera_for(s, 128, 96);  // windows of 4096 pixels and more: quarters in parallel
    const RenderContext ctx(s, cam, ShadingMode::flat);
    Stats a, b;
    const VisibleMap one = warnock_exact_map(ctx, a, 1), all = warnock_exact_map(ctx, b, 0);
    CHECK(a["warnock_exact"] == b["warnock_exact"]);
    REQUIRE(one.pixel_first == all.pixel_first);
    Ring2 ra, rb;
    for (size_t p = 0; p < one.pixel_count(); ++p)
        for (uint32_t r = one.begin(p); r < one.end(p); ++r) {
            const VisibleRegion &x = one.regions[r], &y = all.regions[r];
            CHECK(x.facet == y.facet);
            CHECK(x.layer_count == y.layer_count);
            one.ring(p, x, ra);
            all.ring(p, y, rb);
            CHECK(ra == rb);
        }
}
