// The plane-based exact kernel of the BSP (Bernstein & Fussell 2009, "Fast, exact, linear booleans";
// Nehring-Wirxel, Trettner & Kobbelt 2021, "Fast exact booleans for iterated CSG using
// octree-embedded BSPs"). Every plane is the plane of three input points (or of two input points
// and an input direction: a directional light's shadow volumes); every vertex is an input point,
// the intersection of an input segment's line with a plane, or the intersection of three planes.
// No vertex is ever built from another constructed vertex, so the degree of every predicate is
// bounded (at most 9 in the input coordinates) whatever the depth of the tree.
//
// Predicates are filtered: a static double filter for input points, interval arithmetic for
// constructed vertices, and exact evaluation (CGAL::Mpzf, a ring type: no division is needed)
// only when the filter cannot decide. Double coordinates: fragments that meet share their vertex
// objects (split vertices are deduplicated by construction key); a vertex whose filter box meets
// no other vertex's box is the only one at its exact point and takes the box centre; the others
// are rounded from their exact rational value (CGAL::Gmpq, then mpq_get_d), so equal exact points
// get bit-identical doubles however they were constructed (bsp/build.cpp, needs_exact).
#pragma once

#include "bsp/bsp.hpp"

#include <CGAL/Gmpq.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace avis::bsp {

// The geometry the predicates read: input points, planes and vertices (owned by the caller).
class Kernel {
public:
    explicit Kernel(const BspTree& t) : Kernel(t.points, t.planes, t.filters, t.vertices, t.vfilters) {}
    Kernel(const std::vector<Vec3>& points, const std::vector<Plane>& planes,
           const std::vector<PlaneFilter>& filters, const std::vector<Vertex>& vertices,
           const std::vector<VertexFilter>& vfilters)
        : pts_(points), planes_(planes), filters_(filters), verts_(vertices), vfilters_(vfilters) {}

    // Side of vertex v with respect to plane p: +1 front, -1 back, 0 on the plane. Exact.
    int side(uint32_t v, int32_t p) const;
    // Side of a double point (an input point or the eye) with respect to plane p. Exact.
    int side(const Vec3& x, int32_t p) const;
    // Sign of n_p . d: the side of the point at infinity in direction d (parallel views). Exact.
    int side_direction(const Vec3& d, int32_t p) const;
    // Sign of n_p . n_q: +1 when two coplanar planes have the same orientation. Exact.
    int orientation(int32_t p, int32_t q) const;
    // The exact coordinates of vertex v.
    std::array<CGAL::Gmpq, 3> exact(uint32_t v) const;
    // Double coordinates of vertex v, a function of its exact value only (mpq_get_d of each
    // exact rational coordinate).
    Vec3 rounded(uint32_t v) const;
    // The filter box of vertex v (interval arithmetic on its construction).
    VertexFilter box(const Vertex& v) const;

private:
    static bool v_line_in(const Plane& P, const Plane& Q, const Plane& R);
    int side_edge(const Vertex& v, int32_t p) const;
    int side_triple(const Vertex& v, int32_t p) const;

    const std::vector<Vec3>& pts_;
    const std::vector<Plane>& planes_;
    const std::vector<PlaneFilter>& filters_;
    const std::vector<Vertex>& verts_;
    const std::vector<VertexFilter>& vfilters_;
};

// Static filter (round-to-nearest) of sign(n . (x - a)) for an exact point x with |x - c| <= rad
// per coordinate and an exact normal n with |n - f.n| <= f.r. With u = fl(c - a), the usual
// forward error analysis gives |n . (x - a) - fl(f.n . u)| <= sum_i (r_i + 6 eps |n_i| + 2 eps r_i)
// |u_i| + (|n_i| + r_i) rad_i, inflated by (1 + 32 eps) for the rounding of the bound itself:
// B = f.w . |u| + f.m . rad (see plane_filter). Returns 2 when undecided.
inline int filtered_side(const PlaneFilter& f, const Vec3& a, const Vec3& c, const Vec3& rad) {
    const Vec3 u = c - a;
    const double v = f.n.x * u.x + f.n.y * u.y + f.n.z * u.z;
    const double B = f.w.x * std::abs(u.x) + f.w.y * std::abs(u.y) + f.w.z * std::abs(u.z) + f.m.x * rad.x +
                     f.m.y * rad.y + f.m.z * rad.z;
    if (B > 1e-250) {  // away from underflow the bound holds
        if (v > B) return 1;
        if (v < -B) return -1;
    }
    return 2;
}

// True when three points are collinear (exact); such triples cannot define a plane.
bool collinear_points(const Vec3& a, const Vec3& b, const Vec3& c);
// Sign of det(u1 - u0, v1 - v0, w1 - w0), exact (the differences are not rounded).
int det_sign(const Vec3& u0, const Vec3& u1, const Vec3& v0, const Vec3& v1, const Vec3& w0, const Vec3& w1);
// Sign of ((b - a) x (c - a)) . d, exact: the side of the point at infinity in direction d with
// respect to the oriented plane through a, b, c (a parallel view's eye).
inline int direction_side(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return det_sign(a, b, a, c, Vec3(0), d);
}
// The filter data of the plane through a, b, c.
PlaneFilter plane_filter(const Vec3& a, const Vec3& b, const Vec3& c);
// The filter data of the plane through a, b, c in f, when interval arithmetic shows that the
// points are not collinear (true); false when it cannot tell (collinear_points decides).
bool proper_plane_filter(const Vec3& a, const Vec3& b, const Vec3& c, PlaneFilter& f);
// The filter data of the plane through a, b parallel to direction d (normal (b - a) x d).
PlaneFilter plane_filter_direction(const Vec3& a, const Vec3& b, const Vec3& d);

}  // namespace avis::bsp
