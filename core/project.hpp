// From world-space facets to raster-space polygons: transform to homogeneous clip space,
// Sutherland-Hodgman clipping against the six planes of the view volume ring by ring, then the
// pinned raster transform. Attributes are carried divided by w, for perspective-correct
// interpolation.
#pragma once

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "core/scene.hpp"

#include <vector>

namespace avis {

// What is interpolated across a facet.
struct Attr {
    Vec3 world{0};   // world position
    Vec3 normal{0};  // shading normal (world space, not normalised after interpolation)
    Vec3 color{0};   // Gouraud intensity
    Vec2 uv{0};

    Attr& operator+=(const Attr& o) { world += o.world; normal += o.normal; color += o.color; uv += o.uv; return *this; }
    Attr& operator-=(const Attr& o) { world -= o.world; normal -= o.normal; color -= o.color; uv -= o.uv; return *this; }
    Attr& operator*=(double s) { world *= s; normal *= s; color *= s; uv *= s; return *this; }
    friend Attr operator+(Attr a, const Attr& b) { return a += b; }
    friend Attr operator-(Attr a, const Attr& b) { return a -= b; }
    friend Attr operator*(Attr a, double s) { return a *= s; }
};

// A vertex in homogeneous clip space with its attributes (not divided).
struct ClipVertex {
    Vec4 clip;
    Attr attr;
};
using ClipRing = std::vector<ClipVertex>;

// A vertex in raster space: p = (x, y, z_ndc); inv_w = 1/w; attr_w = attr / w.
struct ScreenVertex {
    Vec3 p;
    double inv_w = 1;
    Attr attr_w;

    Attr attr() const { return attr_w * (1.0 / inv_w); }
};
using ScreenRing = std::vector<ScreenVertex>;

// A clipped, projected facet. `facet` indexes Scene::facets; `id` is the facet id (pinned).
struct ScreenFacet {
    int facet = 0;
    int id = 0;
    std::vector<ScreenRing> rings;
};

// Sutherland-Hodgman: clips one ring against the six planes -w <= x, y, z <= w.
// A ring partly behind the eye is cut at the near plane, never wrapped around.
ClipRing clip_ring(const ClipRing& ring);

// A world ring clipped by the view volume and projected, as the convex hull of its projected
// vertices (exact::convex_hull): rounding can leave a projected convex polygon with a reflex spike
// one ulp wide, whose edge line would cut at a random angle; the hull's edges are supporting lines
// and it differs from the polygon by rounding only. Counter-clockwise, orient2d > 0 inside.
struct ProjectedHull {
    std::vector<Vec2> v;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // its bounding box
    double z0 = 0;                          // the smallest raster depth of its vertices (a filter)
};
// False when nothing of positive area is left.
bool project_hull(const Camera& cam, const Vec3* w, size_t n, ProjectedHull& out);

// Clips one ring and appends its projection to out.rings when at least 3 vertices remain.
void project_ring(const Camera& cam, const ClipRing& ring, ScreenFacet& out);

// The raster points of the triangle w[0..2] when it lies inside the view volume (no clipping): the
// points project_ring gives its vertices. False, out untouched, when some vertex is outside.
bool project_triangle(const Camera& cam, const Vec3* w, Vec3* out);

// Projects `facet` with `cam`: clip ring by ring, drop rings with fewer than 3 vertices.
// Returns false when nothing of the facet is inside the view volume.
bool project_facet(const Camera& cam, const std::vector<ClipRing>& rings, int facet_index, int id,
                   ScreenFacet& out);

// The raster (x, y) of a facet's world-space rings clipped to the view volume, without attributes:
// the same points project_facet gives for them. Rings with fewer than 3 vertices left are dropped;
// false when nothing is left. `out` is reused (its rings keep their capacity).
bool project_rings_xy(const Camera& cam, const std::vector<Ring3>& rings, std::vector<Ring2>& out);

// Three raster vertices of `f` (any ring) through which its depth plane is well conditioned: p the
// first vertex, q the vertex farthest from p, r the vertex farthest from the line pq (doubles
// choose; the caller builds the plane exactly through them). The first non-collinear triple is not
// enough: vertices collinear in world space project to within rounding of a line, and a plane
// through such a sliver extrapolates the depth wildly across the facet. False when all vertices
// are collinear in (x, y), exactly: the facet covers no area.
bool depth_triple(const ScreenFacet& f, Vec3& p, Vec3& q, Vec3& r);

}  // namespace avis
