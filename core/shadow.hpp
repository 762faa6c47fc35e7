// Shadows as the rest of the pipeline sees them (the course's "ombres portées"). The shadow
// geometry itself (shadow-volume polygons, the counter, the shadow map) lives in shadowvol/;
// core only defines what a visibility algorithm and the shading exchange with it:
//   - per sample, a mask of the lights the visible point is in the shadow of (bit j: light j of
//     RenderContext::lights()), which RenderContext::color() honours;
//   - per VisibleMap region, the same mask (VisibleRegion::shadow), after the exact path has
//     split regions into lit and shadowed pieces;
//   - the shadow-volume polygons, for algorithms that count them themselves (the scanline).
// A point is in the shadow of light j when the open segment from it to the light crosses a facet
// (what --shadow-mask measures). Every facet casts shadows, transparent ones included; only the
// opaque visible surface receives them (transparent layers in front are lit without shadows).
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/stats.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace avis {

class RenderContext;
struct ProjectedScene;
struct VisibleMap;

// object: lit and shadowed fragments per light in object space (bsp/shadow_fragments.hpp).
enum class ShadowMethod { none, volume, map, object };

struct ShadowOptions {
    ShadowMethod method = ShadowMethod::none;
    double bias = 1e-3;  // shadow map: depth bias, as a fraction of the light frustum's depth range
    int map_size = 2048;  // shadow map: resolution per side
    static Result<ShadowMethod> parse(const std::string& s);  // none | volume | map | object
};

// At most this many lights can cast shadows (one bit each in a mask).
constexpr int kMaxShadowLights = 32;

// One shadow polygon ("polygone d'ombre") of light `light`: a planar convex polygon in world space
// bounding the shadow volume of `volume`. `sign` is the course's value seen from the eye: +1 when
// it faces the eye (a ray from the eye enters the volume through it: "PO visible"), -1 when it
// faces away ("PO non visible"), 0 when the eye is in its plane (it then counts nowhere).
struct ShadowPolygon {
    Ring3 ring;
    int light = 0;
    int volume = -1;   // index of the volume (into ShadowVolumes::volumes)
    int caster = -1;   // index into Scene::facets of the facet whose cap or edge it is, -1: none
    int sign = 0;
    bool cap = false;  // a piece of the caster itself (its ring is the caster's input points), else a
                       // quad through the light and an edge
};

struct Scene;

// The counting rule every per-sample counter shares (shadowvol's generic pass and the scanline's):
// polygon `p`, at ndc depth `z` on the ray of a sample whose visible point is on opaque facet
// `receiver` at ndc depth `depth`, adds its sign when it is strictly in front (z < depth), except on
// its own caster and, for a cap, on a facet exactly coplanar with it (duplicate or coplanar
// facets): that point is on the volume's boundary, not inside. Coplanarity is decided exactly
// (orient3d on input points); it is only tested where the two depths agree to 1e-9 relative, as
// coplanar facets' depths do up to rounding (a filter on when to ask, not on the answer).
bool shadow_counts(const Scene& scene, const ShadowPolygon& p, int receiver, double z, double depth);

// The shadow state of the scene for one camera: built once per camera by shadowvol/ and queried
// by the algorithms. Implementations must be thread-safe for concurrent const calls.
class Shadows {
public:
    virtual ~Shadows() = default;

    virtual ShadowMethod method() const = 0;

    // Per sample k of the ctx's raster (row-major), sets mask[k] to the lights the visible
    // point is in the shadow of. The visible point of sample k is on opaque facet winner[k] (an
    // index into Scene::facets, -1: none, mask 0) at ndc depth depth[k] (the ray through the
    // sample centre). `mask` is resized to the sample count. `proj` is the algorithm's projected
    // scene when it has one; it may be empty (the BSP has fragments instead): implementations
    // must not need it. Adds stats["shadows"].
    virtual void classify(const RenderContext& ctx, const ProjectedScene& proj, const std::vector<int>& winner,
                          const std::vector<double>& depth, std::vector<uint32_t>& mask, Stats& stats,
                          int threads) const = 0;

    // The exact path: `map` with every opaque region split into pieces that are either lit or in
    // the shadow of each light (VisibleRegion::shadow set), so that shadow edges are exactly
    // antialiased. Adds stats["shadows"]. `threads` workers (0: all cores); the map does not
    // depend on it.
    virtual VisibleMap split(const VisibleMap& map, const RenderContext& ctx, Stats& stats, int threads = 0) const = 0;

    // Shadow-volume polygons of all lights (empty for the shadow map), for algorithms that count
    // them along their spans, and the count C0 the counter starts from at sample k for light j:
    // the number of volumes of light j that contain the point where the ray of sample k enters
    // the view volume (the eye for a perspective camera, unless the near plane crosses a volume
    // boundary).
    virtual const std::vector<ShadowPolygon>& polygons() const = 0;
    virtual int start_count(int light, double x, double y) const = 0;
};

using ShadowsPtr = std::shared_ptr<const Shadows>;

}  // namespace avis
