// Exact back-face culling (core/backface.hpp) in the BSP's exact producer: which objects qualify,
// which facets a view culls, and that culling changes no pixel's covered area nor any visible
// facet's area against the unculled VisibleMap. Also the bumpy sphere generator's closedness.
#include "bsp/bsp.hpp"
#include "core/backface.hpp"
#include "core/generators.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace avis;

namespace {

// `b` appended to `a` as a second object (ids continue).
Scene two_objects(Scene a, const Scene& b) {
    const size_t first = a.facets.size();
    int id = int(first);
    for (Facet f : b.facets) {
        f.id = id++;
        f.object = 1;
        a.facets.push_back(std::move(f));
    }
    Object o;
    o.name = "second";
    o.first_facet = first;
    o.facet_count = b.facets.size();
    a.objects.at(0).facet_count = first;
    a.objects.push_back(o);
    return a;
}

Scene moved(Scene s, Vec3 d, double scale = 1) {
    for (Facet& f : s.facets)
        for (Ring3& r : f.rings)
            for (Vec3& p : r) p = scale * p + d;
    return s;
}

Scene reversed(Scene s) {
    for (Facet& f : s.facets)
        for (Ring3& r : f.rings) std::reverse(r.begin(), r.end());
    return s;
}

// Culled and unculled maps: the same covered area per pixel and the same area per facet, and every
// culled facet has no area in the unculled map.
void check_equivalent(const Scene& sc, const Camera& cam, size_t& culled_total) {
    RenderContext ctx(sc, cam, ShadingMode::flat);
    auto tree = build_bsp(sc);
    REQUIRE(tree.ok());
    const ClosedObjects closed = find_closed_objects(sc);
    Stats s0, s1;
    const VisibleMap m0 = bsp_exact_map(*tree, ctx, s0);
    const VisibleMap m1 = bsp_exact_map(*tree, ctx, s1, &closed);
    size_t culled = 0;
    const std::vector<uint8_t> mask = back_face_mask(closed, sc, cam, &culled);
    CHECK(s1["back_faces_culled"].get<size_t>() == culled);
    culled_total += culled;
    for (size_t p = 0; p < m0.pixel_count(); ++p) REQUIRE(std::fabs(m0.covered(p) - m1.covered(p)) <= 1e-9);
    const std::vector<double> a0 = m0.facet_areas(sc.facets.size()), a1 = m1.facet_areas(sc.facets.size());
    for (size_t f = 0; f < sc.facets.size(); ++f) {
        INFO("facet " << f << " culled " << int(mask[f]));
        REQUIRE(std::fabs(a0[f] - a1[f]) <= 1e-9);
        if (mask[f]) REQUIRE(a0[f] <= 1e-9);
    }
}

}  // namespace

TEST_CASE("bumpy sphere: closed, outward, about the asked facet count, deterministic", "[backface][generators]") {
    for (int n : {40, 1000, 5000}) {
        const Scene s = gen::bumpy_sphere(n, 3);
        const int m = int(std::lround((1 + std::sqrt(1.0 + n)) / 2));
        CHECK(s.facets.size() == size_t(4 * m * (m - 1)));
        for (size_t f = 0; f < s.facets.size(); ++f) REQUIRE(s.facets[f].id == int(f));
        const ClosedObjects c = find_closed_objects(s);
        CHECK(c.objects == 1);
        CHECK(c.items.size() == 1);  // closed, consistently oriented, positive volume
        CHECK(find_closed_objects(reversed(s)).inward == 1);
    }
    const Scene a = gen::bumpy_sphere(1000, 7), b = gen::bumpy_sphere(1000, 7), c = gen::bumpy_sphere(1000, 8);
    CHECK(a.facets[17].rings == b.facets[17].rings);
    CHECK(a.facets[17].rings != c.facets[17].rings);
    CHECK(gen::generate("bumpy", 1000).scene.facets.size() == a.facets.size());
}

TEST_CASE("closed objects: open, inward and transparent objects do not qualify", "[backface]") {
    Scene open = gen::icosphere(1);
    open.facets.pop_back();
    CHECK(find_closed_objects(open).open == 1);
    CHECK(find_closed_objects(open).items.empty());
    CHECK(find_closed_objects(reversed(gen::icosphere(1))).inward == 1);
    Scene glass = gen::icosphere(1);
    Material m;
    m.kt = 0.5;
    glass.materials.push_back(m);
    glass.facets[3].material = int(glass.materials.size()) - 1;
    CHECK(find_closed_objects(glass).transparent == 1);
    const Scene two = two_objects(gen::icosphere(2), open);
    const ClosedObjects c = find_closed_objects(two);
    CHECK(c.objects == 2);
    REQUIRE(c.items.size() == 1);
    CHECK(c.items[0].count == gen::icosphere(2).facets.size());
}

TEST_CASE("back faces: the facing is exact, about half of a sphere seen from outside", "[backface]") {
    const Scene s = gen::icosphere(3);
    const ClosedObjects c = find_closed_objects(s);
    for (bool ortho : {false, true}) {
        const Camera cam = test::camera(s, 32, 32, {0.3, 0.4, 4}, {0, 0, 0}, ortho);
        size_t culled = 0, seen = 0;
        const std::vector<uint8_t> mask = back_face_mask(c, s, cam, &culled, &seen);
        CHECK(seen == 1);
        CHECK(culled > s.facets.size() * 2 / 5);
        CHECK(culled < s.facets.size() * 7 / 10);  // perspective at distance 4: 62.5% face away
        // A facet is culled iff its outward normal points away from the eye (exact per facet; the
        // doubles agree away from the silhouette).
        const Vec3 to_eye = cam.to_eye(Vec3(0));
        for (size_t f = 0; f < s.facets.size(); ++f) {
            const Ring3& r = s.facets[f].rings[0];
            const Vec3 n = glm::cross(r[1] - r[0], r[2] - r[0]);
            const double d = glm::dot(glm::normalize(n), ortho ? to_eye : glm::normalize(cam.eye - r[0]));
            if (d < -1e-3) CHECK(mask[f] == 1);
            if (d > 1e-3) CHECK(mask[f] == 0);
        }
    }
    // The eye inside the object's box, or inside the object: nothing culled.
    const Camera inside = test::camera(s, 16, 16, {0.1, 0.1, 0.2}, {0, 0, -1});
    size_t culled = 1;
    back_face_mask(c, s, inside, &culled);
    CHECK(culled == 0);
}

TEST_CASE("back-face culling changes no pixel area of the exact map", "[backface][exact]") {
    size_t culled = 0;
    // One bumpy sphere (its bumps hide each other near the silhouette), and a sphere in front of a
    // torus-free second bumpy sphere with an open object beside them.
    const Scene bumpy = gen::bumpy_sphere(1500, 5);
    Scene open = moved(gen::icosphere(1), {1.6, 0, 0}, 0.5);
    open.facets.erase(open.facets.begin() + 5);
    const Scene pair = two_objects(two_objects(moved(gen::bumpy_sphere(800, 2), {0.3, 0.2, 1.2}, 0.6), bumpy), open);
    for (bool ortho : {false, true}) {
        check_equivalent(bumpy, test::camera(bumpy, 40, 30, {0.7, 0.9, 3.5}, {0, 0, 0}, ortho), culled);
        check_equivalent(pair, test::camera(pair, 40, 30, {0.4, -0.6, 4}, {0, 0, 0}, ortho), culled);
    }
    CHECK(culled > 0);
}
