// Warnock's area subdivision (J. Warnock 1969, "A hidden-surface algorithm for computer
// generated half-tone pictures"). A window (a rectangle of pixels, at first the whole raster)
// is resolved when its facets are simple; otherwise it is cut into four and each quarter is
// treated with the facets that are not disjoint from the whole window. The category of a facet
// against a window's closed rectangle is one of
//   disjoint      no point of the facet is in the rectangle,
//   surrounding   the rectangle is inside the facet (no edge meets it, one corner is inside),
//   contained     the facet's bounding box is inside the rectangle,
//   intersecting  otherwise (an edge of the facet meets the rectangle),
// decided exactly (comparisons of the projected doubles and exact orient2d). A window is simple
// when no facet meets it (background), when one facet meets it (that facet wherever core/fill
// covers the window's samples), or when a surrounding facet is in front of every other facet
// meeting it (depth planes compared exactly at the window's corner samples: planes are linear,
// so the order holds at every sample between them). A window of one pixel that is not simple
// takes, at its centre, the nearest of the facets core/fill says cover it, by the exact depth
// rule of core/depth_tie.hpp (ties: the facet first in the scene, like the z-buffer).
#pragma once

#include "core/render.hpp"
#include "core/samples.hpp"
#include "core/exact/visible_map.hpp"

namespace avis {

namespace warnock {

enum class Category { disjoint, surrounding, intersecting, contained };

// The category of `f` (bounding box fb = {xmin, ymin, xmax, ymax}) against the closed
// rectangle [x0, x1] x [y0, y1] of raster space. Exact.
Category classify(const ScreenFacet& f, const double fb[4], double x0, double y0, double x1, double y1);

// Whether core/fill, filling `f` in row blocks of kRowBlock as the z-buffer does, covers the
// centre of pixel (i, j) of a raster `width` wide, and the ndc depth it computes there: the same
// doubles (the edge set-up of core/fill's for_each_edge, stepped line by line from the block's
// first row, then along the span from its first covered centre).
bool fill_sample(const ScreenFacet& f, int width, int i, int j, double& z);

}  // namespace warnock

// Renders the ctx's scene at the camera's raster, one sample per pixel centre, by area
// subdivision of the opaque facets; coverage is core/fill's, so the ids equal the z-buffer's
// except at exact depth ties. Transparency and shadows through core/samples' shade_visible.
// Writes stats["warnock"]: windows by depth and by outcome, facet-window tests by category,
// windows per pixel. The output does not depend on `threads` (0: all cores).
SampleImage render_warnock(const RenderContext& ctx, Stats& stats, int threads = 0);

// The exact variant (--aa exact --algo warnock, warnock/exact.cpp): windows subdivided with the
// same exact categories against their closed rectangles, simple windows emitted whole (pixels of a
// surrounding facet in front of all, the window cut by the one facet meeting it), and every pixel
// that is not simple resolved as a polygon by clipping it with the front facet's convex pieces and
// cutting it where two depth planes cross. The VisibleMap of the ctx's scene at its raster, with
// transparent layers; stats["warnock_exact"]: windows, outcomes, regions, cuts. Windows of 4096
// pixels or more resolve their quarters in parallel; the map does not depend on `threads`.
VisibleMap warnock_exact_map(const RenderContext& ctx, Stats& stats, int threads = 0);

}  // namespace avis
