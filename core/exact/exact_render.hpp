// Exact area-coverage antialiasing of the course ("anticrénelage" without supersampling):
// C = (1/A) sum_i A_i C_i over the regions i of the pixel, A_i their exact area (box filter), the
// background over the rest of the pixel. Shading per region: flat is exact; Gouraud (linear on the
// facet) is integrated as area times the value at the centroid of the region-in-pixel; Phong is
// evaluated at that centroid. Transparent layers are composited front to back with
// I = Kt Ir + (1 - Kt) I_behind. alpha is the covered fraction (transparent coverage counts);
// ids are those of the region containing the pixel centre (its nearest facet, transparent or not),
// by exact point-in-polygon with a consistent boundary rule. Shadows: each region is shaded with its
// shadow mask (VisibleRegion::shadow, set by Shadows::split); when the ctx has shadows, the
// frame's shadow layer is the area of the regions in the shadow of light 0.
#pragma once

#include "core/render.hpp"
#include "core/exact/visible_map.hpp"

namespace avis {

// Resolves `map` (built at the raster size of ctx.camera()) into a frame. The output does not
// depend on `threads`. Adds stats["time"]["resolve"] and the region count.
Frame render_exact(const VisibleMap& map, const RenderContext& ctx, int threads = 0);

// The colour of region `r` of pixel `pixel`: its facet's shading at the region's centroid (or the
// background), with the transparent layers in front composited over it.
Vec3 region_color(const VisibleMap& map, size_t pixel, const VisibleRegion& r, const RenderContext& ctx);

}  // namespace avis
