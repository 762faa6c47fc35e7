// Exact orientation predicates on points that may lie at infinity, for shadow volumes: a
// directional light (and the eye of a parallel camera) is a point at infinity, so "the plane
// through the light and an edge" is orient(L, a, b, .) whether L is finite or not. Every argument
// is an input double (a vertex, a light position or direction, the eye); nothing is constructed.
// Interval filter first, exact evaluation (CGAL::Mpzf) when the interval contains zero.
#pragma once

#include "core/geometry.hpp"

namespace avis::shadow {

// A point of projective space: `w` = 1 a finite point `v`, `w` = 0 the point at infinity in
// direction `v` (the end of the rays p + t v, t -> +inf).
struct HPoint {
    Vec3 v{0};
    int w = 1;
    static HPoint finite(const Vec3& p) { return {p, 1}; }
    static HPoint at_infinity(const Vec3& d) { return {d, 0}; }
};

// Sign of det[q - p, r - p, s - p] (an infinite point contributes its direction instead of a
// difference): +1 when s is on the side the normal (q - p) x (r - p) points to, -1 on the other
// side, 0 when the four are coplanar. At least one of the four must be finite.
int orient(const HPoint& p, const HPoint& q, const HPoint& r, const HPoint& s);

inline int orient(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
    return orient(HPoint::finite(p), HPoint::finite(q), HPoint::finite(r), HPoint::finite(s));
}

// Segment crossing a convex planar polygon `v` (input points, at least 3, strictly convex, any
// orientation), from finite `p` to `q` (finite, or at infinity: a ray). `inside`: the open
// segment meets the polygon's relative interior at one point. `tie`: it touches the polygon's
// boundary or plane without crossing it cleanly (an endpoint on the plane, the line through an
// edge or a vertex, or the segment in the plane).
struct Crossing {
    bool inside = false;
    bool tie = false;
};
Crossing cross_convex(const HPoint& p, const HPoint& q, const std::vector<Vec3>& v);

}  // namespace avis::shadow
