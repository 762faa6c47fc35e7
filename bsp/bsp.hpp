// BSP tree of the classic course (Fuchs, Kedem & Naylor 1980, "On visible surface generation by a
// priori tree structures"; course notes, "Arbre BSP": Créer_BSP and visu). A world-space,
// view-independent autopartition of the scene's facets, built with exact predicates and exact
// plane-based split vertices (bsp/kernel.hpp), traversed back to front (painter's algorithm) or
// front to back for any eye.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/render.hpp"
#include "core/scene.hpp"
#include "core/stats.hpp"
#include "core/exact/visible_map.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace avis {

namespace bsp {
// The oriented plane through input points a, b, c (indices into BspTree::points): a point x is in
// front when ((b - a) x (c - a)) . (x - a) > 0. c < 0: the plane through a and b parallel to the
// direction points[-1 - c] (normal (b - a) x d), used only by the shadow-volume tree of a
// directional light (bsp/shadow_fragments.hpp).
struct Plane {
    int32_t a, b, c;
};
// input: the input point a. edge: the line through input points a, b meets plane c.
// triple: planes a, b, c meet in one point.
struct Vertex {
    enum Kind : uint8_t { input, edge, triple };
    Kind kind;
    int32_t a, b, c;
};
// A plane's normal rounded to double with a bound r on its error, and the weights of the static
// filter's error bound derived from them (the predicates' fast path, bsp/kernel.hpp).
struct PlaneFilter {
    Vec3 n, r, w, m;
};
// A vertex's coordinates rounded to double with a bound on their error, per coordinate (0 for
// input points, infinite when interval arithmetic could not bound them).
struct VertexFilter {
    Vec3 c, r;
};
}  // namespace bsp

// How partition planes are chosen (--bsp-heuristic).
struct BspOptions {
    enum class Heuristic { first, random, minsplit, balanced };
    Heuristic heuristic = Heuristic::balanced;  // the best measured (bench/bsp_bench.cpp)
    int k = 10;             // candidates per node for minsplit and balanced
    double weight = 0.1;    // balanced: the score is splits + weight * |front - back|
    uint64_t seed = 1;      // random, minsplit, balanced: the same seed gives the same tree
    size_t sample = 64;     // candidates are scored on max(sample, sample_fraction * n) of the
    double sample_fraction = 0;  // node's n fragments (all of them when n is smaller)
    // A node of more than axis_above fragments (first, random excepted) is cut by an
    // axis-aligned plane (fewest fragments straddling it, at least 30% on each side) instead of a
    // fragment's plane: large cells first, autopartition of small ones. 0: never.
    size_t axis_above = 128;

    // first | random | minsplit:K (fewest splits, then the smaller imbalance) | balanced[:K[:W]]
    // (K >= 1, W >= 0).
    static Result<BspOptions> parse(const std::string& s);
    std::string str() const;
};

// A convex piece of a facet, stored at the node whose plane contains it.
struct BspFragment {
    int facet = 0;          // index into Scene::facets
    int32_t plane = 0;      // its supporting plane (index into BspTree::planes)
    uint32_t first = 0;     // its vertices: BspTree::ring[first, first + count), a convex ring
    uint32_t count = 0;
    int node = 0;
};

// fragments [first, first + same) have the orientation of the node's plane, then `opposite` more
// have the opposite orientation. front/back: child nodes or -1.
struct BspNode {
    int32_t plane = 0;
    int front = -1, back = -1;
    uint32_t first = 0, same = 0, opposite = 0;
    int depth = 0;
};

struct BspBuildStats {
    size_t input_facets = 0;  // Scene::facets
    size_t pieces = 0;        // convex pieces after triangulating concave facets and holes
    size_t zero_area = 0;     // facets that cover nothing: counted, not in the tree
    size_t non_planar = 0;    // facets not exactly planar: triangulated, a plane per triangle
    size_t fallback = 0;      // facets whose rings cross each other: fan-triangulated outer ring
    size_t splits = 0;        // fragments cut in two by a partition plane
    size_t axis_planes = 0;   // axis-aligned partition planes of the large nodes (no fragment on them)
    size_t vertices = 0;      // exact vertices (input points and split vertices)
    size_t rounded_exactly = 0;  // vertices whose doubles needed exact rational rounding
    int depth_max = 0;
    double depth_mean = 0;    // over nodes
    double time_prepare = 0, time_build = 0, time_round = 0;  // seconds
};

struct BspTree {
    std::vector<Vec3> points;                 // input points, deduplicated
    std::vector<bsp::Plane> planes;
    std::vector<bsp::PlaneFilter> filters;    // one per plane
    std::vector<bsp::Vertex> vertices;
    std::vector<bsp::VertexFilter> vfilters;  // one per vertex
    std::vector<Vec3> rounded;                // one per vertex: equal exact points, equal doubles
    std::vector<uint32_t> ring;               // fragments' vertex ids
    std::vector<BspFragment> fragments;       // grouped by node
    std::vector<BspNode> nodes;               // nodes[0] is the root (empty tree: no nodes)
    BspOptions options;
    BspBuildStats stats;
};

// Builds the tree of `scene`'s facets (iteratively: no recursion, any depth). Errors: non-finite
// coordinates, more than 2^31 points or vertices.
Result<BspTree> build_bsp(const Scene& scene, const BspOptions& options = {});

// The serialized tree (docs/BSP_FORMAT.md): a little-endian binary file holding the tree's
// arrays, its options and build statistics, the geometry_hash of the scene it was built from and a
// checksum of the payload. The filters are not stored: they are functions of the points, planes
// and vertices, recomputed on load (bit-identical to the build's), so a loaded tree renders byte
// for byte like the tree that was saved.
std::string serialize_bsp(const BspTree& tree, const Scene& scene);
// Reads a serialized tree for `scene` and validates it: magic, version, sizes, checksum, the scene
// (facet count and geometry hash), every index in range and every coordinate finite. `name` (the
// file) prefixes the errors.
Result<BspTree> deserialize_bsp(const std::string& bytes, const Scene& scene, const std::string& name = "");
// The checksum of a payload (the header's last field), for tools and tests that edit a file.
uint64_t bsp_payload_checksum(const char* data, size_t size);
// The same through a file (written atomically).
Status save_bsp(const std::string& path, const BspTree& tree, const Scene& scene);
Result<BspTree> load_bsp(const std::string& path, const Scene& scene);

// The eye of a view: a point, or for a parallel projection the direction towards the eye.
struct BspView {
    Vec3 eye{0};
    bool parallel = false;
    Vec3 to_eye{0, 0, 1};
    static BspView of(const Camera& cam);
};

enum class BspOrder { back_to_front, front_to_back };

// Visits every fragment once in painter's order (the course's visu: at each node the subtree on
// the far side of its plane, the node, the near side) or its reverse. The side of the eye is
// exact; an eye on a node's plane sees the node edge-on and either order of its subtrees is
// correct. Uses an explicit stack.
void traverse_bsp(const BspTree& tree, const BspView& view, BspOrder order,
                  const std::function<void(const BspFragment&)>& visit);
// The fragment indices in that order.
std::vector<uint32_t> bsp_order(const BspTree& tree, const BspView& view, BspOrder order);

// A fragment's ring in double coordinates (bit-identical where fragments share a vertex).
Ring3 fragment_ring(const BspTree& tree, const BspFragment& f);

// Painter's algorithm: the fragments back to front, filled with core's fill and shading, no depth
// test; transparent facets composited in that order (I = Kt Ir + (1 - Kt) I_behind); id = the
// last drawn. `tree` must be built from ctx.scene(). The output does not depend on `threads`.
SampleImage render_bsp(const BspTree& tree, const RenderContext& ctx, Stats& stats, int threads = 0);
// Exact visibility (--aa exact): the fragments front to back through core's coverage
// accumulator (Catmull per pixel). `tree` must be built from ctx.scene(). With `closed`
// (find_closed_objects of that scene, core/backface.hpp), the back faces of closed objects seen
// from outside are skipped (the same covered area per pixel; stats "back_faces_culled").
struct ClosedObjects;
VisibleMap bsp_exact_map(const BspTree& tree, const RenderContext& ctx, Stats& stats,
                         const ClosedObjects* closed = nullptr);

// The tree's statistics as JSON (nodes, depth, facets, fragments, splits, times), and as text for
// `avis bsp INPUT`. add_bsp_stats puts them in stats["bsp"] and the times in stats["time"].
Stats bsp_tree_stats(const BspTree& tree);
std::string bsp_summary(const BspTree& tree);
void add_bsp_stats(const BspTree& tree, Stats& stats);

}  // namespace avis
