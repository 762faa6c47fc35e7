#include "core/predicates.hpp"

#include <algorithm>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace avis::exact {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_2 p2(const Vec2& v) { return {v.x, v.y}; }
K::Point_3 p3(const Vec3& v) { return {v.x, v.y, v.z}; }
}  // namespace

// Two equal points make the determinant exactly zero: answered without the filters (which
// cannot certify a zero and fall through to exact arithmetic).
int orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
    if (a == b || b == c || a == c) return 0;
    return int(CGAL::orientation(p2(a), p2(b), p2(c)));
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    if (a == b || a == c || a == d || b == c || b == d || c == d) return 0;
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

void convex_hull(std::vector<Vec2>& p, std::vector<Vec2>& out) {
    std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    p.erase(std::unique(p.begin(), p.end()), p.end());
    out.clear();
    if (p.size() < 3) return;
    out.resize(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i) {  // lower chain: a point is kept only at a strict left turn
        while (k >= 2 && orient2d(out[k - 2], out[k - 1], p[i]) <= 0) --k;
        out[k++] = p[i];
    }
    for (size_t i = p.size() - 1, lo = k + 1; i-- > 0;) {  // upper chain
        while (k >= lo && orient2d(out[k - 2], out[k - 1], p[i]) <= 0) --k;
        out[k++] = p[i];
    }
    out.resize(k - 1);  // the last point is the first
    if (out.size() < 3) out.clear();
}

}  // namespace avis::exact
