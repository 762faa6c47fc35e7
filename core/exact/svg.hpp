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

namespace avis {

std::string encode_svg(const VisibleMap& map, const RenderContext& ctx);
// Written atomically (core/io/image.hpp's write_file_atomic).
Status write_svg(const std::string& path, const VisibleMap& map, const RenderContext& ctx);

}  // namespace avis
