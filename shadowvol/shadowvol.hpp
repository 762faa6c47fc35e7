// shadowvol/: cast shadows, the course's "ombres portées" (both of its algorithms):
//   - volume: shadow-volume polygons per light (per facet, or per silhouette edge of a closed
//     manifold mesh) and the counter C = C0 + visible - hidden polygons in front of the point,
//     in the shadow when C > 0 (volume_shadows.hpp; the exact VisibleMap split in exact_split.hpp);
//   - map: the two-pass z-buffer from the light (shadow_map.hpp).
// The visibility algorithms see only core/shadow.hpp's Shadows interface.
#pragma once

#include "core/error.hpp"
#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"

namespace avis {

// Builds the shadows of ctx.lights() for ctx.camera() with `opt.method` (none: a null
// pointer). The render context, its scene and camera must outlive the result. Errors: more than
// kMaxShadowLights lights, a shadow map size outside [1, 16384], a negative or non-finite bias.
// Adds stats["shadows"] (method, lights, polygons, volumes, volumes containing the eye, time).
Result<ShadowsPtr> make_shadows(const RenderContext& ctx, const ShadowOptions& opt, Stats& stats);

}  // namespace avis
