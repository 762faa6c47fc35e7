// The exact pipeline (--aa exact), assembled in this one place for every command that renders or
// compares exact views (`avis render`, `avis check`, `avis bench`):
//
//   producer (a VisibleMap of the ctx's camera: bsp_exact_map, scanline_exact_map)
//     -> Shadows::split (when the ctx has shadows: opaque regions cut into lit and shadowed
//        pieces, VisibleRegion::shadow; shadowvol's split_by_shadow_polygons for volumes)
//     -> render_exact (the box-filtered pixels) and/or write_svg (the map itself).
//
// core does not know the producers (they live in bsp/ and scanline/): the caller passes one, as
// cli/algorithms.cpp's PreparedAlgorithm::exact does.
#pragma once

#include "core/render.hpp"
#include "core/shading.hpp"
#include "core/stats.hpp"
#include "core/exact/visible_map.hpp"

#include <functional>
#include <string>
#include <vector>

namespace avis {

// An exact producer: the VisibleMap of the scene for the ctx's camera; its stats go to `stats`.
using ExactProducer = std::function<VisibleMap(const RenderContext& ctx, Stats& stats)>;

struct ExactOptions {
    bool frame = true;  // resolve the map into pixels (render_exact); false: the map only
    int threads = 0;    // render_exact's threads (0: all cores); the output does not depend on it
};

// One exact view.
struct ExactView {
    VisibleMap map;  // the producer's map, split by the ctx's shadows when it has some
    Frame frame;     // render_exact(map, ctx) with its own stats; empty when !ExactOptions::frame
};

// Runs producer -> shadow split -> render_exact for `ctx` (its camera, shading and shadows,
// RenderContext::set_shadows). The producer's and the split's stats go to `stats`. SVG output is
// write_svg(view.map, ctx) (core/exact/svg.hpp).
ExactView exact_view(const ExactProducer& producer, const RenderContext& ctx, const ExactOptions& opt, Stats& stats);

// The visible area (px^2) of every facet id (0 .. the larger of max_id() and the input's face count
// - 1, so a face dropped at loading is listed with 0): the areas of the map's regions whose
// opaque facet has that id (the pieces of a triangulated face share its id), summed in map order.
// Regions seen through transparent facets count for the opaque facet behind them.
std::vector<double> visible_area_by_id(const VisibleMap& map, const Scene& scene);
// The same as CSV (`avis render --areas`): the header "id,visible_area_px2", then one line per id,
// the area printed with 17 significant digits (the double round-trips).
std::string visible_area_csv(const std::vector<double>& area_by_id);

}  // namespace avis
