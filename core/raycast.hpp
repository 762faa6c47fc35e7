// Ray casting (Appel 1968): for each sample, the nearest facet hit by the ray through it.
// An independent reference for the other algorithms: it shares the camera and the shading but
// not the clipping, projection or fill. Facets are found through a bounding volume hierarchy
// over their world-space boxes; the hit test is the ray-plane intersection and an even-odd
// point-in-polygon test on the facet's plane, kept when the hit lies inside the view volume.
#pragma once

#include "core/render.hpp"

namespace avis {

SampleImage render_raycast(const RenderContext& ctx, Stats& stats, int threads = 0);

}  // namespace avis
