// Facets to convex pieces for the BSP (course, "Arbre BSP": the input list of polygons).
#pragma once

#include "bsp/bsp.hpp"

#include <vector>

namespace avis::bsp {

// A convex planar piece of a facet: its vertices (point ids) in ring order and its plane.
struct Piece {
    int facet;
    int32_t plane;
    std::vector<int32_t> ring;
};

// Deduplicates the facets' points into tree.points and builds, per facet, its plane(s) into
// tree.planes / tree.filters and its convex pieces: an exactly planar convex single ring stays
// whole; concave rings and rings with holes are triangulated (constrained Delaunay on the
// projection to a coordinate plane, inside by the even-odd rule, no new vertex); a non-planar
// facet is triangulated with one plane per triangle. Zero-area facets give no piece (counted).
Status prepare_pieces(const Scene& scene, BspTree& tree, std::vector<Piece>& pieces);

}  // namespace avis::bsp
