// Exact coverage by tiles (--aa exact --algo tiles): Catmull's per-pixel hidden-surface computation
// (core/exact/coverage.hpp) run tile by tile, each tile with its own front-to-back order, so that
// no global order (no BSP of the whole scene) is needed and tiles run in parallel.
//
// Per view: every facet is clipped, projected and cut into convex pieces once, and binned into the
// square tiles its raster box meets. Per tile: the facets are sorted by their nearest depth, and
// each pair whose raster boxes overlap inside the tile and whose depth ranges overlap is ordered
// by exact tests on its input points (Newell, Newell and Sancha 1972, tests 3 and 4: one facet
// wholly on the far side of the other's plane, or wholly on the eye's side; exact orient3d), then,
// when neither holds, by an exact separation test of their projections (orient2d on the raster
// doubles the accumulator reads). The sorted order is kept when every constraint agrees with it,
// else the constraints give a topological order. A tile with a pair that no test orders (facets
// that pierce each other, or a cycle) gets a BSP of its own facets (bsp/build.cpp), walked front
// to back. The tiles' maps are concatenated pixel by pixel.
//
// Exactness: every order decision is an exact predicate on input points or on the projected
// doubles; the depth ranges only choose which pairs need one: a pair is skipped when one facet's
// depth along the view axis (the camera's rounded affine depth, evaluated with a rigorous error
// bound) is wholly below the other's, which the sort order then respects. Coplanar facets that
// overlap are ordered by facet index (the z-buffer's first-drawn rule). The map is a function of
// the scene, the camera and the tile size only: bit-identical for any thread count.
#pragma once

#include "bsp/bsp.hpp"
#include "core/shading.hpp"
#include "core/stats.hpp"
#include "core/exact/visible_map.hpp"

namespace avis {

struct ClosedObjects;

struct TilesOptions {
    int tile = 16;    // tile side in pixels (>= 1)
    int threads = 0;  // 0: every core; the map does not depend on it
    BspOptions bsp;   // the local trees of tiles that need one
};

// The exact VisibleMap of ctx's scene and camera. Only the rows of tiles that hold the rows
// asked for (RenderContext::set_rows) are computed; the pixels of the other rows hold no region.
// The regions of a pixel do not depend on the rows asked for. With `closed` (find_closed_objects of that
// scene, core/backface.hpp), the back faces of closed objects seen from outside are skipped.
VisibleMap tiles_exact_map(const RenderContext& ctx, Stats& stats, const TilesOptions& opt = {},
                           const ClosedObjects* closed = nullptr);

}  // namespace avis
