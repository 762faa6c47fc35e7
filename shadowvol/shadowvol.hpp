// shadowvol/: cast shadows, the course's "ombres portées" (both of its algorithms):
//   - volume: shadow-volume polygons per light (per facet, or per silhouette edge of a closed
//     manifold mesh) and the counter C = C0 + visible - hidden polygons in front of the point,
//     in the shadow when C > 0 (volume_shadows.hpp; the exact VisibleMap split in exact_split.hpp);
//   - map: the two-pass z-buffer from the light (shadow_map.hpp).
// The visibility algorithms see only core/shadow.hpp's Shadows interface.
#pragma once

#include "core/error.hpp"
#include "core/io/image.hpp"
#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"

namespace avis {

// Builds the shadows of ctx.lights() for ctx.camera() with `opt.method` (none: a null
// pointer). The render context, its scene and camera must outlive the result. Errors: more than
// kMaxShadowLights lights, a shadow map size outside [1, 16384], a negative or non-finite bias.
// Adds stats["shadows"] (method, lights, polygons, volumes, volumes containing the eye, time).
Result<ShadowsPtr> make_shadows(const RenderContext& ctx, const ShadowOptions& opt, Stats& stats);

// The course's counter at every pixel centre of ctx's camera for its first light, as layers
// (`avis render --shadow-counts`): `counts` has 3 channels, C0 (the volumes holding the start of
// the pixel's ray), the shadow polygons strictly in front of the visible point facing the eye
// (+1 each) and facing away (-1 each); `hidden` has 1, the polygons strictly behind it (within
// the view volume: the far plane clips them like facets). The
// visible point is the z-buffer's (core fill, nearest opaque facet, ties to the facet first in the
// scene); polygons of the visible facet's own volume and at its depth are in no layer; where no
// facet is visible only C0 is written (the other layers are 0: there is no visible point). C0 + front - back > 0 is the counter's
// shadow (a scene without lights has the headlight). Errors: more than kMaxShadowLights lights.
struct ShadowCountImages {
    Image counts, hidden;
};
Result<ShadowCountImages> shadow_count_images(const RenderContext& ctx, int threads, Stats& stats);

}  // namespace avis
