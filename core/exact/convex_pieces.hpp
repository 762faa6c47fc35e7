// Decomposition of a raster-space polygon with holes (even-odd rule, concave or self-crossing
// rings allowed) into convex pieces with the same union, for the per-pixel coverage code that
// works on convex polygons. A single convex ring is kept whole; anything else goes through a
// constrained Delaunay triangulation (CGAL, exact predicates) whose triangles are classified by
// nesting depth: a triangle is inside when reaching it from the unbounded face crosses an odd
// number of ring edges (the classic CGAL "mark domains" recipe).
#pragma once

#include "core/geometry.hpp"

#include <vector>

namespace avis {

// Removes repeated consecutive vertices and vertices collinear with their neighbours (exact
// tests), so that every remaining vertex is a strict turn. May leave fewer than 3 vertices.
void clean_ring(Ring2& r);

// True when `r` (already cleaned) is a strictly convex simple polygon: all turns have one sign
// and the boundary winds once (exact tests).
bool is_convex(const Ring2& r);

// Appends convex pieces of the region bounded by `rings` (even-odd) to `out`. Pieces are returned
// with positive orientation (orient2d > 0 along the ring towards the interior). Pieces of zero
// area are not returned. Vertices are input vertices, except where rings cross each other (the
// crossing point is then constructed and rounded).
void convex_pieces(const std::vector<Ring2>& rings, std::vector<Ring2>& out);

}  // namespace avis
