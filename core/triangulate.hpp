// Ear-clipping triangulation of a polygon with holes (Meisters' two-ears theorem; holes joined
// to the outer boundary by bridges, after Eberly, "Triangulation by Ear Clipping", 2002). Every
// decision (orientation, convexity, containment, bridge visibility) is an exact orient2d.
#pragma once

#include "core/geometry.hpp"

#include <array>
#include <vector>

namespace avis {

// A vertex of a face: ring `ring`, position `index` in that ring.
struct VertexRef {
    int ring = 0, index = 0;
    bool operator==(const VertexRef&) const = default;
};

// Triangulates the polygon whose outer boundary is rings[0] and whose holes are the other rings
// (any orientation; each ring should have >= 3 vertices, consecutive duplicates removed). Returns
// triangles counter-clockwise in the 2D frame (or of zero area): always n + 2h - 2 of them for n
// vertices and h holes, so that a caller in 3D can keep the ones a degenerate projection
// flattened. Degenerate input (collinear runs, self-intersections) never fails: it gives
// zero-area or overlapping triangles, never a crash or a loop.
std::vector<std::array<VertexRef, 3>> triangulate_2d(const std::vector<Ring2>& rings);

// Joins the holes to the outer boundary by bridges: one counter-clockwise boundary that visits
// each bridge endpoint twice and covers the same region (under the even-odd rule too).
std::vector<VertexRef> bridge_holes(const std::vector<Ring2>& rings);

// The face projected onto the coordinate plane most perpendicular to the Newell normal of its
// outer ring, mirrored when needed so that the face's winding is counter-clockwise in 2D.
std::vector<Ring2> project_face(const std::vector<Ring3>& rings);

// Projects a 3D face onto the coordinate plane most perpendicular to its Newell normal (with the
// orientation that keeps the face counter-clockwise seen from its normal) and triangulates it.
// The triangles keep the face's winding: each one's normal points the way of the face's normal.
std::vector<std::array<VertexRef, 3>> triangulate_face(const std::vector<Ring3>& rings);

}  // namespace avis
