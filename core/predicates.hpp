// Exact predicates on double input: a thin adapter over CGAL's filtered kernel (Epick), so the
// rest of the code sees geometry, not library plumbing. Every geometric decision goes through
// here (or through an algorithm's own exact kernel), never through an epsilon.
#pragma once

#include "core/geometry.hpp"

#include <cmath>

namespace avis::exact {

// Sign of the 2D orientation of (a, b, c): +1 counter-clockwise (y up), -1 clockwise, 0 collinear.
int orient2d(const Vec2& a, const Vec2& b, const Vec2& c);
// Sign of the 3D orientation of (a, b, c, d): 0 when coplanar.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c);
// True when every vertex of every ring lies exactly on one line (or fewer than two are distinct).
bool collinear(const std::vector<Ring3>& rings);
// True when every vertex of every ring lies exactly on one plane (or all are collinear).
bool coplanar(const std::vector<Ring3>& rings);
// The convex hull of `points` (Andrew's monotone chain with exact orient2d on the doubles;
// repeated and collinear points dropped), counter-clockwise (orient2d > 0 inside); empty when the
// points span no area. `points` is sorted and deduplicated in place.
void convex_hull(std::vector<Vec2>& points, std::vector<Vec2>& hull);

// The side of points with respect to the plane through a, b, c: orient3d(a, b, c, x), with the
// plane's 2x2 minors computed once and Shewchuk's static error bound for orient3d (the same
// expansion of det(b - a, c - a, x - a) along x - a); the exact predicate when the bound cannot
// decide. a, b, c must outlive it.
class PlaneSide {
public:
    PlaneSide() = default;
    PlaneSide(const Vec3& a, const Vec3& b, const Vec3& c) : a_(&a), b_(&b), c_(&c) {
        const Vec3 u = b - a, v = c - a;
        const double p0 = u.y * v.z, q0 = u.z * v.y, p1 = u.z * v.x, q1 = u.x * v.z, p2 = u.x * v.y, q2 = u.y * v.x;
        m_ = {p0 - q0, p1 - q1, p2 - q2};
        perm_ = {std::fabs(p0) + std::fabs(q0), std::fabs(p1) + std::fabs(q1), std::fabs(p2) + std::fabs(q2)};
    }
    int operator()(const Vec3& x) const {
        const Vec3 w = x - *a_;
        const double det = w.x * m_.x + w.y * m_.y + w.z * m_.z;
        const double perm = std::fabs(w.x) * perm_.x + std::fabs(w.y) * perm_.y + std::fabs(w.z) * perm_.z;
        // (7 + 56 eps) eps, eps = 2^-53; outside [1e-250, 1e250] under- or overflow may void it.
        const double bound = 7.7715611723761060e-16 * perm;
        if (perm > 1e-250 && perm < 1e250) {
            if (det > bound) return 1;
            if (-det > bound) return -1;
        }
        return orient3d(*a_, *b_, *c_, x);
    }
    const Vec3& a() const { return *a_; }
    const Vec3& b() const { return *b_; }
    const Vec3& c() const { return *c_; }

private:
    const Vec3 *a_ = nullptr, *b_ = nullptr, *c_ = nullptr;
    Vec3 m_{0}, perm_{0};
};

}  // namespace avis::exact
