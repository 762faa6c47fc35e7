// The painter's algorithm's drawing, shared by the BSP painter and the depth sort: projected
// fragments filled back to front with core's fill and shading, no depth test.
#pragma once

#include "core/project.hpp"
#include "core/render.hpp"

#include <vector>

namespace avis::bsp {

// The raster rows [y0, y1) that may hold samples of a projected fragment (none when it is empty).
void row_range(const ScreenFacet& sf, int height, int& y0, int& y1);

// Fills `screen` in order (back to front) into `img` (the ctx's raster, background where nothing
// is drawn): each sample takes the colour of the last opaque fragment over it, a transparent one
// composites over it (I = Kt Ir + (1 - Kt) I_behind), id = the last drawn. With ctx.shadows(), a
// first pass over the opaque fragments finds each sample's visible facet and depth for
// Shadows::classify, and the visible samples are shaded with their masks. Row block by row
// block: the output does not depend on `threads`.
void paint_in_order(const RenderContext& ctx, const std::vector<ScreenFacet>& screen, const std::vector<int>& y0,
                    const std::vector<int>& y1, SampleImage& img, Stats& stats, int threads);

}  // namespace avis::bsp
