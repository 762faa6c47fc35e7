// The half-plane cutter of the exact path, shared by the coverage accumulator (core/exact/
// coverage.cpp: free pieces of a pixel cut by a polygon's edge lines) and the shadow split
// (shadowvol/exact_split.cpp: regions cut by the projected shadow polygons' edge lines).
//
// A convex piece is a ring of vertices, each tagged with the line of the edge that leaves it.
// Every side decision is an exact orientation (orient: a static filter, exact::orient2d when it
// is uncertain); a vertex whose edge in or out lies on the cutting line (same tag, or a line with
// the same two endpoints) is on it by construction. A crossing is a function of its two lines
// only (meet), so the same vertex gets the same double wherever it is built, unless that point is
// not on the segment being cut (nearly collinear or parallel lines): then it is taken on the
// segment, so no piece takes a vertex outside the piece it was cut from.
#pragma once

#include "core/geometry.hpp"
#include "core/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace avis::halfplane {

// The sign of exact::orient2d(a, b, c): Shewchuk's static filter on the doubles, the exact
// predicate when the filter cannot decide.
inline int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
    const double l = (a.x - c.x) * (b.y - c.y);
    const double r = (a.y - c.y) * (b.x - c.x);
    const double det = l - r;
    const double sum = std::fabs(l) + std::fabs(r);
    const double bound = 3.3306690738754716e-16 * sum;
    if (sum > 1e-280) {
        if (det > bound) return 1;
        if (-det > bound) return -1;
    }
    if (c == a || c == b || a == b) return 0;  // a shared vertex: exactly on the line
    return exact::orient2d(a, b, c);
}

// A vertex of a piece and the tag of the line of the edge from it to the next vertex.
struct Vtx {
    Vec2 p;
    int32_t tag;
};

// A line through two points, canonical: a < b lexicographically.
struct Line {
    Vec2 a, b;
};

inline bool less_pt(const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

inline Line canonical(const Vec2& p, const Vec2& q) { return less_pt(p, q) ? Line{p, q} : Line{q, p}; }

inline bool less_line(const Line& l, const Line& m) {
    if (l.a != m.a) return less_pt(l.a, m.a);
    return less_pt(l.b, m.b);
}

// Tags: >= 0 an index into the caller's lines; the pixel boundary x = k is -1 - 2k, y = k is -2 - 2k.
inline int32_t tag_x(int k) { return -1 - 2 * k; }
inline int32_t tag_y(int k) { return -2 - 2 * k; }

inline double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }

// The intersection of the line of tag `m` with line `l`: a function of the two lines only (so
// bit-identical wherever it is built), exact when it is a shared endpoint or on a pixel line in
// the coordinate of that line. `p`, `q` are the segment of `m` being cut: the fallback and the
// clamp; (la, lb) is line `l` as the caller directs it.
inline Vec2 meet(const std::vector<Line>& lines, int32_t m, int32_t l, const Vec2& p, const Vec2& q, const Vec2& la,
                 const Vec2& lb) {
    const Line& L = lines[l];
    Vec2 x;
    bool ok = true;
    if (m < 0) {
        const int32_t u = -1 - m;
        const double k = double(u >> 1);
        if ((u & 1) == 0) {  // x = k
            if (L.a.x == k) x = L.a;
            else if (L.b.x == k) x = L.b;
            else if (L.a.x == L.b.x) ok = false;
            else x = {k, L.a.y + (k - L.a.x) * ((L.b.y - L.a.y) / (L.b.x - L.a.x))};
        } else {  // y = k
            if (L.a.y == k) x = L.a;
            else if (L.b.y == k) x = L.b;
            else if (L.a.y == L.b.y) ok = false;
            else x = {L.a.x + (k - L.a.y) * ((L.b.x - L.a.x) / (L.b.y - L.a.y)), k};
        }
    } else {
        const Line& M = lines[m];
        if (M.a == L.a || M.a == L.b) x = M.a;
        else if (M.b == L.a || M.b == L.b) x = M.b;
        else {
            const Line& A = less_line(M, L) ? M : L;
            const Line& B = less_line(M, L) ? L : M;
            const Vec2 d1 = A.b - A.a, d2 = B.b - B.a;
            const double den = cross(d1, d2);
            if (den == 0) ok = false;
            else x = A.a + d1 * (cross(B.a - A.a, d2) / den);
        }
    }
    // The crossing lies on the segment being cut. When the two lines are parallel in doubles, or
    // nearly so (two nearly collinear lines that share an endpoint meet there, though the rounded
    // points p, q say they cross between p and q), the point of the lines is not on the segment:
    // then the crossing is taken on the segment itself, at the parameter where the line meets it
    // (clamped; the midpoint when p and q are both on the line in doubles). The segment is ordered
    // first so that two pieces sharing it build the same point.
    if (!ok || !(x.x >= std::min(p.x, q.x) && x.x <= std::max(p.x, q.x) && x.y >= std::min(p.y, q.y) &&
                 x.y <= std::max(p.y, q.y))) {
        const Vec2& s0 = less_pt(p, q) ? p : q;
        const Vec2& s1 = less_pt(p, q) ? q : p;
        const double d0 = cross(lb - la, s0 - la), d1 = cross(lb - la, s1 - la);
        double t = d0 / (d0 - d1);
        t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.5;
        x = s0 + (s1 - s0) * t;
        x.x = std::clamp(x.x, std::min(p.x, q.x), std::max(p.x, q.x));
        x.y = std::clamp(x.y, std::min(p.y, q.y), std::max(p.y, q.y));
    }
    return x;
}

// What split() did.
constexpr int kAllIn = 1, kAllOut = 2, kCut = 3;

// Splits the convex piece v[0..n) by the directed line (a, b) of tag l (an index into `lines`).
// Returns kAllIn or kAllOut when the line does not cut it (`in` and `out` untouched), else kCut
// with `in` holding the part with orient > 0 (plus the line) and `out` the rest; a part of fewer
// than three vertices is left empty. `s` is scratch.
inline int split(const std::vector<Line>& lines, const Vtx* v, size_t n, int32_t l, const Vec2& a, const Vec2& b,
                 std::vector<int>& s, std::vector<Vtx>& in, std::vector<Vtx>& out) {
    const Line& L = lines[l];
    // Vertex k is on the line by construction when the edge into or out of it lies on it.
    const auto same = [&](int32_t t) { return t == l || (t >= 0 && lines[t].a == L.a && lines[t].b == L.b); };
    s.resize(n);
    bool pos = false, neg = false;
    for (size_t k = 0; k < n; ++k) {
        s[k] = same(v[k].tag) || same(v[k == 0 ? n - 1 : k - 1].tag) ? 0 : orient(a, b, v[k].p);
        pos |= s[k] > 0;
        neg |= s[k] < 0;
    }
    if (!neg) return kAllIn;
    if (!pos) return kAllOut;
    in.clear();
    out.clear();
    for (size_t k = 0; k < n; ++k) {
        const size_t kn = k + 1 == n ? 0 : k + 1;
        const int sk = s[k], sn = s[kn];
        const Vtx& p = v[k];
        if ((sk > 0 && sn < 0) || (sk < 0 && sn > 0)) {
            const Vec2 x = meet(lines, p.tag, l, p.p, v[kn].p, a, b);
            if (sk > 0) {
                in.push_back(p);
                in.push_back({x, l});
                out.push_back({x, p.tag});
            } else {
                out.push_back(p);
                out.push_back({x, l});
                in.push_back({x, p.tag});
            }
        } else if (sk > 0) {
            in.push_back(p);
        } else if (sk < 0) {
            out.push_back(p);
        } else {  // on the line
            in.push_back({p.p, sn < 0 ? l : p.tag});
            out.push_back({p.p, sn > 0 ? l : p.tag});
        }
    }
    if (in.size() < 3) in.clear();
    if (out.size() < 3) out.clear();
    return kCut;
}

}  // namespace avis::halfplane
