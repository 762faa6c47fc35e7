// Shadow volumes of the course ("ombres portées", volumes d'ombre): the volume of a facet facing
// the light is bounded by the facet itself, by the planes through the light and the facet's edges,
// and by the view pyramid. For a closed manifold mesh the union of its facets' volumes is bounded
// by the light-facing facets (caps) and one quad per silhouette edge (Crow 1977; Bergeron 1986).
//
// Exactness: every decision is an orientation on input points (shadow::orient): facing is
// orient(cap plane, L); the plane through the light and edge (a, b) is orient(L, a, b, .); polygon
// signs are those planes against the eye. Vertices built by extruding an edge away from the light
// exist only to rasterize the polygons: no decision reads them.
#pragma once

#include "core/camera.hpp"
#include "core/scene.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"
#include "shadowvol/predicates.hpp"

#include <vector>

namespace avis::shadow {

// A convex planar piece of a facet, with the facet's winding: input points only.
struct Cap {
    std::vector<Vec3> v;
    int facet = -1;
};

// The convex pieces of a facet: the facet's outer ring when it is strictly convex (after removing
// repeated and collinear vertices), else the non-degenerate triangles of its ear-clipping
// triangulation (holes included). Zero-area facets have none.
std::vector<Cap> facet_caps(const Facet& f, int facet_index);

struct ShadowVolume {
    int light = 0;
    int object = -1;          // the closed mesh (Scene::objects) a silhouette volume belongs to; -1: per piece
    std::vector<Cap> caps;    // light-facing pieces: a point's count in this volume is the number of caps
                              // the segment from it to the light crosses (1 or 0 for a per-piece volume)
    int first_polygon = 0, polygon_count = 0;
    int eye = 0;              // count at the eye (perspective cameras; -1 for parallel ones)
    int near = 0;             // caps whose volume holds the whole near rectangle: the constant part of C0
    bool per_pixel = false;   // the near rectangle may meet the volume's boundary: count per raster point
    std::vector<int> near_caps;  // the caps whose volume may meet the near rectangle (per raster point)
};

struct VolumeStats {
    size_t closed_meshes = 0;     // objects whose shadows are silhouette volumes (per light)
    size_t open_fallback = 0;     // objects cast per piece: open, non-manifold or badly oriented (per light)
    size_t light_inside = 0;      // closed objects cast per piece because the light is inside them
    size_t in_plane = 0;          // pieces whose plane contains the light: they cast nothing
    size_t silhouette_edges = 0;
    size_t per_pixel = 0;         // volumes whose count varies over the near rectangle
    size_t per_pixel_caps = 0;    // caps evaluated per raster point for those
    size_t lights_at_eye = 0;     // lights exactly at the eye, skipped: they shadow no visible point
};

// Every volume of every light for one camera.
struct ShadowVolumes {
    std::vector<HPoint> lights;
    HPoint eye;
    std::vector<ShadowVolume> volumes;
    std::vector<ShadowPolygon> polygons;      // ShadowPolygon::volume indexes `volumes`
    std::vector<char> quad;                   // per polygon: 1 a quad through the light, 0 a cap
    std::vector<int> near_count;              // per light: sum of `near` over its volumes
    std::vector<int> eye_count;               // per light: sum of `eye` (perspective), C0 of the course
    std::vector<std::vector<int>> per_pixel;  // per light: the per-pixel volumes
    VolumeStats stats;

    // The count of volume `v` at point x: the number of its caps the segment x -> light crosses
    // (exactly; touching a boundary does not count).
    int count(const ShadowVolume& v, const HPoint& x) const;
    // C0 for a ray starting on the near plane at world point `p`: the volumes containing p.
    int start_count(int light, const Vec3& p) const;
};

// Builds the volumes of `lights` (RenderContext::lights()) for `cam`. The caller must provide at most
// kMaxShadowLights lights. Quads are extruded far enough beyond the scene, the eye and the near
// rectangle that, clipped by the view volume, they bound every visible point's count.
ShadowVolumes build_shadow_volumes(const Scene& scene, const std::vector<Light>& lights, const Camera& cam);

// The projective point of a light: a point light is finite, a directional one at infinity.
HPoint light_point(const Light& l);
// The eye: finite for a perspective camera, at infinity (towards the eye) for a parallel one.
HPoint eye_point(const Camera& cam);
// The world point where the ray of raster point (x, y) enters the view volume (the near plane).
Vec3 near_point(const Camera& cam, double x, double y);

}  // namespace avis::shadow
