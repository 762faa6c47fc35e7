// The exact VisibleMap from the BSP tree: Catmull's per-pixel hidden-surface computation
// (Catmull 1978, "A hidden-surface algorithm with anti-aliasing") fed by the tree's fragments in
// front-to-back order, so that each fragment's visible part is the fragment minus what the
// fragments before it already cover (core/exact/coverage.hpp). The front-to-back walk is the course's
// visu reversed (bsp/traverse.cpp) with one addition: a subtree whose fragments' world box
// projects into closed pixels only is skipped whole (a conservative filter: it only skips
// fragments that are hidden; the accumulator decides everything else exactly).
#include "bsp/bsp.hpp"

#include "bsp/internal/fragment_hull.hpp"
#include "bsp/kernel.hpp"
#include "core/backface.hpp"
#include "core/exact/coverage.hpp"

#include <algorithm>
#include <cmath>

namespace avis {

namespace {

struct Box {
    Vec3 lo{INFINITY}, hi{-INFINITY};
    void add(const Vec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void add(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
};

// World boxes of every node's subtree (its fragments and its children's). Empty when a child does
// not come after its parent (the builder appends children after their parent; culling is then off).
std::vector<Box> subtree_boxes(const BspTree& tree) {
    std::vector<Box> box(tree.nodes.size());
    for (size_t k = 0; k < tree.nodes.size(); ++k) {
        const BspNode& n = tree.nodes[k];
        if ((n.front >= 0 && size_t(n.front) <= k) || (n.back >= 0 && size_t(n.back) <= k)) return {};
        for (uint32_t i = n.first, end = n.first + n.same + n.opposite; i < end; ++i) {
            const BspFragment& f = tree.fragments[i];
            for (uint32_t v = 0; v < f.count; ++v) box[k].add(tree.rounded[tree.ring[f.first + v]]);
        }
    }
    for (size_t k = tree.nodes.size(); k-- > 0;) {
        const BspNode& n = tree.nodes[k];
        if (n.front >= 0) box[k].add(box[n.front]);
        if (n.back >= 0) box[k].add(box[n.back]);
    }
    return box;
}

// True when everything inside `b` projects into closed pixels of `acc`: all 8 corners strictly in
// front of the eye plane (w > 0; a parallel view has w = 1), and the raster box of their
// projections, widened far beyond the rounding of any projected vertex, is occluded. Each
// fragment of the box is in front of the eye plane and projects inside the convex hull of the
// corners' projections, clipped or not.
bool box_hidden(const Box& b, const Camera& cam, const CoverageAccumulator& acc) {
    if (!(b.lo.x <= b.hi.x)) return true;  // no fragment
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int c = 0; c < 8; ++c) {
        const Vec3 p{c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z};
        const Vec4 q = cam.clip(p);
        if (!(q.w > 0)) return false;
        const Vec3 r = cam.raster(q);
        x0 = std::min(x0, r.x), x1 = std::max(x1, r.x);
        y0 = std::min(y0, r.y), y1 = std::max(y1, r.y);
    }
    const double m = 1e-6 * (1.0 + std::max({std::fabs(x0), std::fabs(x1), std::fabs(y0), std::fabs(y1)}));
    if (!std::isfinite(m)) return false;
    return acc.occluded(x0 - m, y0 - m, x1 + m, y1 + m);
}

}  // namespace

VisibleMap bsp_exact_map(const BspTree& tree, const RenderContext& ctx, Stats& stats, const ClosedObjects* closed) {
    const Camera& cam = ctx.camera();
    const Scene& scene = ctx.scene();
    CoverageAccumulator acc(cam.width, cam.height);
    acc.set_keep_lines(ctx.keep_edge_lines());
    size_t visited = 0, projected = 0, subtrees_culled = 0, back_faces = 0, back_skipped = 0;
    std::vector<uint8_t> back;
    if (closed) {
        PhaseTimer t(stats, "back_faces");
        back = back_face_mask(*closed, scene, cam, &back_faces);
    }
    {
        PhaseTimer t(stats, "visibility");
        const std::vector<Box> box = subtree_boxes(tree);
        const bsp::Kernel k(tree);
        const BspView view = BspView::of(cam);
        auto visit = [&](const BspFragment& fr) {
            ++visited;
            if (!back.empty() && back[fr.facet]) {
                ++back_skipped;
                return;
            }
            ScreenFacet sf;
            if (project_facet(cam, ctx.clip_rings(fr.facet, {fragment_ring(tree, fr)}), fr.facet,
                              scene.facets[fr.facet].id, sf)) {
                ++projected;
                bsp::add_fragment(acc, sf, ctx.material(fr.facet).transparent());
            }
        };
        // traverse_bsp's front-to-back walk (node index * 2, plus 1 for the node's own fragments),
        // testing each subtree's box before entering it.
        std::vector<uint64_t> stack;
        if (!tree.nodes.empty()) stack.push_back(0);
        while (!stack.empty() && !acc.all_closed()) {  // all closed: every pixel covered by opaque
            const uint64_t e = stack.back();
            stack.pop_back();
            const BspNode& n = tree.nodes[e >> 1];
            if (e & 1) {
                for (uint32_t i = n.first, end = n.first + n.same + n.opposite; i < end; ++i)
                    visit(tree.fragments[i]);
                continue;
            }
            if (!box.empty() && box_hidden(box[e >> 1], cam, acc)) {
                ++subtrees_culled;
                continue;
            }
            const int side = view.parallel ? k.side_direction(view.to_eye, n.plane) : k.side(view.eye, n.plane);
            const int near = side >= 0 ? n.front : n.back, far = side >= 0 ? n.back : n.front;
            if (far >= 0) stack.push_back(uint64_t(far) << 1);  // popped last
            stack.push_back(e | 1);
            if (near >= 0) stack.push_back(uint64_t(near) << 1);
        }
    }
    stats["algorithm"] = "bsp-exact";
    stats["fragments_visited"] = visited;
    stats["fragments_projected"] = projected;
    stats["subtrees_culled"] = subtrees_culled;
    if (closed) {
        stats["back_faces_culled"] = back_faces;
        stats["back_fragments_skipped"] = back_skipped;
    }
    acc.stats().write(stats["coverage"]);
    PhaseTimer t(stats, "finish");
    return acc.finish();
}

}  // namespace avis
