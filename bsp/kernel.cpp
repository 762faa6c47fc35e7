// Filtered exact predicates of the plane-based BSP kernel (Bernstein & Fussell 2009, section 3:
// plane-based geometry; Nehring-Wirxel et al. 2021, section 4: bounded predicate degrees).
// Degrees in the input coordinates: an input point against a plane, 3; an edge vertex
// (line(a, b) meets plane P) against a plane, 6; a triple vertex (planes S, P, Q) against a
// plane, 9 (a 4x4 determinant of plane coefficients) times 6 (its 3x3 normal determinant).
#include "bsp/kernel.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>

#include <cmath>
#include <limits>

namespace avis::bsp {
namespace {

using IA = CGAL::Interval_nt<false>;  // needs the rounding mode set upward (Protect_FPU_rounding)
using EX = CGAL::Mpzf;                // exact for +, -, *

template <class NT> struct V3 { NT x, y, z; };
template <class NT> V3<NT> pt(const Vec3& p) { return {NT(p.x), NT(p.y), NT(p.z)}; }
template <class NT> V3<NT> sub(const V3<NT>& a, const V3<NT>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class NT> V3<NT> cross(const V3<NT>& a, const V3<NT>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class NT> NT dot(const V3<NT>& a, const V3<NT>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Plane coefficients: n . x + d = n . (x - a).
template <class NT> struct Coeffs { V3<NT> n; NT d; };

template <class NT> V3<NT> normal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const V3<NT> A = pt<NT>(a);
    return cross(sub(pt<NT>(b), A), sub(pt<NT>(c), A));
}
template <class NT> Coeffs<NT> coeffs(const Vec3& a, const Vec3& b, const Vec3& c) {
    V3<NT> n = normal<NT>(a, b, c);
    NT d = -dot(n, pt<NT>(a));
    return {n, d};
}
// n . (x - a): the signed volume of (a, b, c, x), times 1.
template <class NT> NT eval(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
    return dot(normal<NT>(a, b, c), sub(pt<NT>(x), pt<NT>(a)));
}

template <class NT> NT det3(const V3<NT>& r0, const V3<NT>& r1, const V3<NT>& r2) { return dot(r0, cross(r1, r2)); }

// The normal of plane P: (b - a) x (c - a), or for a plane through a and b parallel to a direction
// (P.c < 0: the vector pts[-1 - P.c]) (b - a) x d, of the same degree.
template <class NT> V3<NT> pnormal(const std::vector<Vec3>& pts, const Plane& P) {
    const V3<NT> A = pt<NT>(pts[P.a]);
    const V3<NT> u = sub(pt<NT>(pts[P.b]), A);
    return cross(u, P.c >= 0 ? sub(pt<NT>(pts[P.c]), A) : pt<NT>(pts[-1 - P.c]));
}
template <class NT> NT peval(const std::vector<Vec3>& pts, const Plane& P, const Vec3& x) {
    return dot(pnormal<NT>(pts, P), sub(pt<NT>(x), pt<NT>(pts[P.a])));
}
template <class NT> Coeffs<NT> pcoeffs(const std::vector<Vec3>& pts, const Plane& P) {
    V3<NT> n = pnormal<NT>(pts, P);
    NT d = -dot(n, pt<NT>(pts[P.a]));
    return {n, d};
}

// det of the 4x4 matrix with rows (n_i, d_i), by expansion along the last column.
template <class NT> NT det4(const Coeffs<NT>& r0, const Coeffs<NT>& r1, const Coeffs<NT>& r2, const Coeffs<NT>& r3) {
    return r1.d * det3(r0.n, r2.n, r3.n) - r0.d * det3(r1.n, r2.n, r3.n) - r2.d * det3(r0.n, r1.n, r3.n) +
           r3.d * det3(r0.n, r1.n, r2.n);
}

int sgn(const EX& x) { return int(x.sign()); }

// The sign of an interval, or 2 when it contains zero without being [0, 0].
int sgn(const IA& x) {
    if (x.inf() > 0) return 1;
    if (x.sup() < 0) return -1;
    if (x.inf() == 0 && x.sup() == 0) return 0;
    return 2;
}

double to_double(const EX& num, const EX& den) {
    CGAL::Gmpq q = CGAL::Gmpq(num) / CGAL::Gmpq(den);
    return CGAL::to_double(q);  // mpq_get_d: a function of the rational value only
}

constexpr double kEps = 0x1p-53;

}  // namespace

int det_sign(const Vec3& u0, const Vec3& u1, const Vec3& v0, const Vec3& v1, const Vec3& w0, const Vec3& w1) {
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const int s = sgn(det3(sub(pt<IA>(u1), pt<IA>(u0)), sub(pt<IA>(v1), pt<IA>(v0)), sub(pt<IA>(w1), pt<IA>(w0))));
        if (s != 2) return s;
    }
    return sgn(det3(sub(pt<EX>(u1), pt<EX>(u0)), sub(pt<EX>(v1), pt<EX>(v0)), sub(pt<EX>(w1), pt<EX>(w0))));
}

bool collinear_points(const Vec3& a, const Vec3& b, const Vec3& c) {
    {
        CGAL::Protect_FPU_rounding<true> guard;
        V3<IA> n = normal<IA>(a, b, c);
        if (sgn(n.x) == 1 || sgn(n.x) == -1 || sgn(n.y) == 1 || sgn(n.y) == -1 || sgn(n.z) == 1 || sgn(n.z) == -1)
            return false;
    }
    V3<EX> n = normal<EX>(a, b, c);
    return sgn(n.x) == 0 && sgn(n.y) == 0 && sgn(n.z) == 0;
}

namespace {
PlaneFilter filter_of(const V3<IA>& n);
}

PlaneFilter plane_filter(const Vec3& a, const Vec3& b, const Vec3& c) {
    V3<IA> n;
    {
        CGAL::Protect_FPU_rounding<true> guard;
        n = normal<IA>(a, b, c);
    }
    return filter_of(n);
}

bool proper_plane_filter(const Vec3& a, const Vec3& b, const Vec3& c, PlaneFilter& f) {
    V3<IA> n;
    {
        CGAL::Protect_FPU_rounding<true> guard;
        n = normal<IA>(a, b, c);
    }
    auto nonzero = [](const IA& x) { return sgn(x) == 1 || sgn(x) == -1; };
    if (!nonzero(n.x) && !nonzero(n.y) && !nonzero(n.z)) return false;
    f = filter_of(n);
    return true;
}

PlaneFilter plane_filter_direction(const Vec3& a, const Vec3& b, const Vec3& d) {
    V3<IA> n;
    {
        CGAL::Protect_FPU_rounding<true> guard;
        n = cross(sub(pt<IA>(b), pt<IA>(a)), pt<IA>(d));
    }
    return filter_of(n);
}

namespace {
PlaneFilter filter_of(const V3<IA>& n) {
    // Midpoints and widths in round-to-nearest; the width is inflated so it bounds the error.
    auto mid = [](const IA& x) { return 0.5 * x.inf() + 0.5 * x.sup(); };
    auto rad = [](const IA& x) { return (x.sup() - x.inf()) * (1 + 4 * kEps); };
    PlaneFilter f{{mid(n.x), mid(n.y), mid(n.z)}, {rad(n.x), rad(n.y), rad(n.z)}, Vec3(0), Vec3(0)};
    const double slack = 1 + 32 * kEps;
    for (int i = 0; i < 3; ++i) {
        f.w[i] = (f.r[i] + 6 * kEps * std::abs(f.n[i]) + 2 * kEps * f.r[i]) * slack;
        f.m[i] = (std::abs(f.n[i]) + f.r[i]) * slack;
    }
    return f;
}
}  // namespace

int Kernel::side(const Vec3& x, int32_t p) const {
    const Plane& P = planes_[p];
    const Vec3& a = pts_[P.a];
    if (x == a) return 0;
    const int s = filtered_side(filters_[p], a, x, Vec3(0));
    if (s != 2) return s;
    return sgn(peval<EX>(pts_, P, x));
}

int Kernel::side_edge(const Vertex& v, int32_t r) const {
    const Plane& P = planes_[v.c];
    const Plane& R = planes_[r];
    const Vec3 &a = pts_[v.a], &b = pts_[v.b];
    // x = (beta a - alpha b) / (beta - alpha) with alpha = P(a), beta = P(b); R is affine, so
    // R(x) = (beta R(a) - alpha R(b)) / (beta - alpha).
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const IA alpha = peval<IA>(pts_, P, a), beta = peval<IA>(pts_, P, b);
        const IA ra = peval<IA>(pts_, R, a), rb = peval<IA>(pts_, R, b);
        const int s1 = sgn(beta * ra - alpha * rb), s2 = sgn(beta - alpha);
        if (s1 != 2 && s2 != 2) return s1 * s2;
    }
    const EX alpha = peval<EX>(pts_, P, a), beta = peval<EX>(pts_, P, b);
    const EX ra = peval<EX>(pts_, R, a), rb = peval<EX>(pts_, R, b);
    return sgn(beta * ra - alpha * rb) * sgn(beta - alpha);
}

int Kernel::side_triple(const Vertex& v, int32_t r) const {
    // R(x) det[nS; nP; nQ] = det[S; P; Q; R] for x the point of S, P, Q.
    auto co = [&](auto tag, int32_t i) {
        using NT = decltype(tag);
        return pcoeffs<NT>(pts_, planes_[i]);
    };
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const auto S = co(IA(), v.a), P = co(IA(), v.b), Q = co(IA(), v.c), R = co(IA(), r);
        const int s1 = sgn(det4(S, P, Q, R)), s2 = sgn(det3(S.n, P.n, Q.n));
        if (s1 != 2 && s2 != 2) return s1 * s2;
    }
    const auto S = co(EX(), v.a), P = co(EX(), v.b), Q = co(EX(), v.c), R = co(EX(), r);
    return sgn(det4(S, P, Q, R)) * sgn(det3(S.n, P.n, Q.n));
}

namespace {
bool has(const Plane& P, int32_t x) { return P.a == x || P.b == x || P.c == x; }
}  // namespace

// True when two distinct defining points (or a point and a direction) are shared by P, Q and R:
// then, if P and Q meet in a line, R holds it.
bool Kernel::v_line_in(const Plane& P, const Plane& Q, const Plane& R) {
    const int32_t x[3] = {P.a, P.b, P.c};
    int n = 0;
    for (int i = 0; i < 3; ++i)
        if (has(Q, x[i]) && has(R, x[i])) ++n;
    return n >= 2;
}

int Kernel::side(uint32_t vi, int32_t p) const {
    const Vertex& v = verts_[vi];
    const Plane& P = planes_[p];
    switch (v.kind) {
        case Vertex::input:
            if (v.a == P.a || v.a == P.b || v.a == P.c) return 0;
            return side(pts_[v.a], p);
        case Vertex::edge:
            // On the plane it was cut by, or on a plane through its input segment (the planes of
            // the facets that share the segment): 0 without arithmetic.
            if (v.c == p) return 0;
            if ((v.a == P.a || v.a == P.b || v.a == P.c) && (v.b == P.a || v.b == P.b || v.b == P.c)) return 0;
            break;
        case Vertex::triple: {
            if (v.a == p || v.b == p || v.c == p) return 0;
            // Two of the vertex's planes through the same two defining points (or a point and a
            // direction) meet in their line; a plane through both holds the vertex too (the
            // shadow volumes' planes through the light and a shared mesh vertex).
            const Plane* V[3] = {&planes_[v.a], &planes_[v.b], &planes_[v.c]};
            for (int i = 0; i < 3; ++i)
                for (int j = i + 1; j < 3; ++j)
                    if (v_line_in(*V[i], *V[j], P)) return 0;
            break;
        }
    }
    const VertexFilter& vf = vfilters_[vi];
    const int s = filtered_side(filters_[p], pts_[P.a], vf.c, vf.r);
    if (s != 2) return s;
    return v.kind == Vertex::edge ? side_edge(v, p) : side_triple(v, p);
}

int Kernel::side_direction(const Vec3& d, int32_t p) const {
    const Plane& P = planes_[p];
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const int s = sgn(dot(pnormal<IA>(pts_, P), pt<IA>(d)));
        if (s != 2) return s;
    }
    return sgn(dot(pnormal<EX>(pts_, P), pt<EX>(d)));
}

int Kernel::orientation(int32_t p, int32_t q) const {
    const Plane &P = planes_[p], &Q = planes_[q];
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const int s = sgn(dot(pnormal<IA>(pts_, P), pnormal<IA>(pts_, Q)));
        if (s != 2) return s;
    }
    return sgn(dot(pnormal<EX>(pts_, P), pnormal<EX>(pts_, Q)));
}

// A constructed vertex as numerators over a common denominator, in number type NT: Mpzf (exact),
// or intervals (under the caller's Protect_FPU_rounding) for the filter box.
namespace {
template <class NT> struct Homogeneous {
    NT x, y, z, w;
};
// x * d: intervals multiply by the double itself, Mpzf by its exact conversion.
inline EX times(const EX& x, double d) { return x * EX(d); }
inline IA times(const IA& x, double d) { return x * d; }
template <class NT>
Homogeneous<NT> homogeneous(const std::vector<Vec3>& pts, const std::vector<Plane>& planes, const Vertex& v) {
    if (v.kind == Vertex::input) {
        const Vec3& p = pts[v.a];
        return {NT(p.x), NT(p.y), NT(p.z), NT(1.0)};
    }
    if (v.kind == Vertex::edge) {
        const Plane& P = planes[v.c];
        const Vec3 &a = pts[v.a], &b = pts[v.b];
        const NT alpha = peval<NT>(pts, P, a);
        const NT beta = peval<NT>(pts, P, b);
        return {times(beta, a.x) - times(alpha, b.x), times(beta, a.y) - times(alpha, b.y),
                times(beta, a.z) - times(alpha, b.z), beta - alpha};
    }
    auto co = [&](int32_t i) {
        return pcoeffs<NT>(pts, planes[i]);
    };
    const Coeffs<NT> S = co(v.a), P = co(v.b), Q = co(v.c);
    // Cramer on [nS; nP; nQ] x = -(dS, dP, dQ).
    const V3<NT> c0{S.n.x, P.n.x, Q.n.x}, c1{S.n.y, P.n.y, Q.n.y}, c2{S.n.z, P.n.z, Q.n.z};
    const V3<NT> rhs{-S.d, -P.d, -Q.d};
    const NT D = det3(c0, c1, c2);  // det of the transpose = det
    return {det3(rhs, c1, c2), det3(c0, rhs, c2), det3(c0, c1, rhs), D};
}
}  // namespace

std::array<CGAL::Gmpq, 3> Kernel::exact(uint32_t vi) const {
    const Homogeneous<EX> h = homogeneous<EX>(pts_, planes_, verts_[vi]);
    const CGAL::Gmpq w(h.w);
    return {CGAL::Gmpq(h.x) / w, CGAL::Gmpq(h.y) / w, CGAL::Gmpq(h.z) / w};
}

VertexFilter Kernel::box(const Vertex& v) const {
    if (v.kind == Vertex::input) return {pts_[v.a], Vec3(0)};
    IA x, y, z;
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const Homogeneous<IA> h = homogeneous<IA>(pts_, planes_, v);
        const IA &hx = h.x, &hy = h.y, &hz = h.z, &hw = h.w;
        if (sgn(hw) == 2 || sgn(hw) == 0) {
            const double inf = std::numeric_limits<double>::infinity();
            return {Vec3(0), Vec3(inf)};
        }
        x = hx / hw, y = hy / hw, z = hz / hw;
    }
    auto mid = [](const IA& i) { return 0.5 * i.inf() + 0.5 * i.sup(); };
    auto rad = [](const IA& i) { return (i.sup() - i.inf()) * (1 + 4 * kEps); };
    return {{mid(x), mid(y), mid(z)}, {rad(x), rad(y), rad(z)}};
}

Vec3 Kernel::rounded(uint32_t vi) const {
    const Vertex& v = verts_[vi];
    if (v.kind == Vertex::input) return pts_[v.a];
    const Homogeneous<EX> h = homogeneous<EX>(pts_, planes_, v);
    return {to_double(h.x, h.w), to_double(h.y, h.w), to_double(h.z, h.w)};
}

}  // namespace avis::bsp
