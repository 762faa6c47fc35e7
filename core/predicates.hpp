// Exact predicates on double input: a thin adapter over CGAL's filtered kernel (Epick), so the
// rest of the code sees geometry, not library plumbing. Every geometric decision goes through
// here (or through an algorithm's own exact kernel), never through an epsilon.
#pragma once

#include "core/geometry.hpp"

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

}  // namespace avis::exact
