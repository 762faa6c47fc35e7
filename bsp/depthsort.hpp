// The depth-sort priority algorithm (Newell, Newell & Sancha 1972, "A solution to the hidden
// surface problem"; the course's "algorithmes à priorité": sort the facets by depth). It lives
// with the BSP because it cuts fragments exactly as the BSP build does (the plane-based kernel,
// bsp/kernel.hpp, and its cutter) and draws them with the same painter.
//
// Per view, the convex pieces of the facets (bsp/prepare.hpp) are projected (core's clipping and
// projection) and sorted by an upper bound of their farthest view depth (bsp/internal/view_depth.hpp,
// a rigorous bound on the exact depth of their exact vertices). The head P is drawn when no other
// fragment Q passes none of the five tests, tried in order:
//   1. depth extents: Q nowhere farther than P's nearest point, shown by the bounds (Q's upper
//      bound at most P's lower one: the scan of the sorted fragments stops there, every later one
//      passing too) or, where they overlap (a shared vertex at that depth), by exact comparisons
//      of the input points there,
//   2. x or y extents of the projections do not overlap,
//   3. P is wholly behind Q's plane (no vertex strictly on the eye's side),
//   4. Q is wholly in front of P's plane (no vertex strictly on the side away from the eye),
//   5. the projections' interiors are disjoint (a separating edge line of either).
// Tests 2 and 5 compare the projected doubles that are drawn exactly (5: exact orient2d, both
// polygons on opposite closed sides of the line), tests 3 and 4 are exact plane sides of the
// fragments' exact vertices (input points, edge-plane and plane-triple vertices) and of the eye.
// When Q fails them all and Q may be drawn first (Q behind P's plane, or P in front of Q's), Q is
// moved to the head and marked (the moved fragments are kept apart, in no depth order: each is
// tested against a new head before the sorted others); a marked Q that must move again closes a
// cycle, and a Q that may not be drawn first interpenetrates P: then P is cut by Q's plane (or Q
// by P's when Q's plane does not cut P), exactly, and the pieces are sorted back in. A cycle no
// plane of the pair cuts is resolved by moving Q again, at most twice the list's length times in
// a row; past that bound (or past a fragment budget) P is drawn as it is and counted as
// unresolved.
#pragma once

#include "bsp/bsp.hpp"
#include "bsp/prepare.hpp"

#include <vector>

namespace avis {

// The view-independent part: the facets' points, planes and convex pieces.
struct DepthSortInput {
    BspTree base;  // points, planes and their filters, the input points as vertices (no nodes)
    std::vector<bsp::Piece> pieces;
};
Result<DepthSortInput> prepare_depthsort(const Scene& scene);

// Renders the ctx's scene (the one `in` was prepared from) by depth sort and the painter of
// bsp/internal/painter.hpp (transparency composited in the order found, shadows through the
// Shadows' classify). Writes stats["depthsort"]: pairs tested, tests passed per stage, failures,
// swaps, cycles, splits, unresolved, fragments drawn. The output does not depend on `threads`.
SampleImage render_depthsort(const DepthSortInput& in, const RenderContext& ctx, Stats& stats, int threads = 0);

}  // namespace avis
