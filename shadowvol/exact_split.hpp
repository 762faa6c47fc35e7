// The exact path of the shadow-volume counter (the course's "ombres portées", volumes d'ombre,
// carried into the VisibleMap): every opaque region is cut by the screen projections of the parts
// of the shadow polygons that lie in front of its facet, into convex pieces on which the counter
// C_j = C0_j + sum of the signs of those polygons is constant; a piece with C_j > 0 is in the
// shadow of light j. Shadow edges are thereby antialiased exactly by the box filter.
#pragma once

#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"
#include "core/exact/visible_map.hpp"

namespace avis {

// Returns `map` with every opaque region (facet F) split into convex pieces of constant counter,
// VisibleRegion::shadow set per piece (bit j: C_j > 0); regions over the background and their
// transparent layers are copied unchanged. The caller provides:
//   - `ctx`: the camera of `map`'s raster (the one `shadows` was built for);
//   - `shadows.polygons()`: planar convex world-space rings with their light, sign and caster;
//     a polygon never counts on its own caster facet, and polygons with sign 0 count nowhere;
//   - `shadows.start_count(j, x, y)`: C0 for light j along the ray of raster point (x, y). It is
//     evaluated at an interior point of each piece; pieces are cut at the near-plane edges of the
//     clipped polygons, where C0 may change.
// Each polygon is clipped by F's plane to the eye's side (open half-space, exact orient3d on input
// points), then by the view volume, then projected; the pieces are cut by exact orientation tests
// on those projected doubles. Projected polygons are binned per tile so that each region meets only
// the polygons over it. Adds stats["shadow_split"] (polygons, candidates, regions split, pieces,
// time). The result does not depend on `threads` (0: all cores).
VisibleMap split_by_shadow_polygons(const VisibleMap& map, const RenderContext& ctx, const Shadows& shadows, Stats& stats,
                                    int threads = 0);

}  // namespace avis
