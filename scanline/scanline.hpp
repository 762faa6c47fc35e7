// The scanline hidden-surface algorithm (Watkins 1970; the course's "algorithme à balayage de
// lignes"): all facets at once, an edge table keyed by first scanline, an active edge list
// updated incrementally from line to line, and per scanline the spans between the crossings.
#pragma once

#include "core/render.hpp"
#include "core/samples.hpp"
#include "core/exact/visible_map.hpp"

#include <cstdint>
#include <vector>

namespace avis {

enum class ScanlineMode {
    span,   // --algo scanline: visibility resolved per span (depths at span ends and where two
            // facets' depth lines cross), not per pixel
    zbuf,   // --algo scanline-zbuf: the course's simple variant, a one-line z-buffer per scanline
};

// Renders the ctx's scene at the camera's raster resolution, one sample per pixel centre.
// Coverage is exactly core/fill.hpp's (pixel centres, top-left rule, even-odd per facet), so the
// ids equal render_zbuffer's at every sample except at depth ties. Tie rule: on equal depth the
// facet earlier in the scene wins (the z-buffer keeps the first facet drawn). Transparent
// facets in front of the nearest opaque one are composited back to front with
// I = Kt Ir + (1 - Kt) I_behind; the id is that of the nearest facet, transparent or not.
// Writes stats["scanline"] (active edges max/mean, spans, depth comparisons, crossings found)
// and stats["time"]. The output does not depend on `threads` (0: all cores).
// Shadows: when ctx.shadows() is a volume method, its polygons join the edge table and the
// active edge list as invisible polygons and the course's counter is evaluated along their spans
// (C = start_count + the signs of the polygons strictly in front of the visible point, except on
// their own caster; in the shadow when C > 0); the masks equal the generic Shadows::classify's
// (core fill's depths over the same row blocks). Other methods go through classify().
SampleImage render_scanline(const RenderContext& ctx, Stats& stats, ScanlineMode mode, int threads = 0);

// What render_scanline shades: the projected scene, per sample the opaque facet visible (-1: none)
// and its ndc depth, and with volume shadows the scanline counter's masks (else empty).
struct ScanlineSamples {
    ProjectedScene proj;
    std::vector<int> winner;
    std::vector<double> depth;
    std::vector<uint32_t> shadow;
};
ScanlineSamples scanline_samples(const RenderContext& ctx, Stats& stats, ScanlineMode mode, int threads = 0);

// Exact visibility by trapezoids in pixel-row strips (scanline/exact_sweep.cpp): the
// VisibleMap of raster-space facets (rings[0] outer, others holes, even-odd; depth = ndc z on the
// plane through three of a facet's vertices). `transparent[k]` says whether facets[k] is; region
// facets are facets[k].facet, layers front to back. Ties in depth: the earlier facet is in front.
// Writes stats["scanline_exact"] when `stats` is given.
VisibleMap scanline_visible_map(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent, int width,
                                int height, Stats* stats = nullptr);
// The same for the ctx's scene (clipped and projected by core) at the camera's raster: the
// input of core's render_exact (--aa exact --algo scanline). Adds stats["time"] phases.
VisibleMap scanline_exact_map(const RenderContext& ctx, Stats& stats);

}  // namespace avis
