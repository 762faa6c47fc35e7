#include "core/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace avis::exact {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_2 p2(const Vec2& v) { return {v.x, v.y}; }
K::Point_3 p3(const Vec3& v) { return {v.x, v.y, v.z}; }
}  // namespace

int orient2d(const Vec2& a, const Vec2& b, const Vec2& c) { return int(CGAL::orientation(p2(a), p2(b), p2(c))); }

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return int(CGAL::orientation(p3(a), p3(b), p3(c), p3(d)));
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) { return CGAL::collinear(p3(a), p3(b), p3(c)); }

namespace {

// The first vertex a, the first one other than a (b) and the first one off the line ab (c) of
// `rings`, each null when there is none.
void spanning_points(const std::vector<Ring3>& rings, const Vec3*& a, const Vec3*& b, const Vec3*& c) {
    a = b = c = nullptr;
    for (const Ring3& r : rings)
        for (const Vec3& p : r) {
            if (!a) a = &p;
            else if (!b) { if (p != *a) b = &p; }
            else if (!collinear(*a, *b, p)) return void(c = &p);
        }
}

}  // namespace

bool collinear(const std::vector<Ring3>& rings) {
    const Vec3 *a, *b, *c;
    spanning_points(rings, a, b, c);
    return !c;
}

bool coplanar(const std::vector<Ring3>& rings) {
    // Three non-collinear vertices, then every vertex against their plane.
    const Vec3 *a, *b, *c;
    spanning_points(rings, a, b, c);
    if (!c) return true;
    for (const Ring3& r : rings)
        for (const Vec3& p : r)  // (a, b, c themselves are skipped: their exact zero defeats the filter)
            if (p != *a && p != *b && p != *c && orient3d(*a, *b, *c, p) != 0) return false;
    return true;
}

}  // namespace avis::exact
