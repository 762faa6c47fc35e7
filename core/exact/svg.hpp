// The VisibleMap as vector graphics: one SVG path per visible colour key (opaque facet
// plus the transparent facets in front of it), its regions merged where they touch: edges shared by
// two regions of the same key cancel (edges on pixel boundaries are first split at the vertices of
// the key lying on them), and what is left is chained into closed subpaths filled with the nonzero
// rule. Flat colours (the mean colour of the key's regions), no hidden geometry. Raster space is
// SVG user space (x right, y down, one unit per pixel).
#pragma once

#include "core/error.hpp"
#include "core/shading.hpp"
#include "core/exact/visible_map.hpp"

#include <string>
#include <vector>

namespace avis {

// The merged regions of one colour key: the opaque facet (-1: none), the transparent facets in
// front, the shadow mask, the mean colour, and the boundary as closed loops (outer boundaries
// counter-clockwise in raster space, holes the other way: filled with the nonzero rule). A loop
// keeps a vertex only where its boundary changes line (VisibleMap::lines, when the producer kept
// them): with them the loops do not depend on the raster's pixel grid.
struct SvgRegion {
    int facet = -1;
    std::vector<int> layers;
    uint32_t shadow = 0;
    Vec3 color{0};
    double area = 0;  // the sum of the key's region areas (px^2)
    std::vector<Ring2> loops;
};
// `covered`: when given, the loops of the union of all regions (the outline of what is covered).
std::vector<SvgRegion> svg_regions(const VisibleMap& map, const RenderContext& ctx, std::vector<Ring2>* covered = nullptr);

std::string encode_svg(const VisibleMap& map, const RenderContext& ctx);
// Written atomically (core/io/image.hpp's write_file_atomic).
Status write_svg(const std::string& path, const VisibleMap& map, const RenderContext& ctx);

}  // namespace avis
