// Filtered exact orientation on projective points (see predicates.hpp). The determinant of the
// 4x4 matrix of homogeneous rows, after subtracting a finite row from the other finite rows, is
// the 3x3 determinant of differences and directions: degree 3 in the input, exact in CGAL::Mpzf.
#include "shadowvol/predicates.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>

#include <utility>

namespace avis::shadow {
namespace {

using IA = CGAL::Interval_nt<false>;  // needs the rounding mode set upward (Protect_FPU_rounding)
using EX = CGAL::Mpzf;                // exact for +, -, *

template <class NT> struct V3 { NT x, y, z; };
template <class NT> V3<NT> rel(const HPoint& q, const HPoint& p) {
    if (q.w == 0) return {NT(q.v.x), NT(q.v.y), NT(q.v.z)};
    return {NT(q.v.x) - NT(p.v.x), NT(q.v.y) - NT(p.v.y), NT(q.v.z) - NT(p.v.z)};
}
template <class NT> NT det3(const V3<NT>& a, const V3<NT>& b, const V3<NT>& c) {
    return a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x);
}
int sgn(const IA& x) {
    if (x.inf() > 0) return 1;
    if (x.sup() < 0) return -1;
    if (x.inf() == 0 && x.sup() == 0) return 0;
    return 2;
}

int orient_finite_first(const HPoint& p, const HPoint& q, const HPoint& r, const HPoint& s) {
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const int g = sgn(det3(rel<IA>(q, p), rel<IA>(r, p), rel<IA>(s, p)));
        if (g != 2) return g;
    }
    return int(det3(rel<EX>(q, p), rel<EX>(r, p), rel<EX>(s, p)).sign());
}

}  // namespace

int orient(const HPoint& p, const HPoint& q, const HPoint& r, const HPoint& s) {
    // det3 of (q - p, r - p, s - p) is -det of the homogeneous rows; it needs p finite. Swapping two
    // arguments flips the sign.
    if (p.w != 0) return orient_finite_first(p, q, r, s);
    if (q.w != 0) return -orient_finite_first(q, p, r, s);
    if (r.w != 0) return -orient_finite_first(r, q, p, s);
    return -orient_finite_first(s, q, r, p);
}

Crossing cross_convex(const HPoint& p, const HPoint& q, const std::vector<Vec3>& v) {
    Crossing c;
    const size_t n = v.size();
    if (n < 3) return c;
    const HPoint a = HPoint::finite(v[0]), b = HPoint::finite(v[1]), d = HPoint::finite(v[2]);
    const int sp = orient(a, b, d, p), sq = orient(a, b, d, q);
    if (sp == sq && sp != 0) return c;  // both strictly on one side
    if (sp == 0 && sq == 0) {          // the segment lies in the plane: never a clean crossing
        c.tie = true;
        return c;
    }
    int sign = 0;
    bool zero = false;
    for (size_t i = 0; i < n; ++i) {
        const int s = orient(p, q, HPoint::finite(v[i]), HPoint::finite(v[(i + 1) % n]));
        if (s == 0) {
            zero = true;
            continue;
        }
        if (sign == 0) sign = s;
        else if (s != sign) return c;  // the line passes outside
    }
    // The line meets the closed polygon. An endpoint on the plane (the point where it meets it) or
    // the line through an edge or a vertex is a touch, not a crossing.
    if (zero || sp == 0 || sq == 0) c.tie = true;
    else c.inside = true;
    return c;
}

}  // namespace avis::shadow
