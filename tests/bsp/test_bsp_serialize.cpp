// The serialized BSP tree (docs/BSP_FORMAT.md): a saved and loaded tree equals the built one array
// for array (the recomputed filters bit for bit) and renders the same samples; a truncated,
// corrupt or foreign file, or one whose indices are out of range, is refused with its name.
#include "bsp_testing.hpp"
#include "core/generators.hpp"

#include <catch2/catch.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>

using namespace avis;
using namespace avis::test;

namespace {

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_vertices(const std::vector<bsp::Vertex>& a, const std::vector<bsp::Vertex>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].kind != b[i].kind || a[i].a != b[i].a || a[i].b != b[i].b || a[i].c != b[i].c) return false;
    return true;
}

void check_same(const BspTree& a, const BspTree& b) {
    CHECK(same_bytes(a.points, b.points));
    CHECK(same_bytes(a.planes, b.planes));
    CHECK(same_bytes(a.filters, b.filters));
    CHECK(same_vertices(a.vertices, b.vertices));
    CHECK(same_bytes(a.vfilters, b.vfilters));
    CHECK(same_bytes(a.rounded, b.rounded));
    CHECK(same_bytes(a.ring, b.ring));
    REQUIRE(a.fragments.size() == b.fragments.size());
    for (size_t i = 0; i < a.fragments.size(); ++i) {
        const BspFragment &f = a.fragments[i], &g = b.fragments[i];
        CHECK((f.facet == g.facet && f.plane == g.plane && f.first == g.first && f.count == g.count && f.node == g.node));
    }
    REQUIRE(a.nodes.size() == b.nodes.size());
    for (size_t i = 0; i < a.nodes.size(); ++i) {
        const BspNode &n = a.nodes[i], &m = b.nodes[i];
        CHECK((n.plane == m.plane && n.front == m.front && n.back == m.back && n.first == m.first && n.same == m.same &&
               n.opposite == m.opposite && n.depth == m.depth));
    }
    CHECK(a.options.str() == b.options.str());
    CHECK(a.options.seed == b.options.seed);
    CHECK(a.stats.splits == b.stats.splits);
    CHECK(a.stats.depth_max == b.stats.depth_max);
}

// The payload's offset of the arrays: header, options, statistics, counts.
constexpr size_t kHeader = 48, kArrays = kHeader + 4 + 4 + 8 + 8 + 8 + 8 + 8 + 9 * 8 + 8 + 4 * 8 + 6 * 8;

// `bytes` with the checksum recomputed (a file edited by hand, not corrupted by chance).
std::string rehash(std::string bytes) {
    const uint64_t sum = bsp_payload_checksum(bytes.data() + kHeader, bytes.size() - kHeader);
    std::memcpy(bytes.data() + 40, &sum, 8);
    return bytes;
}

void check_refused(const std::string& bytes, const Scene& scene, const std::string& what) {
    auto t = deserialize_bsp(bytes, scene, "tree.bsp");
    REQUIRE_FALSE(t);
    INFO(t.error().what());
    CHECK(t.error().what().rfind("tree.bsp: ", 0) == 0);
    CHECK(t.error().what().find(what) != std::string::npos);
}

}  // namespace

TEST_CASE("a serialized BSP tree round-trips exactly and renders the same samples", "[bsp][serialize]") {
    for (unsigned seed : {3u, 11u}) {
        const Scene scene = random_triangles(60, seed);
        for (const char* h : {"balanced", "random", "first"}) {
            auto o = BspOptions::parse(h);
            REQUIRE(o);
            o->seed = seed;
            o->axis_above = 16;  // axis-aligned planes too
            auto tree = build_bsp(scene, *o);
            REQUIRE(tree);
            const std::string bytes = serialize_bsp(*tree, scene);
            auto back = deserialize_bsp(bytes, scene, "tree.bsp");
            REQUIRE(back);
            check_same(*tree, *back);
            CHECK(serialize_bsp(*back, scene) == bytes);
            const Camera cam = camera(scene, 48, 40);
            RenderContext ctx(scene, cam, ShadingMode::phong);
            Stats s1, s2;
            const SampleImage a = render_bsp(*tree, ctx, s1, 1), b = render_bsp(*back, ctx, s2, 1);
            CHECK(a.id == b.id);
            CHECK(same_bytes(a.color, b.color));
        }
    }
}

TEST_CASE("the BSP tree does not depend on the number of threads", "[bsp][threads]") {
    // Large enough that the root's fragments are classified in parallel and that the subtrees
    // below the axis-aligned planes are built in parallel and merged.
    const Scene scene = gen::bumpy_sphere(6000, 3);
    for (const char* h : {"balanced", "minsplit:4"}) {
        INFO(h);
        const BspOptions o = *BspOptions::parse(h);
        auto build = [&](int threads) {
            tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
            auto t = build_bsp(scene, o);
            REQUIRE(t);
            return std::move(*t);
        };
        const BspTree one = build(1), two = build(2), three = build(3);
        CHECK(one.stats.axis_planes > 0);
        CHECK(one.fragments.size() >= scene.facets.size());
        check_same(one, two);
        check_same(one, three);
    }
}

TEST_CASE("an empty scene's tree round-trips", "[bsp][serialize]") {
    const Scene scene;
    auto tree = build_bsp(scene);
    REQUIRE(tree);
    auto back = deserialize_bsp(serialize_bsp(*tree, scene), scene);
    REQUIRE(back);
    CHECK(back->nodes.empty());
}

TEST_CASE("a truncated, corrupt or foreign BSP file is refused with its name", "[bsp][serialize][bad-input]") {
    const Scene scene = random_triangles(40, 5);
    auto tree = build_bsp(scene);
    REQUIRE(tree);
    const std::string bytes = serialize_bsp(*tree, scene);
    check_refused("", scene, "not an avis BSP file");
    check_refused("OFF\n3 1 0\n", scene, "not an avis BSP file");
    check_refused(bytes.substr(0, 40), scene, "not an avis BSP file");
    check_refused(bytes.substr(0, bytes.size() - 1), scene, "truncated");
    check_refused(bytes + "x", scene, "truncated or padded");
    std::string flipped = bytes;
    flipped[kArrays + 100] ^= 0x10;
    check_refused(flipped, scene, "checksum");
    std::string version = bytes;
    version[8] = 9;
    check_refused(version, scene, "version 9");
    // Another scene: a different facet count, or the same count and one coordinate moved.
    check_refused(bytes, random_triangles(41, 5), "another scene");
    Scene moved = scene;
    moved.facets[7].rings[0][1].x += 0.5;
    check_refused(bytes, moved, "another scene");
}

TEST_CASE("a BSP file with an index out of range is refused even with a valid checksum", "[bsp][serialize][bad-input]") {
    const Scene scene = random_triangles(40, 9);
    auto tree = build_bsp(scene);
    REQUIRE(tree);
    const std::string bytes = serialize_bsp(*tree, scene);
    const size_t P = tree->points.size(), L = tree->planes.size(), V = tree->vertices.size(), R = tree->ring.size();
    const size_t F = tree->fragments.size();
    const size_t planes = kArrays + P * 24, vertices = planes + L * 12, rounded = vertices + V * 16, ring = rounded + V * 24;
    const size_t fragments = ring + R * 4, nodes = fragments + F * 20;
    auto poke = [&](size_t at, int32_t v) {
        std::string b = bytes;
        std::memcpy(b.data() + at, &v, 4);
        return rehash(b);
    };
    check_refused(poke(planes + 4, int32_t(P)), scene, "plane refers to a point");
    check_refused(poke(vertices, 7), scene, "unknown kind");
    check_refused(poke(ring + 4 * (R - 1), int32_t(V)), scene, "vertex out of range");
    check_refused(poke(fragments, int32_t(scene.facets.size())), scene, "fragment refers");
    check_refused(poke(fragments + 12, 2), scene, "fragment refers");
    check_refused(poke(nodes + 4, 0), scene, "node refers");  // the root as its own child: not a tree
    {  // both children of the root made one node: two references to it, not a tree
        int32_t front = 0, back = 0;
        std::memcpy(&front, bytes.data() + nodes + 4, 4);
        std::memcpy(&back, bytes.data() + nodes + 8, 4);
        REQUIRE(std::max(front, back) > 0);
        check_refused(front > 0 ? poke(nodes + 8, front) : poke(nodes + 4, back), scene, "node refers");
    }
    // A count that does not add up, and a non-finite coordinate.
    check_refused(poke(kArrays - 6 * 8, int32_t(P + 1)), scene, "counts do not match");
    std::string nan = bytes;
    const double q = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(nan.data() + kArrays, &q, 8);
    check_refused(rehash(nan), scene, "not finite");
}
