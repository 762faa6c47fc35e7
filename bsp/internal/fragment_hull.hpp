// A BSP fragment into the coverage accumulator, shared by the BSP's exact map (bsp/exact.cpp) and
// the tiles producer's local BSPs (bsp/tiles.cpp). A fragment is convex in exact arithmetic, but
// two of its split vertices a few ulps apart may round into a reflex turn or a tiny
// self-crossing of the projected ring. As a concave ring it would go through the constrained
// triangulation of convex_pieces, whose crossing points (exact predicates, inexact constructions)
// may snap to a far vertex and lose the fragment's body; its convex hull differs from the exact
// fragment by ulps only and keeps the doubles of its hull vertices.
#pragma once

#include "core/predicates.hpp"
#include "core/project.hpp"
#include "core/exact/coverage.hpp"

#include <algorithm>

namespace avis::bsp {

// The convex hull of the ring's points (Andrew's monotone chain with exact orient2d on the
// doubles; collinear and repeated points dropped), positively oriented; empty when it has no area.
inline void projected_hull(const ScreenRing& ring, Ring2& out) {
    thread_local Ring2 p;
    p.clear();
    for (const ScreenVertex& v : ring) p.push_back({v.p.x, v.p.y});
    exact::convex_hull(p, out);
}

// Adds the projection `sf` of a fragment (clipped by planes: one convex ring, else added as it is)
// behind everything added so far.
inline void add_fragment(CoverageAccumulator& acc, const ScreenFacet& sf, bool transparent) {
    if (sf.rings.size() != 1) return acc.add(sf, transparent);
    thread_local Ring2 h;
    projected_hull(sf.rings[0], h);
    if (!h.empty()) acc.add_convex(h.data(), h.size(), sf.facet, sf.id, transparent);
}

}  // namespace avis::bsp
