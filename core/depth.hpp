// The depth layer of a view (`avis render --depth`, the EXR `Z` channel, the Python module's depth):
// per pixel, the view-space depth of the nearest facet at the pixel centre.
#pragma once

#include "core/io/image.hpp"
#include "core/shading.hpp"

namespace avis {

// One channel, row 0 at the top: the distance from the eye's plane along the viewing direction
// (world units, -z in the camera's view space) of the nearest facet whose fill (core/fill.hpp) holds
// the pixel centre, transparent facets included (the facet of the ids layer; at an exact depth tie
// both facets have the same depth), +infinity where no facet does. Uses ctx's camera at one sample
// per pixel; the result does not depend on `threads`.
Image depth_image(const RenderContext& ctx, int threads = 0);

}  // namespace avis
