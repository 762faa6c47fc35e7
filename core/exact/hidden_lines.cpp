// Exact hidden-line removal (see hidden_lines.hpp).
#include "core/exact/hidden_lines.hpp"

#include "core/depth_tie.hpp"
#include "core/predicates.hpp"
#include "core/triangulate.hpp"

#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <unordered_set>

namespace avis {

const char* line_kind_name(LineKind k) {
    switch (k) {
        case LineKind::boundary: return "boundary";
        case LineKind::silhouette: return "silhouette";
        case LineKind::crease: return "crease";
        case LineKind::nonmanifold: return "nonmanifold";
        case LineKind::intersection: return "intersection";
    }
    return "?";
}

namespace {

using IA = CGAL::Interval_nt<true>;  // protected: sets the rounding mode for each operation
using EX = CGAL::Mpzf;               // exact for +, -, *

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The plane function o(X) = det(u, w, X - p0) with u = q1 - p0 and w = q2 - p0 (a plane through
// three points) or w = q2 (through p0 and q1, parallel to the direction q2). Affine in X.
struct PlaneFn {
    Vec3 p0, q1, q2;
    bool dir = false;
    Vec3 m{0}, perm{0};

    PlaneFn() = default;
    PlaneFn(const Vec3& a, const Vec3& b, const Vec3& c, bool direction) : p0(a), q1(b), q2(c), dir(direction) {
        const Vec3 u = b - a, v = direction ? c : c - a;
        const double x0 = u.y * v.z, y0 = u.z * v.y, x1 = u.z * v.x, y1 = u.x * v.z, x2 = u.x * v.y, y2 = u.y * v.x;
        m = {x0 - y0, x1 - y1, x2 - y2};
        perm = {std::fabs(x0) + std::fabs(y0), std::fabs(x1) + std::fabs(y1), std::fabs(x2) + std::fabs(y2)};
    }
    template <class NT> NT eval(const Vec3& x) const {
        const NT ux = NT(q1.x) - NT(p0.x), uy = NT(q1.y) - NT(p0.y), uz = NT(q1.z) - NT(p0.z);
        const NT wx = dir ? NT(q2.x) : NT(q2.x) - NT(p0.x), wy = dir ? NT(q2.y) : NT(q2.y) - NT(p0.y),
                 wz = dir ? NT(q2.z) : NT(q2.z) - NT(p0.z);
        const NT dx = NT(x.x) - NT(p0.x), dy = NT(x.y) - NT(p0.y), dz = NT(x.z) - NT(p0.z);
        return ux * (wy * dz - wz * dy) - uy * (wx * dz - wz * dx) + uz * (wx * dy - wy * dx);
    }
    // o(x) in doubles and a bound on its error (Shewchuk's static bound for orient3d, which also
    // covers w = q2 exact); false when under- or overflow may void the bound.
    bool value(const Vec3& x, double& v, double& err) const {
        const Vec3 w = x - p0;
        v = w.x * m.x + w.y * m.y + w.z * m.z;
        const double pm = std::fabs(w.x) * perm.x + std::fabs(w.y) * perm.y + std::fabs(w.z) * perm.z;
        err = 7.7715611723761060e-16 * pm;
        return pm > 1e-250 && pm < 1e250;
    }
    // The exact sign of o(x): Shewchuk's static bound for orient3d (it also covers w = q2 exact),
    // else exact arithmetic.
    int sign(const Vec3& x) const {
        const Vec3 w = x - p0;
        const double det = w.x * m.x + w.y * m.y + w.z * m.z;
        const double pm = std::fabs(w.x) * perm.x + std::fabs(w.y) * perm.y + std::fabs(w.z) * perm.z;
        const double bound = 7.7715611723761060e-16 * pm;
        if (pm > 1e-250 && pm < 1e250) {
            if (det > bound) return 1;
            if (-det > bound) return -1;
        }
        return eval<EX>(x).sign();
    }
};

int sign_of(const EX& x) { return x.sign(); }

// An occluder: a convex polygon (a triangle of a facet's triangulation, clipped by the near
// plane) with the eye strictly on one side of its plane.
struct Occluder {
    std::array<Vec3, 4> v;      // the polygon (after the near-plane cut: cut points, rounded)
    std::array<Vec3, 3> plane;  // the input triangle's vertices: its plane, exact
    uint8_t n = 3;
    uint8_t closed = 0;  // bit k: the surface continues across edge v[k] v[k+1] (not a silhouette)
    int8_t eye = 0;      // the eye's side of the plane (v0, v1, v2)
    int32_t facet = 0;
    double x0, y0, x1, y1;  // raster box, widened
};

// A parameter along the line being tested: 0, 1, or the root of plane function `fn` of occluder
// `occ` (fn 0: its plane, k + 1: the wedge of edge k), t in the interval `t`.
struct Param {
    int8_t c = 0;  // 0: t = 0, 1: t = 1, 2: a root
    uint8_t fn = 0;
    uint32_t occ = 0;
    IA t{0};
};

struct LineContext {
    const std::vector<Occluder>* occ;
    const Camera* cam;
    bool ortho;
    Vec3 eye, dir;
    Vec3 a, b;  // the line
    size_t exact = 0;

    PlaneFn fn(uint32_t o, int k) const {
        const Occluder& q = (*occ)[o];
        if (k == 0) return PlaneFn(q.plane[0], q.plane[1], q.plane[2], false);
        const Vec3& p = q.v[size_t(k - 1)];
        const Vec3& r = q.v[size_t(k) % q.n];
        return ortho ? PlaneFn(p, r, dir, true) : PlaneFn(eye, p, r, false);
    }
    // -1, 0, 1: x < y, x == y, x > y (exact).
    int compare(const Param& x, const Param& y) {
        if (x.c != 2 || y.c != 2) {
            if (x.c != 2 && y.c != 2) return x.c < y.c ? -1 : x.c > y.c ? 1 : 0;
            if (x.c != 2) return x.c == 0 ? -1 : 1;  // a root lies strictly inside (0, 1)
            return y.c == 0 ? 1 : -1;
        }
        if (x.occ == y.occ && x.fn == y.fn) return 0;
        if (x.t.sup() < y.t.inf()) return -1;
        if (x.t.inf() > y.t.sup()) return 1;
        ++exact;
        const PlaneFn fx = fn(x.occ, x.fn), fy = fn(y.occ, y.fn);
        const EX xa = fx.eval<EX>(a), xb = fx.eval<EX>(b), ya = fy.eval<EX>(a), yb = fy.eval<EX>(b);
        const EX dx = xa - xb, dy = ya - yb;  // nonzero: the signs at a and b differ
        const int s = sign_of(xa * dy - ya * dx) * sign_of(dx) * sign_of(dy);
        return s;
    }
    double value(const Param& p) const {
        if (p.c != 2) return p.c;
        return std::clamp(0.5 * (p.t.inf() + p.t.sup()), 0.0, 1.0);
    }
};

Param root(uint32_t o, int k, const PlaneFn& f, const Vec3& a, const Vec3& b) {
    Param p;
    p.c = 2;
    p.occ = o;
    p.fn = uint8_t(k);
    // f(a) and f(b) have opposite signs (exact), so t = |f(a)| / (|f(a)| + |f(b)|), increasing in
    // |f(a)| and decreasing in |f(b)|: their error bounds give an interval of t, widened by a few
    // ulps for the rounding of the quotient (relative error below 4 * 2^-53).
    double va, ea, vb, eb;
    if (f.value(a, va, ea) && f.value(b, vb, eb)) {
        const double la = std::max(std::fabs(va) - ea, 0.0), ha = std::fabs(va) + ea;
        const double lb = std::max(std::fabs(vb) - eb, 0.0), hb = std::fabs(vb) + eb;
        const double lo = la > 0 ? la / (la + hb) * (1 - 1e-15) : 0.0;
        const double hi = lb > 0 ? std::min(1.0, ha / (ha + lb) * (1 + 1e-15)) : 1.0;
        p.t = IA(std::max(0.0, lo), hi);
        return p;
    }
    const IA fa = f.eval<IA>(a), fb = f.eval<IA>(b);
    IA t = fa / (fa - fb);
    const double lo = std::max(0.0, t.inf()), hi = std::min(1.0, t.sup());
    p.t = lo <= hi ? IA(lo, hi) : IA(0, 1);
    return p;
}

struct HalfEdge {
    uint32_t u, v;  // vertex ids, u < v
    uint32_t facet;
    uint32_t index;  // global half-edge index: facet's first + ring offset + k
    bool forward;    // the ring goes u -> v
};

}  // namespace

Vec2 line_point(const LineDrawing& d, const Camera& cam, const LinePiece& p, double t) {
    const FeatureLine& l = d.lines[p.line];
    const Vec3 x = t == 0 ? l.a : t == 1 ? l.b : l.a + t * (l.b - l.a);
    const Vec3 r = cam.raster(cam.clip(x));
    return {r.x, r.y};
}

LineDrawing draw_lines(const Scene& scene, const Camera& cam, const LineOptions& opt, Stats* stats) {
    using clock = std::chrono::steady_clock;
    LineDrawing out;
    out.width = cam.width;
    out.height = cam.height;
    const bool ortho = cam.ortho();
    const Vec3 eye = cam.eye;
    const Vec3 dir = cam.to_eye(Vec3(0));
    const size_t F = scene.facets.size();
    tbb::task_arena arena(opt.threads > 0 ? opt.threads : tbb::task_arena::automatic);
    auto view_z = [&](const Vec3& p) { return (cam.view * Vec4(p, 1.0)).z; };
    // The point where segment p q (view z + near: zp, zq of opposite signs) crosses the near plane,
    // computed from the lexicographically smaller endpoint: one edge gives one point whichever
    // triangle or line it belongs to and whichever way it runs.
    auto near_cross = [](const Vec3& p, const Vec3& q, double zp, double zq) {
        const bool sw = q.x != p.x ? q.x < p.x : q.y != p.y ? q.y < p.y : q.z < p.z;
        if (sw) return q + (p - q) * (zq / (zq - zp));
        return p + (q - p) * (zp / (zp - zq));
    };

    // 1. Vertex ids by position (bit-equal points share one), half-edges, facet planes.
    auto t0 = clock::now();
    std::vector<uint32_t> facet_first(F + 1, 0);  // half-edges (and ring vertices) per facet
    for (size_t f = 0; f < F; ++f) facet_first[f + 1] = facet_first[f] + uint32_t(scene.facets[f].vertex_count());
    const size_t NV = facet_first[F];
    std::vector<uint32_t> vid(NV);
    {
        std::vector<std::pair<Vec3, uint32_t>> pts(NV);
        for (size_t f = 0; f < F; ++f) {
            uint32_t k = facet_first[f];
            for (const Ring3& r : scene.facets[f].rings)
                for (const Vec3& p : r) pts[k] = {p, k}, ++k;
        }
        auto less3 = [](const Vec3& p, const Vec3& q) {
            return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
        };
        std::sort(pts.begin(), pts.end(), [&](const auto& x, const auto& y) { return less3(x.first, y.first); });
        uint32_t id = 0;
        for (size_t i = 0; i < NV; ++i) {
            if (i > 0 && pts[i].first != pts[i - 1].first) ++id;
            vid[pts[i].second] = id;
        }
    }
    // The eye's side of each facet's plane, exact: the orientation of a convex corner of its outer
    // ring (the lexicographically smallest vertex, an extreme point, and its nearest distinct
    // neighbours, in ring order) against the eye, or in a parallel view against the view
    // direction: det(b - a, c - a, to_eye). 0 when the corner is degenerate (seen as edge-on).
    // The Newell normal only measures crease angles.
    std::vector<int8_t> facet_eye(F, 0);
    std::vector<Vec3> facet_normal(F, Vec3(0));
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, F), [&](const tbb::blocked_range<size_t>& rg) {
            for (size_t f = rg.begin(); f < rg.end(); ++f) {
                const Facet& fc = scene.facets[f];
                if (fc.rings.empty()) continue;
                const Ring3& r = fc.rings[0];
                facet_normal[f] = newell_normal(r);
                const size_t n = r.size();
                if (n < 3) continue;
                auto lexless = [](const Vec3& p, const Vec3& q) {
                    return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
                };
                size_t m = 0;
                for (size_t k = 1; k < n; ++k)
                    if (lexless(r[k], r[m])) m = k;
                size_t ia = (m + n - 1) % n, ic = (m + 1) % n;
                for (size_t s = 0; s < n && r[ia] == r[m]; ++s) ia = (ia + n - 1) % n;
                for (size_t s = 0; s < n && r[ic] == r[m]; ++s) ic = (ic + 1) % n;
                const Vec3 &a = r[ia], &b = r[m], &c = r[ic];
                if (a == b || c == b || a == c) continue;
                // Both signs are that of ((c - b) x (a - b)) . (eye - b), the ring's winding at b.
                facet_eye[f] = int8_t(ortho ? PlaneFn(b, c, dir, true).sign(a) * -1 : exact::orient3d(b, c, a, eye));
            }
        });
    });
    // Half-edges grouped by undirected edge.
    std::vector<HalfEdge> he;
    he.reserve(NV);
    for (size_t f = 0; f < F; ++f) {
        uint32_t base = facet_first[f];
        for (const Ring3& r : scene.facets[f].rings) {
            const size_t n = r.size();
            for (size_t k = 0; k < n; ++k) {
                const uint32_t a = vid[base + k], b = vid[base + (k + 1) % n];
                if (a == b) continue;
                he.push_back({std::min(a, b), std::max(a, b), uint32_t(f), uint32_t(base + k), a < b});
            }
            base += uint32_t(n);
        }
    }
    std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
        return x.u != y.u ? x.u < y.u : x.v != y.v ? x.v < y.v : x.index < y.index;
    });
    std::vector<uint8_t> he_closed(NV, 0);  // per ring half-edge: the surface continues across it
    std::vector<Vec3> vpos(NV);
    for (size_t f = 0; f < F; ++f) {
        uint32_t k = facet_first[f];
        for (const Ring3& r : scene.facets[f].rings)
            for (const Vec3& p : r) vpos[k++] = p;
    }
    const double cos_crease = std::cos(opt.crease_angle * M_PI / 180.0);
    for (size_t i = 0; i < he.size();) {
        size_t j = i;
        while (j < he.size() && he[j].u == he[i].u && he[j].v == he[i].v) ++j;
        const size_t c = j - i;
        LineKind kind = LineKind::boundary;
        bool draw = true;
        if (c == 2) {
            const HalfEdge &x = he[i], &y = he[i + 1];
            const bool consistent = x.forward != y.forward;
            const int sx = facet_eye[x.facet], sy = consistent ? facet_eye[y.facet] : -facet_eye[y.facet];
            if (x.facet == y.facet && !consistent) {
                kind = LineKind::nonmanifold;
            } else if (sx != sy || sx == 0) {
                kind = LineKind::silhouette;
            } else {
                const Vec3 nx = facet_normal[x.facet], ny = consistent ? facet_normal[y.facet] : -facet_normal[y.facet];
                const double lx = glm::length(nx), ly = glm::length(ny);
                const bool crease = lx > 0 && ly > 0 && glm::dot(nx, ny) < cos_crease * lx * ly;
                kind = LineKind::crease;
                draw = crease;
                he_closed[x.index] = he_closed[y.index] = 1;
            }
        } else if (c > 2) {
            kind = LineKind::nonmanifold;
        }
        if (draw) {
            FeatureLine l;
            // The endpoints: the first half-edge's vertices, in increasing id order.
            const HalfEdge& x = he[i];
            const uint32_t fb = facet_first[x.facet];
            // Find the ring and k of half-edge x.index to read its two points.
            const Facet& fc = scene.facets[x.facet];
            uint32_t base = fb;
            for (const Ring3& r : fc.rings) {
                if (x.index < base + r.size()) {
                    const size_t k = x.index - base;
                    const Vec3 p = r[k], q = r[(k + 1) % r.size()];
                    l.a = x.forward ? p : q;
                    l.b = x.forward ? q : p;
                    break;
                }
                base += uint32_t(r.size());
            }
            l.owner_first = uint32_t(out.owners.size());
            for (size_t k = i; k < j; ++k)
                if (std::find(out.owners.begin() + l.owner_first, out.owners.end(), int32_t(he[k].facet)) ==
                    out.owners.end())
                    out.owners.push_back(int32_t(he[k].facet));
            l.owner_count = uint32_t(out.owners.size() - l.owner_first);
            l.kind = kind;
            out.lines.push_back(l);
        }
        i = j;
    }
    const double time_edges = seconds_since(t0);

    // 2. Occluders: the facets' triangles (triangulated when not triangles), clipped by the near
    // plane, the eye strictly on one side.
    t0 = clock::now();
    struct Tri {
        std::array<Vec3, 3> v;
        std::array<uint8_t, 3> closed;
        int32_t facet;
    };
    std::vector<std::vector<Tri>> tri_blocks((F + 1023) / 1024);
    arena.execute([&] {
        tbb::parallel_for(size_t(0), tri_blocks.size(), [&](size_t blk) {
            std::vector<Tri>& ts = tri_blocks[blk];
            for (size_t f = blk * 1024; f < std::min(F, (blk + 1) * 1024); ++f) {
                const Facet& fc = scene.facets[f];
                if (fc.rings.empty()) continue;
                std::vector<uint32_t> ring_first;
                uint32_t base = facet_first[f];
                for (const Ring3& r : fc.rings) ring_first.push_back(base), base += uint32_t(r.size());
                auto closed_of = [&](const VertexRef& p, const VertexRef& q) -> uint8_t {
                    if (p.ring == q.ring) {
                        const int n = int(fc.rings[size_t(p.ring)].size());
                        if (q.index == (p.index + 1) % n) return he_closed[ring_first[size_t(p.ring)] + uint32_t(p.index)];
                        if (p.index == (q.index + 1) % n) return he_closed[ring_first[size_t(p.ring)] + uint32_t(q.index)];
                    }
                    return 1;  // a diagonal of the facet's triangulation
                };
                auto add = [&](const VertexRef& a, const VertexRef& b, const VertexRef& c) {
                    Tri t;
                    const VertexRef r[3] = {a, b, c};
                    for (int k = 0; k < 3; ++k) {
                        t.v[size_t(k)] = fc.rings[size_t(r[k].ring)][size_t(r[k].index)];
                        t.closed[size_t(k)] = closed_of(r[k], r[(k + 1) % 3]);
                    }
                    t.facet = int32_t(f);
                    ts.push_back(t);
                };
                if (fc.rings.size() == 1 && fc.rings[0].size() == 3) add({0, 0}, {0, 1}, {0, 2});
                else
                    for (const auto& t : triangulate_face(fc.rings)) add(t[0], t[1], t[2]);
            }
        });
    });
    std::vector<Tri> tris;
    for (auto& b : tri_blocks) tris.insert(tris.end(), b.begin(), b.end());
    tri_blocks.clear();

    std::vector<Occluder> occ;
    occ.reserve(tris.size());
    auto project = [&](const Vec3& p) {
        const Vec3 r = cam.raster(cam.clip(p));
        return Vec2(r.x, r.y);
    };
    auto margin = [](double v) { return 1e-6 * (1 + std::fabs(v)); };
    for (const Tri& t : tris) {
        if (exact::collinear(t.v[0], t.v[1], t.v[2])) continue;
        Occluder o;
        o.facet = t.facet;
        o.plane = t.v;
        // Clip by the near plane (perspective): Sutherland-Hodgman on view z, the closed bits of
        // the cut edges kept, the clip edge open.
        if (!ortho) {
            std::array<double, 3> z;
            int inside = 0;
            for (int k = 0; k < 3; ++k) z[size_t(k)] = view_z(t.v[size_t(k)]) + cam.near, inside += z[size_t(k)] < 0;
            if (inside == 0) continue;
            if (inside < 3) {
                std::array<Vec3, 4> v;
                uint8_t n = 0, closed = 0;
                for (int k = 0; k < 3; ++k) {
                    const Vec3 &p = t.v[size_t(k)], &q = t.v[size_t(k + 1) % 3];
                    const double zp = z[size_t(k)], zq = z[size_t(k + 1) % 3];
                    if (zp < 0) {
                        v[n] = p;
                        closed |= uint8_t(t.closed[size_t(k)] << n);
                        ++n;
                    }
                    if ((zp < 0) != (zq < 0)) {
                        v[n] = near_cross(p, q, zp, zq);
                        // The edge leaving a crossing point: along the cut edge when it goes inside.
                        closed |= uint8_t((zq < 0 ? t.closed[size_t(k)] : 0) << n);
                        ++n;
                    }
                }
                if (n < 3) continue;
                o.v = v;
                o.n = n;
                o.closed = closed;
            } else {
                o.v = {t.v[0], t.v[1], t.v[2], Vec3(0)};
                o.n = 3;
                o.closed = uint8_t(t.closed[0] | t.closed[1] << 1 | t.closed[2] << 2);
            }
        } else {
            o.v = {t.v[0], t.v[1], t.v[2], Vec3(0)};
            o.n = 3;
            o.closed = uint8_t(t.closed[0] | t.closed[1] << 1 | t.closed[2] << 2);
        }
        if (exact::collinear(o.v[0], o.v[1], o.v[2])) continue;  // a cut sliver, degenerate once rounded
        o.eye = int8_t(ortho ? -PlaneFn(o.plane[0], o.plane[1], dir, true).sign(o.plane[2])
                             : PlaneFn(o.plane[0], o.plane[1], o.plane[2], false).sign(eye));
        if (o.eye == 0) continue;  // seen edge-on: hides nothing
        o.x0 = o.y0 = std::numeric_limits<double>::infinity();
        o.x1 = o.y1 = -std::numeric_limits<double>::infinity();
        for (int k = 0; k < o.n; ++k) {
            const Vec2 r = project(o.v[size_t(k)]);
            o.x0 = std::min(o.x0, r.x), o.x1 = std::max(o.x1, r.x), o.y0 = std::min(o.y0, r.y), o.y1 = std::max(o.y1, r.y);
        }
        o.x0 -= margin(o.x0), o.y0 -= margin(o.y0), o.x1 += margin(o.x1), o.y1 += margin(o.y1);
        occ.push_back(o);
    }
    out.occluders = occ.size();
    const double time_occluders = seconds_since(t0);

    // 3. Intersection lines of piercing triangles (of different facets sharing no vertex): grids of
    // triangle boxes at a few levels (cells 4x larger from one level to the next, the finest twice
    // the mean triangle size). A triangle enters the finest level where its box meets at most 27
    // cells, so the work and memory stay linear in the triangles whatever their sizes. A pair of
    // one level is tested once, in the cell of its boxes' common corner; a triangle meets the
    // triangles of every coarser level in the (at most 8) cells its box meets there, each pair
    // again tested in the cell of the common corner.
    t0 = clock::now();
    if (opt.intersections && tris.size() > 1) {
        Bounds all;
        double ext = 0;
        std::vector<Bounds> box(tris.size());
        for (size_t i = 0; i < tris.size(); ++i) {
            for (const Vec3& p : tris[i].v) box[i].add(p);
            all.add(box[i]);
            const Vec3 s = box[i].size();
            ext += std::max({s.x, s.y, s.z});
        }
        double cs = 2 * ext / double(tris.size());
        const Vec3 sz = all.size();
        const double big = std::max({sz.x, sz.y, sz.z});
        if (!(cs > 0)) cs = big > 0 ? big : 1;
        cs = std::max(cs, big / 1024);  // at most 1024 cells a side
        constexpr int64_t kBudget = 27;  // cells per triangle box
        int levels = 1;
        while (cs * std::pow(4.0, levels - 1) < big && levels < 8) ++levels;  // the last: 2 cells a side at most
        std::vector<double> lcs(static_cast<size_t>(levels));
        for (int l = 0; l < levels; ++l) lcs[size_t(l)] = cs * std::pow(4.0, l);
        using Cell = std::array<int32_t, 4>;  // level, x, y, z
        auto coord = [&](double v, double lo, int l) {  // clamped in double before the conversion
            const double c = std::floor((v - lo) / lcs[size_t(l)]);
            return c > 0 ? int32_t(std::min(c, 1e9)) : int32_t(0);
        };
        auto cell_of = [&](int l, const Vec3& p) {
            return Cell{l, coord(p.x, all.lo.x, l), coord(p.y, all.lo.y, l), coord(p.z, all.lo.z, l)};
        };
        std::vector<int8_t> level(tris.size(), 0);
        std::vector<std::pair<Cell, uint32_t>> entries;
        for (size_t i = 0; i < tris.size(); ++i) {
            int l = 0;
            Cell a, b;
            for (;; ++l) {
                a = cell_of(l, box[i].lo), b = cell_of(l, box[i].hi);
                const int64_t n = int64_t(b[1] - a[1] + 1) * int64_t(b[2] - a[2] + 1) * int64_t(b[3] - a[3] + 1);
                if (n <= kBudget || l + 1 == levels) break;
            }
            level[i] = int8_t(l);
            for (int32_t x = a[1]; x <= b[1]; ++x)
                for (int32_t y = a[2]; y <= b[2]; ++y)
                    for (int32_t z = a[3]; z <= b[3]; ++z) entries.push_back({Cell{l, x, y, z}, uint32_t(i)});
        }
        std::sort(entries.begin(), entries.end());
        out.intersection_cells = entries.size();
        std::vector<size_t> starts;
        for (size_t i = 0; i < entries.size(); ++i)
            if (i == 0 || entries[i].first != entries[i - 1].first) starts.push_back(i);
        starts.push_back(entries.size());
        std::vector<uint8_t> level_used(size_t(levels), 0);
        for (const auto& e : entries) level_used[size_t(e.first[0])] = 1;
        struct Seg {
            Vec3 a, b;
            int32_t f, g;
        };
        // The point where edge p q crosses the plane (canonical: from the smaller endpoint).
        auto cross_at = [](const Vec3& p, const Vec3& q, const PlaneFn& pl) {
            const bool sw = q.x != p.x ? q.x < p.x : q.y != p.y ? q.y < p.y : q.z < p.z;
            const Vec3& s = sw ? q : p;
            const Vec3& e = sw ? p : q;
            const double ds = pl.eval<double>(s), de = pl.eval<double>(e);
            return s + (e - s) * (ds / (ds - de));
        };
        auto segment = [&](const Tri& t, const PlaneFn& pl, const int* s, Vec3* pts) {
            int n = 0;
            for (int k = 0; k < 3 && n < 2; ++k) {
                const int k1 = (k + 1) % 3;
                if (s[k] == 0) pts[n++] = t.v[size_t(k)];
                if (n < 2 && s[k] * s[k1] < 0) pts[n++] = cross_at(t.v[size_t(k)], t.v[size_t(k1)], pl);
            }
            return n == 2;
        };
        // Whether ta's segment in tb's plane (ta's vertices strictly on both sides of it, signs sa)
        // meets tb's interior, exactly from input points: that is whether the two triangles'
        // segments on their planes' common line overlap with a positive length. In tb's plane, the
        // side of a point X of ta's segment with respect to the line of tb's edge w z is the sign
        // of orient3d(w, z, X, E) for a vertex E of ta off the plane; with E the vertex alone on
        // its side, X is either a vertex of ta in the plane or on an edge E v, where that sign is
        // orient3d(w, z, v, E). The segment misses the open triangle iff both its ends lie on the
        // closed outer side of one edge line (tb's interior meets the common line, which therefore
        // separates nothing).
        auto pierce_overlap = [](const Tri& ta, const int* sa, const Tri& tb) {
            int plus = 0, minus = 0;
            for (int k = 0; k < 3; ++k) plus += sa[k] > 0, minus += sa[k] < 0;
            const int lone = plus == 1 ? 1 : -1;
            int e = 0;
            while (sa[e] != lone) ++e;
            const Vec3& E = ta.v[size_t(e)];
            Vec3 r[2];
            int n = 0;
            for (int k = 0; k < 3; ++k)
                if (k != e && n < 2) r[n++] = ta.v[size_t(k)];  // a vertex in the plane, or the far end of E's edge
            for (int k = 0; k < 3; ++k) {
                const Vec3 &w = tb.v[size_t(k)], &z = tb.v[size_t(k + 1) % 3], &o = tb.v[size_t(k + 2) % 3];
                const int in = exact::orient3d(w, z, o, E);
                if (in * exact::orient3d(w, z, r[0], E) <= 0 && in * exact::orient3d(w, z, r[1], E) <= 0) return false;
            }
            return true;
        };
        // Triangles a < b: their intersection segment, if they pierce each other.
        auto test_pair = [&](uint32_t a, uint32_t b, std::vector<Seg>& out) {
            const Tri &ta = tris[a], &tb = tris[b];
            if (ta.facet == tb.facet) return;
            const Bounds &ba = box[a], &bb = box[b];
            if (ba.hi.x < bb.lo.x || bb.hi.x < ba.lo.x || ba.hi.y < bb.lo.y || bb.hi.y < ba.lo.y ||
                ba.hi.z < bb.lo.z || bb.hi.z < ba.lo.z)
                return;
            bool shared = false;
            for (const Vec3& p : ta.v)
                for (const Vec3& q : tb.v) shared |= p == q;
            if (shared) return;
            if (exact::collinear(ta.v[0], ta.v[1], ta.v[2]) || exact::collinear(tb.v[0], tb.v[1], tb.v[2]))
                return;
            const PlaneFn pa(ta.v[0], ta.v[1], ta.v[2], false), pb(tb.v[0], tb.v[1], tb.v[2], false);
            int sb[3], sa[3];
            int lo = 1, hi = -1;
            for (int k = 0; k < 3; ++k) sb[k] = pa.sign(tb.v[size_t(k)]), lo = std::min(lo, sb[k]), hi = std::max(hi, sb[k]);
            if (!(lo < 0 && hi > 0)) return;
            lo = 1, hi = -1;
            for (int k = 0; k < 3; ++k) sa[k] = pb.sign(ta.v[size_t(k)]), lo = std::min(lo, sa[k]), hi = std::max(hi, sa[k]);
            if (!(lo < 0 && hi > 0)) return;
            Vec3 s1[2], s2[2];
            if (!segment(ta, pb, sa, s1) || !segment(tb, pa, sb, s2)) return;
            if (!pierce_overlap(ta, sa, tb)) return;
            const Vec3 d = glm::cross(glm::cross(ta.v[1] - ta.v[0], ta.v[2] - ta.v[0]),
                                      glm::cross(tb.v[1] - tb.v[0], tb.v[2] - tb.v[0]));
            auto par = [&](const Vec3& p) { return glm::dot(p, d); };
            if (par(s1[0]) > par(s1[1])) std::swap(s1[0], s1[1]);
            if (par(s2[0]) > par(s2[1])) std::swap(s2[0], s2[1]);
            // The ends: the inner two of the four rounded points (a choice: the overlap is decided).
            const Vec3 p = par(s1[0]) >= par(s2[0]) ? s1[0] : s2[0];
            const Vec3 q = par(s1[1]) <= par(s2[1]) ? s1[1] : s2[1];
            if (p == q) return;  // rounded to one point: nothing to draw
            const int32_t f = std::min(ta.facet, tb.facet), g = std::max(ta.facet, tb.facet);
            out.push_back({p, q, f, g});
        };
        auto overlap = [&](uint32_t a, uint32_t b) {
            const Bounds &ba = box[a], &bb = box[b];
            return !(ba.hi.x < bb.lo.x || bb.hi.x < ba.lo.x || ba.hi.y < bb.lo.y || bb.hi.y < ba.lo.y ||
                     ba.hi.z < bb.lo.z || bb.hi.z < ba.lo.z);
        };
        tbb::enumerable_thread_specific<std::vector<Seg>> found;
        arena.execute([&] {
            // Pairs of one level.
            tbb::parallel_for(size_t(0), starts.size() - 1, [&](size_t c) {
                std::vector<Seg>& fs = found.local();
                const Cell cell = entries[starts[c]].first;
                for (size_t i = starts[c]; i < starts[c + 1]; ++i)
                    for (size_t j = i + 1; j < starts[c + 1]; ++j) {
                        const uint32_t a = entries[i].second, b = entries[j].second;
                        if (!overlap(a, b) || cell_of(cell[0], glm::max(box[a].lo, box[b].lo)) != cell) continue;
                        test_pair(a, b, fs);
                    }
            });
            // A triangle against the triangles of the coarser levels.
            if (levels > 1)
                tbb::parallel_for(size_t(0), tris.size(), [&](size_t i) {
                    std::vector<Seg>& fs = found.local();
                    const uint32_t a = uint32_t(i);
                    for (int l = level[i] + 1; l < levels; ++l) {
                        if (!level_used[size_t(l)]) continue;
                        const Cell lo = cell_of(l, box[i].lo), hi = cell_of(l, box[i].hi);
                        for (int32_t x = lo[1]; x <= hi[1]; ++x)
                            for (int32_t y = lo[2]; y <= hi[2]; ++y)
                                for (int32_t z = lo[3]; z <= hi[3]; ++z) {
                                    const Cell cell{l, x, y, z};
                                    auto it = std::lower_bound(entries.begin(), entries.end(), std::pair(cell, uint32_t(0)));
                                    for (; it != entries.end() && it->first == cell; ++it) {
                                        const uint32_t b = it->second;
                                        if (!overlap(a, b) || cell_of(l, glm::max(box[a].lo, box[b].lo)) != cell) continue;
                                        test_pair(std::min(a, b), std::max(a, b), fs);
                                    }
                                }
                    }
                });
        });
        std::vector<Seg> segs;
        for (auto& v : found) segs.insert(segs.end(), v.begin(), v.end());
        std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) {
            if (x.f != y.f) return x.f < y.f;
            if (x.g != y.g) return x.g < y.g;
            const auto k = [](const Vec3& p) { return std::array<double, 3>{p.x, p.y, p.z}; };
            return std::pair(k(x.a), k(x.b)) < std::pair(k(y.a), k(y.b));
        });
        for (const Seg& s : segs) {
            FeatureLine l;
            l.a = s.a;
            l.b = s.b;
            l.kind = LineKind::intersection;
            l.owner_first = uint32_t(out.owners.size());
            out.owners.push_back(s.f);
            out.owners.push_back(s.g);
            l.owner_count = 2;
            out.lines.push_back(l);
        }
    }
    const double time_intersections = seconds_since(t0);

    // Node ids of the line endpoints (equal points, equal ids), then the near-plane clip.
    {
        std::vector<std::pair<std::array<double, 3>, uint32_t>> ends;
        for (size_t i = 0; i < out.lines.size(); ++i) {
            const FeatureLine& l = out.lines[i];
            ends.push_back({{l.a.x, l.a.y, l.a.z}, uint32_t(2 * i)});
            ends.push_back({{l.b.x, l.b.y, l.b.z}, uint32_t(2 * i + 1)});
        }
        std::sort(ends.begin(), ends.end());
        int32_t id = -1;
        for (size_t i = 0; i < ends.size(); ++i) {
            if (i == 0 || ends[i].first != ends[i - 1].first) ++id;
            FeatureLine& l = out.lines[ends[i].second / 2];
            (ends[i].second & 1 ? l.node_b : l.node_a) = id;
        }
    }
    std::vector<uint8_t> line_live(out.lines.size(), 1);
    if (!ortho)
        for (size_t i = 0; i < out.lines.size(); ++i) {
            FeatureLine& l = out.lines[i];
            const double za = view_z(l.a) + cam.near, zb = view_z(l.b) + cam.near;
            if (za >= 0 && zb >= 0) line_live[i] = 0;
            else if (za >= 0) l.a = near_cross(l.a, l.b, za, zb), l.node_a = -1;
            else if (zb >= 0) l.b = near_cross(l.a, l.b, za, zb), l.node_b = -1;
            if (line_live[i] && l.a == l.b) line_live[i] = 0;
        }
    for (size_t i = 0; i < out.lines.size(); ++i)
        if (line_live[i]) ++out.count[size_t(out.lines[i].kind)];

    // 4. Visibility of every line against the occluders its raster box meets (a uniform grid of
    // occluder boxes over the image; boxes outside it land in its border cells).
    t0 = clock::now();
    const double W = std::max(1, cam.width), H = std::max(1, cam.height);
    const int gx = std::clamp(int(std::sqrt(double(occ.size()) * W / H / 4)), 1, 2048);
    const int gy = std::clamp(int(std::sqrt(double(occ.size()) * H / W / 4)), 1, 2048);
    // Clamped in double before the conversion to int (a raster coordinate may be huge or infinite;
    // NaN goes to cell 0).
    auto cell_index = [](double v, int n) {
        const double c = std::floor(v * n);
        return c > 0 ? int(std::min(c, double(n - 1))) : 0;
    };
    auto cx = [&](double x) { return cell_index(x / W, gx); };
    auto cy = [&](double y) { return cell_index(y / H, gy); };
    std::vector<size_t> cell_first(size_t(gx) * gy + 1, 0);  // 64-bit: an occluder may fill every cell
    std::vector<uint32_t> cell_occ;
    {
        for (const Occluder& o : occ)
            for (int y = cy(o.y0); y <= cy(o.y1); ++y)
                for (int x = cx(o.x0); x <= cx(o.x1); ++x) ++cell_first[size_t(y) * gx + x + 1];
        for (size_t c = 0; c < size_t(gx) * gy; ++c) cell_first[c + 1] += cell_first[c];
        cell_occ.resize(cell_first.back());
        std::vector<size_t> fill(cell_first.begin(), cell_first.end() - 1);
        for (size_t i = 0; i < occ.size(); ++i) {
            const Occluder& o = occ[i];
            for (int y = cy(o.y0); y <= cy(o.y1); ++y)
                for (int x = cx(o.x0); x <= cx(o.x1); ++x) cell_occ[fill[size_t(y) * gx + x]++] = uint32_t(i);
        }
    }
    std::vector<std::vector<LinePiece>> line_pieces(out.lines.size());
    std::atomic<size_t> pair_tests{0}, exact_compares{0};
    const std::vector<Facet>& facets = scene.facets;
    tbb::enumerable_thread_specific<std::vector<uint32_t>> stamps;
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, out.lines.size(), 64), [&](const tbb::blocked_range<size_t>& rg) {
            std::vector<uint32_t>& stamp = stamps.local();
            if (stamp.size() != occ.size()) stamp.assign(occ.size(), UINT32_MAX);
            std::vector<std::pair<Param, Param>> iv;
            size_t tests = 0, exact = 0;
            for (size_t li = rg.begin(); li < rg.end(); ++li) {
                if (!line_live[li]) continue;
                const FeatureLine& l = out.lines[li];
                const int32_t* own = out.owners.data() + l.owner_first;
                LineContext lc{&occ, &cam, ortho, eye, dir, l.a, l.b, 0};
                const Vec2 pa = project(l.a), pb = project(l.b);
                const double x0 = std::min(pa.x, pb.x), x1 = std::max(pa.x, pb.x);
                const double y0 = std::min(pa.y, pb.y), y1 = std::max(pa.y, pb.y);
                iv.clear();
                for (int y = cy(y0 - margin(y0)); y <= cy(y1 + margin(y1)); ++y)
                    for (int x = cx(x0 - margin(x0)); x <= cx(x1 + margin(x1)); ++x)
                        for (size_t k = cell_first[size_t(y) * gx + x]; k < cell_first[size_t(y) * gx + x + 1]; ++k) {
                            const uint32_t oi = cell_occ[k];
                            if (stamp[oi] == li) continue;
                            stamp[oi] = uint32_t(li);
                            const Occluder& o = occ[oi];
                            if (o.x1 < x0 || o.x0 > x1 || o.y1 < y0 || o.y0 > y1) continue;
                            bool owner = false;
                            for (uint32_t q = 0; q < l.owner_count; ++q) owner |= own[q] == o.facet;
                            if (owner) continue;
                            ++tests;
                            // The conditions, each r f(t) > 0 with r = -eye side; the plane's first.
                            Param lo, hi;
                            lo.c = 0, hi.c = 1;
                            bool empty = false;
                            const int r = -o.eye;
                            for (int k = 0; k <= o.n && !empty; ++k) {
                                const PlaneFn f = lc.fn(oi, k);
                                const int a = r * f.sign(l.a), b = r * f.sign(l.b);
                                if (a == 0 && b == 0) {
                                    bool closed;
                                    if (k == 0) {  // the line lies in the occluder's plane: the tie rule
                                        closed = true;
                                        for (uint32_t q = 0; q < l.owner_count && closed; ++q)
                                            closed = own[q] > o.facet && DepthTieRule::coplanar(facets[size_t(o.facet)], facets[size_t(own[q])]);
                                    } else {
                                        closed = (o.closed >> (k - 1)) & 1;
                                    }
                                    empty = !closed;
                                } else if (a >= 0 && b >= 0) {
                                } else if (a <= 0 && b <= 0) {
                                    empty = true;
                                } else {
                                    const Param p = root(oi, k, f, l.a, l.b);
                                    if (a > 0) {
                                        if (lc.compare(p, hi) < 0) hi = p;
                                    } else if (lc.compare(p, lo) > 0) {
                                        lo = p;
                                    }
                                    if (lc.compare(lo, hi) >= 0) empty = true;
                                }
                            }
                            if (!empty) {
                                iv.push_back({lo, hi});
                                if (lo.c == 0 && hi.c == 1) goto decided;  // hidden whole: no other occluder matters
                            }
                        }
            decided:
                std::sort(iv.begin(), iv.end(), [&](const auto& x, const auto& y) { return lc.compare(x.first, y.first) < 0; });
                std::vector<LinePiece>& ps = line_pieces[li];
                auto emit = [&](const Param& s, const Param& e, bool visible) {
                    if (!visible && !opt.hidden) return;
                    LinePiece p;
                    p.line = uint32_t(li);
                    p.t0 = lc.value(s), p.t1 = lc.value(e);
                    if (!ps.empty()) p.t0 = std::max(p.t0, ps.back().t1);
                    p.t1 = std::max(p.t1, p.t0);
                    p.visible = visible;
                    p.end0 = s.c == 0;
                    p.end1 = e.c == 1;
                    ps.push_back(p);
                };
                // Maximal runs of overlapping (or touching) hidden intervals, the gaps visible.
                Param cur;  // the end of what is decided
                cur.c = 0;
                for (size_t k = 0; k < iv.size();) {
                    const Param start = iv[k].first;
                    Param end = iv[k].second;
                    size_t m = k + 1;
                    while (m < iv.size() && lc.compare(iv[m].first, end) <= 0) {
                        if (lc.compare(iv[m].second, end) > 0) end = iv[m].second;
                        ++m;
                    }
                    if (lc.compare(start, cur) > 0) emit(cur, start, true);
                    emit(start, end, false);
                    cur = end;
                    k = m;
                }
                Param one;
                one.c = 1;
                if (lc.compare(cur, one) < 0) emit(cur, one, true);
                exact += lc.exact;
            }
            pair_tests += tests;
            exact_compares += exact;
        });
    });
    out.pair_tests = pair_tests;
    out.exact_compares = exact_compares;
    for (auto& v : line_pieces) out.pieces.insert(out.pieces.end(), v.begin(), v.end());
    line_pieces = {};
    const double time_visibility = seconds_since(t0);

    // 5. Strokes: pieces chained at shared endpoints (continuing along the straightest unused
    // piece), in greedy nearest-end order from the origin (the pen may reverse a stroke).
    t0 = clock::now();
    for (int layer = 0; layer < 2; ++layer) {
        const bool visible = layer == 0;
        if (!visible && !opt.hidden) break;
        std::vector<uint32_t> sel;
        for (uint32_t i = 0; i < out.pieces.size(); ++i)
            if (out.pieces[i].visible == visible && out.pieces[i].t1 > out.pieces[i].t0) sel.push_back(i);
        auto node0 = [&](const LinePiece& p) { return p.end0 ? out.lines[p.line].node_a : -1; };
        auto node1 = [&](const LinePiece& p) { return p.end1 ? out.lines[p.line].node_b : -1; };
        int32_t nodes = 0;
        for (const FeatureLine& l : out.lines) nodes = std::max({nodes, l.node_a + 1, l.node_b + 1});
        std::vector<uint32_t> nfirst(size_t(nodes) + 1, 0), nlist;
        for (uint32_t s : sel) {
            const LinePiece& p = out.pieces[s];
            if (node0(p) >= 0) ++nfirst[size_t(node0(p)) + 1];
            if (node1(p) >= 0) ++nfirst[size_t(node1(p)) + 1];
        }
        for (size_t n = 0; n < size_t(nodes); ++n) nfirst[n + 1] += nfirst[n];
        nlist.resize(nfirst.back());
        {
            std::vector<uint32_t> fill(nfirst.begin(), nfirst.end() - 1);
            for (uint32_t k = 0; k < sel.size(); ++k) {
                const LinePiece& p = out.pieces[sel[k]];
                if (node0(p) >= 0) nlist[fill[size_t(node0(p))]++] = 2 * k;
                if (node1(p) >= 0) nlist[fill[size_t(node1(p))]++] = 2 * k + 1;
            }
        }
        std::vector<uint8_t> used(sel.size(), 0);
        std::vector<Vec2> p0(sel.size()), p1(sel.size());
        for (size_t k = 0; k < sel.size(); ++k) {
            const LinePiece& p = out.pieces[sel[k]];
            p0[k] = line_point(out, cam, p, p.t0);
            p1[k] = line_point(out, cam, p, p.t1);
        }
        auto degree = [&](int32_t n) { return n < 0 ? 0u : nfirst[size_t(n) + 1] - nfirst[size_t(n)]; };
        std::vector<Stroke> strokes;
        auto walk = [&](uint32_t k, bool forward) {
            Stroke s;
            s.visible = visible;
            std::unordered_set<int> ids;
            auto add_ids = [&](uint32_t piece) {
                const FeatureLine& l = out.lines[out.pieces[piece].line];
                for (uint32_t q = 0; q < l.owner_count; ++q) {
                    const int id = scene.facets[size_t(out.owners[l.owner_first + q])].id;
                    if (ids.insert(id).second) s.ids.push_back(id);
                }
            };
            used[k] = 1;
            s.points.push_back(forward ? p0[k] : p1[k]);
            s.points.push_back(forward ? p1[k] : p0[k]);
            add_ids(sel[k]);
            int32_t node = forward ? node1(out.pieces[sel[k]]) : node0(out.pieces[sel[k]]);
            while (node >= 0) {
                const Vec2 cur = s.points.back(), prev = s.points[s.points.size() - 2];
                const Vec2 dprev = cur - prev;
                double best = -2;
                uint32_t bk = UINT32_MAX;
                bool bfw = true;
                for (uint32_t q = nfirst[size_t(node)]; q < nfirst[size_t(node) + 1]; ++q) {
                    const uint32_t e = nlist[q], kk = e / 2;
                    if (used[kk]) continue;
                    const bool fw = (e & 1) == 0;  // the piece starts at this node
                    const Vec2 d = (fw ? p1[kk] : p0[kk]) - cur;
                    const double ln = glm::length(d) * glm::length(dprev);
                    const double c = ln > 0 ? glm::dot(d, dprev) / ln : -1;
                    if (c > best) best = c, bk = kk, bfw = fw;
                }
                if (bk == UINT32_MAX) break;
                used[bk] = 1;
                s.points.push_back(bfw ? p1[bk] : p0[bk]);
                add_ids(sel[bk]);
                node = bfw ? node1(out.pieces[sel[bk]]) : node0(out.pieces[sel[bk]]);
            }
            for (size_t q = 1; q < s.points.size(); ++q) s.length += glm::length(s.points[q] - s.points[q - 1]);
            strokes.push_back(std::move(s));
        };
        // Start at free ends and at nodes of odd degree, then what is left (closed chains).
        for (uint32_t k = 0; k < sel.size(); ++k) {
            if (used[k]) continue;
            const LinePiece& p = out.pieces[sel[k]];
            const int32_t a = node0(p), b = node1(p);
            if (a < 0 || degree(a) % 2 == 1) walk(k, true);
            else if (b < 0 || degree(b) % 2 == 1) walk(k, false);
        }
        for (uint32_t k = 0; k < sel.size(); ++k)
            if (!used[k]) walk(k, true);

        // Pen order: greedy nearest stroke end from the current pen position, on a grid of ends.
        const size_t n = strokes.size();
        std::vector<Stroke> ordered;
        ordered.reserve(n);
        if (n > 0) {
            const int g = std::clamp(int(std::sqrt(double(n) / 2)), 1, 1024);
            double bx0 = 0, by0 = 0, bx1 = W, by1 = H;
            for (const Stroke& s : strokes)
                for (const Vec2& p : {s.points.front(), s.points.back()})
                    bx0 = std::min(bx0, p.x), by0 = std::min(by0, p.y), bx1 = std::max(bx1, p.x), by1 = std::max(by1, p.y);
            const double sx = (bx1 - bx0) / g, sy = (by1 - by0) / g;
            auto gcx = [&](double x) { return std::clamp(int((x - bx0) / sx), 0, g - 1); };
            auto gcy = [&](double y) { return std::clamp(int((y - by0) / sy), 0, g - 1); };
            std::vector<std::vector<uint32_t>> cells(size_t(g) * g);
            for (uint32_t k = 0; k < n; ++k) {
                const Vec2 a = strokes[k].points.front(), b = strokes[k].points.back();
                cells[size_t(gcy(a.y)) * g + gcx(a.x)].push_back(2 * k);
                cells[size_t(gcy(b.y)) * g + gcx(b.x)].push_back(2 * k + 1);
            }
            std::vector<uint8_t> done(n, 0);
            Vec2 pen(0, 0);
            const double cell = std::min(sx, sy);
            for (size_t step = 0; step < n; ++step) {
                const int px = gcx(pen.x), py = gcy(pen.y);
                double best = std::numeric_limits<double>::infinity();
                uint32_t be = UINT32_MAX;
                for (int rr = 0; rr < g; ++rr) {
                    if (be != UINT32_MAX && best <= (rr - 1) * cell) break;
                    for (int y = py - rr; y <= py + rr; ++y)
                        for (int x = px - rr; x <= px + rr; ++x) {
                            if (x < 0 || y < 0 || x >= g || y >= g) continue;
                            if (std::max(std::abs(x - px), std::abs(y - py)) != rr) continue;
                            auto& c = cells[size_t(y) * g + x];
                            for (size_t q = 0; q < c.size();) {
                                const uint32_t e = c[q];
                                if (done[e / 2]) {
                                    c[q] = c.back();
                                    c.pop_back();
                                    continue;
                                }
                                const Stroke& s = strokes[e / 2];
                                const double d = glm::length((e & 1 ? s.points.back() : s.points.front()) - pen);
                                if (d < best || (d == best && e < be)) best = d, be = e;
                                ++q;
                            }
                        }
                }
                Stroke s = std::move(strokes[be / 2]);
                done[be / 2] = 1;
                if (be & 1) std::reverse(s.points.begin(), s.points.end());
                if (visible) out.travel += best;
                pen = s.points.back();
                (visible ? out.visible_length : out.hidden_length) += s.length;
                ordered.push_back(std::move(s));
            }
        }
        for (Stroke& s : ordered) out.strokes.push_back(std::move(s));
    }
    const double time_strokes = seconds_since(t0);

    if (stats) {
        Stats& s = *stats;
        Stats lines = Stats::object();
        for (int k = 0; k < 5; ++k) lines[line_kind_name(LineKind(k))] = out.count[k];
        s["draw"] = {{"lines", lines},
                     {"occluders", out.occluders},
                     {"pair_tests", out.pair_tests},
                     {"intersection_cells", out.intersection_cells},
                     {"exact_compares", out.exact_compares},
                     {"pieces", out.pieces.size()},
                     {"strokes_visible", std::count_if(out.strokes.begin(), out.strokes.end(), [](const Stroke& k) { return k.visible; })},
                     {"strokes_hidden", std::count_if(out.strokes.begin(), out.strokes.end(), [](const Stroke& k) { return !k.visible; })},
                     {"visible_length_px", out.visible_length},
                     {"hidden_length_px", out.hidden_length},
                     {"travel_px", out.travel}};
        Stats& t = s["time"];
        if (!t.is_object()) t = Stats::object();
        t["draw_edges"] = time_edges;
        t["draw_occluders"] = time_occluders;
        t["draw_intersections"] = time_intersections;
        t["draw_visibility"] = time_visibility;
        t["draw_strokes"] = time_strokes;
    }
    return out;
}

}  // namespace avis
