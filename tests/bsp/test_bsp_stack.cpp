// Stack safety of the BSP: build, traversal and destruction use explicit stacks,
// so degenerate inputs that give very deep trees cannot overflow the call stack.
#include "bsp_testing.hpp"

#include "core/zbuffer.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::test;

namespace {

// n large parallel triangles stacked along z, in order: under `first`, a linked list of depth n - 1.
Scene stack_of_triangles(int n) {
    Scene sc;
    for (int i = 0; i < n; ++i) sc.facets.push_back(triangle(i, {0, 0, double(i)}, {1000, 0, double(i)}, {0, 1000, double(i)}));
    return sc;
}

// The tree that `first` builds for stack_of_triangles(n), assembled directly: building it costs
// O(n^2) classifications, which is the point of the degenerate case but too slow for a unit test
// at n = 100k.
BspTree chain_tree(int n) {
    BspTree t;
    for (int i = 0; i < n; ++i) {
        for (Vec3 p : {Vec3(0, 0, i), Vec3(1000, 0, i), Vec3(0, 1000, i)}) {
            t.vertices.push_back({bsp::Vertex::input, int32_t(t.points.size()), 0, 0});
            t.vfilters.push_back({p, Vec3(0)});
            t.rounded.push_back(p);
            t.ring.push_back(uint32_t(t.points.size()));
            t.points.push_back(p);
        }
        t.planes.push_back({3 * i, 3 * i + 1, 3 * i + 2});
        t.filters.push_back(bsp::plane_filter(t.points[3 * i], t.points[3 * i + 1], t.points[3 * i + 2]));
        t.fragments.push_back({i, i, uint32_t(3 * i), 3, i});
        BspNode node;
        node.plane = i;
        node.front = i + 1 < n ? i + 1 : -1;
        node.first = uint32_t(i);
        node.same = 1;
        node.depth = i;
        t.nodes.push_back(node);
    }
    return t;
}

}  // namespace

TEST_CASE("a 100k-facet non-manifold fan: build, traverse, destroy", "[bsp][stack]") {
    Scene sc;
    const int n = 100000;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * k / n;
        sc.facets.push_back(triangle(k, {0, -1, 0}, {0, 1, 0}, {std::cos(a), 0, std::sin(a)}));
    }
    {
        const BspTree t = bsp_of(sc);
        CHECK(t.fragments.size() == size_t(n));
        CHECK(t.stats.splits == 0);
        size_t visited = 0;
        traverse_bsp(t, BspView{{0.3, 2, 3}}, BspOrder::back_to_front, [&](const BspFragment&) { ++visited; });
        CHECK(visited == size_t(n));
    }  // destruction
}

TEST_CASE("a linked-list tree of depth 8k from the build", "[bsp][stack]") {
    const int n = 8000;  // the build of a linked list costs n^2 / 2 classifications
    const BspTree t = bsp_of(stack_of_triangles(n), "first");
    CHECK(t.stats.depth_max == n - 1);
    CHECK(bsp_order(t, BspView{{0.2, 0.2, -5}}, BspOrder::back_to_front).size() == size_t(n));
}

TEST_CASE("traversal, rendering and destruction of a tree of depth 100k", "[bsp][stack]") {
    const int n = 100000;
    const Scene sc = stack_of_triangles(n);
    {
        const BspTree t = chain_tree(n);
        // Eye below the stack: back to front is from the top down.
        const std::vector<uint32_t> order = bsp_order(t, BspView{{0.2, 0.2, -5}}, BspOrder::back_to_front);
        REQUIRE(order.size() == size_t(n));
        CHECK(order.front() == uint32_t(n - 1));
        CHECK(order.back() == 0);
        const Camera cam = camera(sc, 16, 16, {250, 250, -300}, {250, 250, 0});
        RenderContext sh(sc, cam, ShadingMode::flat);
        Stats st;
        const SampleImage img = render_bsp(t, sh, st, 1);
        const SampleImage ref = render_zbuffer(sh, st, 1);
        CHECK(img.id == ref.id);
        CHECK(std::count_if(img.id.begin(), img.id.end(), [](int id) { return id >= 0; }) > 20);
    }
}
