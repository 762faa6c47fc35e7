// The rows a projected polygon's fill may touch, for the shadow passes that fill row blocks in
// parallel (the volumes' polygons, the shadow map's facets).
#pragma once

#include "core/project.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace avis::shadow {

// [first, last] rows of a raster `height` rows high that may hold a sample centre (j + 0.5) of
// `sf`: its vertices' y extent, widened by half a row on each side (a filter on which row blocks
// fill it, never a coverage decision). Empty (first > last) when `sf` has no vertex.
inline std::pair<int, int> sample_rows(const ScreenFacet& sf, int height) {
    double lo = INFINITY, hi = -INFINITY;
    for (const ScreenRing& r : sf.rings)
        for (const ScreenVertex& v : r) {
            lo = std::min(lo, v.p.y);
            hi = std::max(hi, v.p.y);
        }
    if (!(lo <= hi)) return {0, -1};
    return {std::max(0, int(std::floor(lo - 0.5))), std::min(height - 1, int(std::ceil(hi)))};
}

}  // namespace avis::shadow
