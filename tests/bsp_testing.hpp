// Test support for the BSP: exact oracles independent of the BSP kernel (rational planes and
// areas with CGAL::Gmpq), ray depths, and degenerate scene generators.
#pragma once

#include "bsp/bsp.hpp"
#include "bsp/kernel.hpp"
#include "support.hpp"

#include <CGAL/Gmpq.h>

#include <array>

namespace avis::test {

using Q = CGAL::Gmpq;
using QPoint = std::array<Q, 3>;

inline QPoint qpoint(const Vec3& p) { return {Q(p.x), Q(p.y), Q(p.z)}; }

// Sign of ((b - a) x (c - a)) . (x - a) in rationals.
inline int qside(const QPoint& a, const QPoint& b, const QPoint& c, const QPoint& x) {
    const Q u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
    const Q v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
    const Q n0 = u1 * v2 - u2 * v1, n1 = u2 * v0 - u0 * v2, n2 = u0 * v1 - u1 * v0;
    const Q d = n0 * (x[0] - a[0]) + n1 * (x[1] - a[1]) + n2 * (x[2] - a[2]);
    return CGAL::sign(d);
}
inline int qside(const BspTree& t, int32_t plane, const QPoint& x) {
    const bsp::Plane& P = t.planes[plane];
    return qside(qpoint(t.points[P.a]), qpoint(t.points[P.b]), qpoint(t.points[P.c]), x);
}

// Twice the signed area of a ring projected by dropping axis k (exact).
template <class P>
Q qarea2(const std::vector<P>& ring, int k) {
    const int i0 = (k + 1) % 3, i1 = (k + 2) % 3;
    Q a = 0;
    for (size_t i = 0; i < ring.size(); ++i) {
        const P& p = ring[i];
        const P& q = ring[(i + 1) % ring.size()];
        a += p[i0] * q[i1] - q[i0] * p[i1];
    }
    return a;
}

// Distance along the ray from the eye through raster point (x, y) to the plane of `ring`
// (double; the test's approximate depth oracle), or infinity when parallel.
inline double ray_depth(const Camera& cam, const Vec2& r, const Ring3& ring) {
    const Mat4 inv = glm::inverse(cam.viewproj);
    const double nx = 2 * r.x / cam.width - 1, ny = 1 - 2 * r.y / cam.height;
    Vec4 a = inv * Vec4(nx, ny, -1, 1), b = inv * Vec4(nx, ny, 1, 1);
    const Vec3 p0 = Vec3(a) / a.w, p1 = Vec3(b) / b.w;
    const Vec3 d = glm::normalize(p1 - p0);
    const Vec3 n = newell_normal(ring);
    const double den = glm::dot(n, d);
    if (den == 0) return std::numeric_limits<double>::infinity();
    return glm::dot(n, ring[0] - p0) / den;
}

// parent[n], and +1 / -1 when n is its parent's front / back child.
inline void parents(const BspTree& t, std::vector<int>& parent, std::vector<int>& dir) {
    parent.assign(t.nodes.size(), -1);
    dir.assign(t.nodes.size(), 0);
    for (size_t n = 0; n < t.nodes.size(); ++n) {
        if (t.nodes[n].front >= 0) parent[t.nodes[n].front] = int(n), dir[t.nodes[n].front] = 1;
        if (t.nodes[n].back >= 0) parent[t.nodes[n].back] = int(n), dir[t.nodes[n].back] = -1;
    }
}

inline BspTree bsp_of(const Scene& sc, const std::string& heuristic = "minsplit:5", uint64_t seed = 1) {
    BspOptions o = *BspOptions::parse(heuristic);
    o.seed = seed;
    auto t = build_bsp(sc, o);
    if (!t) throw std::runtime_error(t.error().what());
    return std::move(*t);
}

inline Facet polygon(int id, std::vector<Ring3> rings) {
    Facet f;
    f.id = id;
    f.rings = std::move(rings);
    return f;
}

}  // namespace avis::test
