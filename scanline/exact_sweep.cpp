// Exact visibility from the scanline: trapezoids in strips (Watkins 1970 with the course's "facettes qui se coupent", made exact). For each pixel row
// [j, j+1]: the ring edges that cross it, and for every two facets whose depth order changes
// there, the projection of the line where their depth planes meet; events at the endpoints and
// the crossings of those segments inside the strip. Between two consecutive events no two
// segments cross, so the strip splits into trapezoids, each covered by a fixed set of facets
// (even-odd per facet) in a fixed depth order: the visible one is decided once, by exact depth at
// an interior point. The trapezoids are then cut at the pixel columns into convex regions.
//
// Exactness: depth planes are exact rationals through three projected vertices (as in the
// oracle), every depth comparison is filtered then exact, segment crossings are decided with exact
// orientation tests. Constructed points (crossing heights, piercing-line ends, column cuts) are
// rounded doubles, each a function of the segment and the height only, so neighbouring trapezoids
// share bit-identical vertices; what rounding moves is far below the 1e-9 px^2 area target.
#include "scanline/scanline.hpp"

#include "core/predicates.hpp"
#include "core/samples.hpp"

#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace avis {

namespace {

using Q = CGAL::Exact_rational;

// z = a x + b y + c over raster space, exact and rounded.
struct DepthPlane {
    Q a, b, c;
    double da = 0, db = 0, dc = 0;
    bool ok = false;
    Vec3 through[3];  // the projected vertices it passes through exactly
};

// The plane through three projected vertices chosen to be well conditioned (core's depth_triple),
// exact through them.
DepthPlane depth_plane(const ScreenFacet& f) {
    DepthPlane d;
    Vec3 p, q, r;
    if (!depth_triple(f, p, q, r)) return d;  // all collinear: covers nothing
    d.through[0] = p, d.through[1] = q, d.through[2] = r;
    const Q ux = Q(q.x) - Q(p.x), uy = Q(q.y) - Q(p.y), uz = Q(q.z) - Q(p.z);
    const Q vx = Q(r.x) - Q(p.x), vy = Q(r.y) - Q(p.y), vz = Q(r.z) - Q(p.z);
    const Q A = uy * vz - uz * vy, B = uz * vx - ux * vz, C = ux * vy - uy * vx;
    d.a = -A / C;
    d.b = -B / C;
    d.c = Q(p.z) - d.a * Q(p.x) - d.b * Q(p.y);
    d.da = CGAL::to_double(d.a);
    d.db = CGAL::to_double(d.b);
    d.dc = CGAL::to_double(d.c);
    d.ok = true;
    return d;
}

// True when raster point q is strictly inside facet f by the even-odd rule (exact orient2d on
// the doubles; a point on an edge is not strictly inside).
bool strictly_inside(const ScreenFacet& f, const Vec2& q) {
    bool inside = false;
    for (const ScreenRing& r : f.rings) {
        const size_t n = r.size();
        for (size_t i = 0; i < n; ++i) {
            const Vec2 a(r[i].p.x, r[i].p.y), b(r[(i + 1) % n].p.x, r[(i + 1) % n].p.y);
            const int o = exact::orient2d(a, b, q);
            if (o == 0 && std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= q.y &&
                q.y <= std::max(a.y, b.y))
                return false;
            if ((a.y > q.y) != (b.y > q.y) && (o > 0) == (b.y > a.y)) inside = !inside;
        }
    }
    return inside;
}

// Sign of z_f(x, y) - z_g(x, y), exactly (a double filter first).
int depth_sign(const DepthPlane& f, const DepthPlane& g, double x, double y) {
    const double zf = f.da * x + f.db * y + f.dc, zg = g.da * x + g.db * y + g.dc;
    const double m = std::fabs(f.da * x) + std::fabs(f.db * y) + std::fabs(f.dc) + std::fabs(g.da * x) +
                     std::fabs(g.db * y) + std::fabs(g.dc);
    const double v = zf - zg;
    if (std::isfinite(v) && m > 1e-280 && std::fabs(v) > 16 * 0x1p-53 * m) return v > 0 ? 1 : -1;
    const Q X(x), Y(y);
    const Q e = (f.a - g.a) * X + (f.b - g.b) * Y + (f.c - g.c);
    return CGAL::sign(e);
}

bool passes_through(const DepthPlane& d, const Vec3& v) { return v == d.through[0] || v == d.through[1] || v == d.through[2]; }

// Sign of z_f - z_g at projected vertex v: 0 without arithmetic when both planes pass through v
// (a vertex shared by two facets of a mesh, where the filter cannot decide).
int vertex_depth_sign(const DepthPlane& f, const DepthPlane& g, const Vec3& v) {
    if (passes_through(f, v) && passes_through(g, v)) return 0;
    return depth_sign(f, g, v.x, v.y);
}

// A segment across (part of) a strip, top (smaller y) first. Edges toggle their facet's parity;
// piercing segments only separate depth orders.
struct Seg {
    Vec2 a, b;
    int facet;  // -1 for a piercing segment
};

double x_at(const Seg& s, double y) {
    if (y <= s.a.y) return s.a.x;
    if (y >= s.b.y) return s.b.x;
    return s.a.x + (s.b.x - s.a.x) * ((y - s.a.y) / (s.b.y - s.a.y));
}

struct Raw {
    uint32_t pixel;
    int facet, id;
    uint32_t first, count;
    uint32_t layer_first, layer_count;
};

struct Builder {
    const std::vector<ScreenFacet>& facets;
    const std::vector<bool>& transparent;
    int W, H;
    std::vector<DepthPlane> planes;
    std::vector<Raw> raws;
    std::vector<Vec2> pts;
    std::vector<VisibleLayer> layers;
    size_t trapezoids = 0, piercing = 0, events = 0, pairs = 0, reused = 0, decisions = 0;

    // The convex part of trapezoid (left side L, right side R, heights ya < yb) in column i.
    void emit_column(const Seg& L, const Seg& R, double ya, double yb, int i, int j, int facet,
                     const std::vector<int>& lay) {
        // Counter-clockwise in (x, y) (y down on screen): top-left, top-right... is clockwise in math
        // orientation, so go left side downwards, bottom, right side upwards, top.
        Vec2 quad[4] = {{x_at(L, ya), ya}, {x_at(L, yb), yb}, {x_at(R, yb), yb}, {x_at(R, ya), ya}};
        Vec2 buf1[8], buf2[8];
        size_t n = 4;
        const Vec2* in = quad;
        auto clip = [&](const Vec2* src, size_t m, Vec2* dst, double c, bool keep_ge) {
            size_t k = 0;
            for (size_t e = 0; e < m; ++e) {
                const Vec2& p = src[e];
                const Vec2& q = src[(e + 1) % m];
                const bool pin = keep_ge ? p.x >= c : p.x <= c, qin = keep_ge ? q.x >= c : q.x <= c;
                if (pin) dst[k++] = p;
                if (pin != qin) {
                    // Canonical direction (top to bottom, then left to right) for a shared result.
                    const Vec2 &u = (p.y < q.y || (p.y == q.y && p.x < q.x)) ? p : q, &w = (&u == &p) ? q : p;
                    dst[k++] = {c, u.y + (w.y - u.y) * ((c - u.x) / (w.x - u.x))};
                }
            }
            return k;
        };
        n = clip(in, n, buf1, double(i), true);
        n = clip(buf1, n, buf2, double(i + 1), false);
        if (n < 3) return;
        double area = 0;
        for (size_t k = 0; k < n; ++k) {
            const Vec2 &p = buf2[k], &q = buf2[(k + 1) % n];
            area += (p.x - i) * (q.y - j) - (q.x - i) * (p.y - j);
        }
        if (!(area != 0)) return;
        Raw r;
        r.pixel = uint32_t(size_t(j) * W + i);
        r.facet = facet;
        r.id = facet >= 0 ? facets[facet].id : -1;
        r.first = uint32_t(pts.size());
        r.count = uint32_t(n);
        if (area > 0)
            for (size_t k = 0; k < n; ++k) pts.push_back(buf2[k]);
        else
            for (size_t k = n; k-- > 0;) pts.push_back(buf2[k]);
        r.layer_first = uint32_t(layers.size());
        r.layer_count = uint32_t(lay.size());
        for (int t : lay) layers.push_back({facets[t].facet, facets[t].id});
        raws.push_back(r);
    }

    // Is facet f nearer than g at (x, y)? Ties: the earlier facet.
    bool nearer(int f, int g, double x, double y) const {
        const int s = depth_sign(planes[f], planes[g], x, y);
        return s < 0 || (s == 0 && f < g);
    }

    // False when the line where the depth planes of f and g meet cannot cross the interior of
    // facet `f`: every vertex of f lies on one closed side of it (exact signs of z_f - z_g at the
    // vertices), so the hull of f, and f with it, does. Then z_f - z_g has one sign inside f, and
    // the depth order of f and g is the same wherever both cover a point. This is what skips
    // neighbours meeting along a mesh edge (z_f - z_g = 0 at the shared vertices).
    bool crosses_interior(int f, int g) const {
        bool pos = false, neg = false;
        for (const ScreenRing& r : facets[f].rings)
            for (const ScreenVertex& v : r) {
                const int sg = vertex_depth_sign(planes[f], planes[g], v.p);
                pos |= sg > 0;
                neg |= sg < 0;
                if (pos && neg) return true;
            }
        return false;
    }

    struct StripInput {
        double y0 = 0, y1 = 0;
        std::vector<Seg> segs;
        std::vector<double> xlo, xhi;  // per active facet: its x extent in the strip
        std::vector<int> active;
        // Heights inside the strip where the facets covering a gap, or their depth order, may
        // change with no segment ending there: horizontal ring edges and horizontal piercing lines.
        std::vector<double> level;
        std::vector<double> ys;  // the event heights, y0 and y1 included, sorted
    };

    // One pixel row [j, j+1], in stages: the facets' edges inside it (collect_edges), the
    // segments where the depth order of two facets changes (add_piercing_segments), the event
    // heights (add_crossing_events), then the sweep of the sub-strips between consecutive events
    // (StripSweep). A crowded row is swept in column blocks (sweep_blocks).
    void strip(int j, const std::vector<int>& cand) {
        StripInput in;
        in.y0 = j, in.y1 = j + 1;
        collect_edges(cand, in);
        if (in.segs.empty()) return;
        if (in.segs.size() > kBlockSegments) {
            std::vector<int> all(in.active.size());
            for (size_t k = 0; k < all.size(); ++k) all[k] = int(k);
            const int x0 = std::max(0, int(std::floor(*std::min_element(in.xlo.begin(), in.xlo.end()))));
            const int x1 = std::min(W, int(std::floor(*std::max_element(in.xhi.begin(), in.xhi.end()))) + 1);
            if (x1 - x0 >= 2) return sweep_blocks(j, in, all, x0, x1);
        }
        sweep_strip(j, in);
    }

    void sweep_strip(int j, StripInput& in) {
        in.ys = {in.y0, in.y1};
        add_piercing_segments(in);
        add_crossing_events(in);
        StripSweep(*this, in, j).sweep();
    }

    // Every event of a strip costs a pass over its live segments, and crossings of segments far
    // apart are events too: on a row crowded with edges (deep scenes, small facets) the strip is
    // cut into column blocks [x0, x1] by halving until a block holds few facets, and each block
    // is swept alone on its facets clipped to it (Sutherland-Hodgman against x >= x0 and x <= x1,
    // ring by ring: the even-odd region inside the block is kept, the wall edges included). A
    // clip point is a function of the edge and the wall only, so facets sharing an edge share it.
    static constexpr size_t kBlockSegments = 48;
    void sweep_blocks(int j, const StripInput& row, const std::vector<int>& facets_in, int x0, int x1) {
        std::vector<int> here;
        for (int k : facets_in)
            if (row.xlo[k] < x1 && row.xhi[k] > x0) here.push_back(k);
        if (here.empty()) return;
        if (x1 - x0 >= 2 && 3 * here.size() > kBlockSegments) {
            const int xm = x0 + (x1 - x0) / 2;
            sweep_blocks(j, row, here, x0, xm);
            sweep_blocks(j, row, here, xm, x1);
            return;
        }
        StripInput in;
        in.y0 = row.y0, in.y1 = row.y1;
        std::vector<std::vector<Vec2>> rings;
        for (int k : here) {
            const int f = row.active[k];
            rings.clear();
            for (const ScreenRing& r : facets[f].rings) {
                std::vector<Vec2> ring;
                for (const ScreenVertex& v : r) ring.push_back({v.p.x, v.p.y});
                ring = clip_x(clip_x(ring, double(x0), true), double(x1), false);
                if (ring.size() >= 3) rings.push_back(std::move(ring));
            }
            add_facet_edges(f, rings, in);
        }
        if (!in.segs.empty()) sweep_strip(j, in);
    }

    // Ring clipped to x >= c (keep_ge) or x <= c.
    static std::vector<Vec2> clip_x(const std::vector<Vec2>& ring, double c, bool keep_ge) {
        std::vector<Vec2> out;
        const size_t n = ring.size();
        for (size_t e = 0; e < n; ++e) {
            const Vec2 &p = ring[e], &q = ring[(e + 1) % n];
            const bool pin = keep_ge ? p.x >= c : p.x <= c, qin = keep_ge ? q.x >= c : q.x <= c;
            if (pin) out.push_back(p);
            if (pin != qin) {
                // Canonical direction (top to bottom, then left to right) for a shared result.
                const Vec2 &u = (p.y < q.y || (p.y == q.y && p.x < q.x)) ? p : q, &w = (&u == &p) ? q : p;
                out.push_back({c, u.y + (w.y - u.y) * ((c - u.x) / (w.x - u.x))});
            }
        }
        return out;
    }


    // The edges of the candidate facets that cross the strip, and each facet's x extent there.
    void collect_edges(const std::vector<int>& cand, StripInput& in) const {
        for (int f : cand) add_facet_edges(f, facets[f].rings, in);
    }

    static Vec2 xy(const ScreenVertex& v) { return {v.p.x, v.p.y}; }
    static Vec2 xy(const Vec2& v) { return v; }

    // The edges of facet f (its rings, or its rings clipped to a block) that cross the strip.
    template <class Rings> void add_facet_edges(int f, const Rings& rings, StripInput& in) const {
        if (!planes[f].ok) return;  // all vertices collinear in projection: covers nothing
        const double y0 = in.y0, y1 = in.y1;
        std::vector<Seg>& segs = in.segs;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        bool any = false;
        for (const auto& r : rings)
            for (size_t k = 0; k < r.size(); ++k) {
                Vec2 a = xy(r[k]), b = xy(r[(k + 1) % r.size()]);
                if (b.y < a.y) std::swap(a, b);
                if (a.y == b.y && a.y > y0 && a.y < y1 && a.x != b.x) in.level.push_back(a.y);
                if (!(a.y < b.y) || b.y <= y0 || a.y >= y1) continue;
                segs.push_back({a, b, f});
                any = true;
                lo = std::min({lo, x_at(segs.back(), std::max(a.y, y0)), x_at(segs.back(), std::min(b.y, y1))});
                hi = std::max({hi, x_at(segs.back(), std::max(a.y, y0)), x_at(segs.back(), std::min(b.y, y1))});
            }
        if (any) {
            in.xlo.push_back(lo), in.xhi.push_back(hi);
            in.active.push_back(f);
        }
    }

    // Piercing: where the depth order of two facets changes inside their common box. Only
    // pairs whose x extents in the strip overlap (a sweep over the facets sorted by their
    // left end), whose depth order is not constant over the common box (its four corners),
    // and whose depth-plane line crosses the interior of both facets (crosses_interior).
    void add_piercing_segments(StripInput& in) {
        const double y0 = in.y0, y1 = in.y1;
        const std::vector<double>&xlo = in.xlo, &xhi = in.xhi;
        std::vector<size_t> by_lo(in.active.size());
        for (size_t k = 0; k < by_lo.size(); ++k) by_lo[k] = k;
        std::sort(by_lo.begin(), by_lo.end(), [&](size_t u, size_t v) { return xlo[u] < xlo[v] || (xlo[u] == xlo[v] && u < v); });
        for (size_t pu = 0; pu < by_lo.size(); ++pu)
            for (size_t qu = pu + 1; qu < by_lo.size() && xlo[by_lo[qu]] < xhi[by_lo[pu]]; ++qu) {
                const size_t p = std::min(by_lo[pu], by_lo[qu]), q = std::max(by_lo[pu], by_lo[qu]);
                const int f = in.active[p], g = in.active[q];
                const double bx0 = std::max(xlo[p], xlo[q]), bx1 = std::min(xhi[p], xhi[q]);
                if (!(bx0 < bx1)) continue;
                ++pairs;
                // Neighbours first: their shared vertices decide without arithmetic, where the
                // box's corners on a shared edge would need exact rationals.
                if (!crosses_interior(f, g) || !crosses_interior(g, f)) continue;
                const int s0 = depth_sign(planes[f], planes[g], bx0, y0), s1 = depth_sign(planes[f], planes[g], bx1, y0);
                const int s2 = depth_sign(planes[f], planes[g], bx0, y1), s3 = depth_sign(planes[f], planes[g], bx1, y1);
                if (s0 == s1 && s1 == s2 && s2 == s3 && s0 != 0) continue;
                const Q A = planes[f].a - planes[g].a, B = planes[f].b - planes[g].b, C = planes[f].c - planes[g].c;
                if (CGAL::sign(A) == 0) {
                    if (CGAL::sign(B) == 0) continue;  // parallel or coplanar: a constant order
                    const double y = CGAL::to_double(-C / B);
                    if (y > y0 && y < y1) in.ys.push_back(y), in.level.push_back(y);  // a horizontal piercing line
                    continue;
                }
                // The line A x + B y + C = 0 inside the box [bx0, bx1] x [y0, y1], top end first.
                Q ya = Q(y0), yb = Q(y1);
                if (CGAL::sign(B) != 0) {
                    Q u = -(A * Q(bx0) + C) / B, v = -(A * Q(bx1) + C) / B;
                    if (v < u) std::swap(u, v);
                    if (u > ya) ya = u;
                    if (v < yb) yb = v;
                }
                if (!(ya < yb)) continue;
                const double ta = CGAL::to_double(ya), tb = CGAL::to_double(yb);
                if (!(ta < tb)) continue;
                const double xa = CGAL::to_double(-(B * Q(ta) + C) / A), xb = CGAL::to_double(-(B * Q(tb) + C) / A);
                in.segs.push_back({{xa, ta}, {xb, tb}, -1});
                ++piercing;
            }
    }

    // Events: the segments' endpoints and their proper crossings (exact orient2d) inside the strip.
    void add_crossing_events(StripInput& in) {
        const double y0 = in.y0, y1 = in.y1;
        const std::vector<Seg>& segs = in.segs;
        std::vector<double>& ys = in.ys;
        for (const Seg& s : segs) {
            if (s.a.y > y0 && s.a.y < y1) ys.push_back(s.a.y);
            if (s.b.y > y0 && s.b.y < y1) ys.push_back(s.b.y);
        }
        std::vector<size_t> order(segs.size());
        for (size_t k = 0; k < order.size(); ++k) order[k] = k;
        auto lo_x = [&](const Seg& s) { return std::min(x_at(s, y0), x_at(s, y1)); };
        auto hi_x = [&](const Seg& s) { return std::max(x_at(s, y0), x_at(s, y1)); };
        std::sort(order.begin(), order.end(), [&](size_t u, size_t v) { return lo_x(segs[u]) < lo_x(segs[v]); });
        for (size_t u = 0; u < order.size(); ++u) {
            const Seg& s = segs[order[u]];
            const double sh = hi_x(s);
            for (size_t v = u + 1; v < order.size() && lo_x(segs[order[v]]) <= sh; ++v) {
                const Seg& t = segs[order[v]];
                // A proper crossing is strictly inside both segments' y ranges (a above b in each).
                if (!(std::max(s.a.y, t.a.y) < std::min(s.b.y, t.b.y))) continue;
                const int o1 = exact::orient2d(s.a, s.b, t.a), o2 = exact::orient2d(s.a, s.b, t.b);
                const int o3 = exact::orient2d(t.a, t.b, s.a), o4 = exact::orient2d(t.a, t.b, s.b);
                if (o1 * o2 >= 0 || o3 * o4 >= 0) continue;  // no proper crossing (touching: at an endpoint)
                const Vec2 d = s.b - s.a, e = t.b - t.a;
                const double den = d.x * e.y - d.y * e.x;
                const double tt = ((t.a.x - s.a.x) * e.y - (t.a.y - s.a.y) * e.x) / den;
                const double y = s.a.y + tt * d.y;
                if (y > y0 && y < y1) ys.push_back(y);
            }
        }
        std::sort(ys.begin(), ys.end());
        ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
        std::sort(in.level.begin(), in.level.end());
        events += ys.size() - 2;
    }

    // The sweep of one strip's sub-strips. Trapezoids lie between consecutive events; one between
    // the same two segments with the same facets in view continues across an event instead of
    // being cut there.
    struct StripSweep {
        Builder& b;
        const StripInput& in;
        const std::vector<Seg>& segs;
        const int j;
        struct Open {
            size_t s, t;
            double ya;
            int best;
            std::vector<int> lay;
        };
        std::vector<Open> open, next;
        std::vector<int> open_left;  // the open trapezoid whose left side is segment k
        std::vector<size_t> by_top;
        size_t top = 0;
        std::vector<std::pair<double, size_t>> keyed, fresh, merged;
        std::vector<size_t> live, prev;
        // Per segment, the gap on its right in the last sub-strip: the facets covering it and
        // (decided) the one seen and the transparent ones in front.
        struct Gap {
            bool decided = false;
            int best = -1;
            std::vector<int> cover, lay;
        };
        std::vector<Gap> gaps;
        std::vector<int> toggled;
        const std::vector<int> no_cover{};
        // The run of merged neighbours in the current sub-strip.
        std::vector<int> run_lay;
        bool run = false;
        size_t run_s = 0, run_t = 0;
        int run_best = -1;
        double ya;

        StripSweep(Builder& builder, const StripInput& input, int row)
            : b(builder), in(input), segs(input.segs), j(row), open_left(segs.size(), -1), by_top(segs.size()),
              gaps(segs.size()), ya(input.y0) {
            for (size_t k = 0; k < by_top.size(); ++k) by_top[k] = k;
            std::sort(by_top.begin(), by_top.end(), [&](size_t u, size_t v) { return segs[u].a.y < segs[v].a.y; });
        }

        void sweep() {
            for (size_t e = 0; e + 1 < in.ys.size(); ++e) {
                ya = in.ys[e];
                const double yb = in.ys[e + 1], ym = 0.5 * (ya + yb);
                order_live(yb, ym);
                const auto [same_l, same_r] = unchanged_stretch(e);
                decide_gaps(same_l, same_r, ym);
                advance_open();
            }
            for (const Open& o : open) close(o, in.y1);
        }

        void close(const Open& o, double yb) {
            const Seg &s = segs[o.s], &t = segs[o.t];
            const double xmin = std::min(x_at(s, o.ya), x_at(s, yb)), xmax = std::max(x_at(t, o.ya), x_at(t, yb));
            const int i0 = std::max(0, int(std::floor(xmin))), i1 = std::min(b.W - 1, int(std::floor(xmax)));
            ++b.trapezoids;
            for (int i = i0; i <= i1; ++i) b.emit_column(s, t, o.ya, yb, i, j, o.best, o.lay);
        }

        // The run of merged neighbours becomes a trapezoid of this sub-strip: the continuation of
        // the open one between the same segments with the same facets in view, or a new one.
        void flush() {
            if (!run) return;
            run = false;
            const int o = open_left[run_s];
            if (o >= 0 && open[o].t == run_t && open[o].best == run_best && open[o].lay == run_lay) {
                next.push_back(std::move(open[o]));
                open[o].s = SIZE_MAX;  // taken
            } else {
                next.push_back({run_s, run_t, ya, run_best, run_lay});
            }
        }

        // The segments across [ya, yb] (every endpoint is an event: a segment that has begun
        // either ended at or before ya or lasts past yb), by x at mid-height; coincident
        // segments (an edge shared by two facets) by index, so that the order, and with it the
        // trapezoids, stay the same from one event to the next. The order is kept from one
        // sub-strip to the next: only the segments crossing at the event swap (insertion sort
        // of the survivors, the new ones sorted and merged in), as a full sort would give.
        void order_live(double yb, double ym) {
            fresh.clear();
            for (; top < by_top.size() && segs[by_top[top]].a.y <= ya; ++top)
                if (segs[by_top[top]].b.y >= yb) fresh.push_back({x_at(segs[by_top[top]], ym), by_top[top]});
            size_t w = 0;
            for (const auto& kv : keyed)
                if (segs[kv.second].b.y >= yb) keyed[w++] = {x_at(segs[kv.second], ym), kv.second};
            keyed.resize(w);
            for (size_t u = 1; u < keyed.size(); ++u) {
                const auto v = keyed[u];
                size_t q = u;
                for (; q > 0 && v < keyed[q - 1]; --q) keyed[q] = keyed[q - 1];
                keyed[q] = v;
            }
            if (!fresh.empty()) {
                std::sort(fresh.begin(), fresh.end());
                merged.resize(keyed.size() + fresh.size());
                std::merge(keyed.begin(), keyed.end(), fresh.begin(), fresh.end(), merged.begin());
                keyed.swap(merged);
            }
            prev.swap(live);
            live.clear();
            for (const auto& kv : keyed) live.push_back(kv.second);
        }

        // Gaps left to right. The event changes one stretch of the list (segments ending,
        // starting, or swapping there): outside it the gaps lie between the same two
        // segments with the same segments to their left as in the previous sub-strip (on the
        // right, up to pairs of one facet's segments ending or starting together, which leave
        // every parity as it was), so they keep their facets, and their depth order (no
        // piercing segment passes between the two; across a height of `level` every gap is
        // decided again). Returns the lengths of the unchanged prefix and suffix of the list.
        std::pair<size_t, size_t> unchanged_stretch(size_t e) {
            size_t same_l = 0, same_r = 0;
            if (e > 0 && !std::binary_search(in.level.begin(), in.level.end(), ya)) {
                const size_t m = std::min(prev.size(), live.size());
                while (same_l < m && prev[same_l] == live[same_l]) ++same_l;
                while (same_r < m - same_l && prev[prev.size() - 1 - same_r] == live[live.size() - 1 - same_r]) ++same_r;
                toggled.clear();
                for (size_t q = same_l; q + same_r < prev.size(); ++q)
                    if (segs[prev[q]].facet >= 0) toggled.push_back(segs[prev[q]].facet);
                for (size_t q = same_l; q + same_r < live.size(); ++q)
                    if (segs[live[q]].facet >= 0) toggled.push_back(segs[live[q]].facet);
                std::sort(toggled.begin(), toggled.end());
                for (size_t q = 0; q < toggled.size() && same_r > 0; q += 2)
                    if (q + 1 == toggled.size() || toggled[q] != toggled[q + 1]) same_r = 0;  // a parity changes on the right
            }
            return {same_l, same_r};
        }

        // Only the gaps of the changed stretch are decided again, each one's facets from the gap
        // on its left and the parity of the segment between; neighbours with the same facets in
        // view merge into one trapezoid.
        void decide_gaps(size_t same_l, size_t same_r, double ym) {
            // Gap k lies between live[k] and live[k + 1]: kept when both are in the same prefix or suffix.
            const size_t dirty_end = live.size() - same_r;  // gaps k >= dirty_end are kept
            const std::vector<int>* left_cover = &no_cover;
            for (size_t k = 0; k + 1 < live.size(); ++k) {
                const Seg& s = segs[live[k]];
                Gap& g = gaps[live[k]];
                if (k + 1 >= same_l && k < dirty_end) {
                    g.cover = *left_cover;
                    if (s.facet >= 0) {
                        const auto it = std::find(g.cover.begin(), g.cover.end(), s.facet);
                        if (it == g.cover.end()) g.cover.push_back(s.facet);
                        else g.cover.erase(it);
                    }
                    g.decided = false;
                }
                left_cover = &g.cover;
                if (g.cover.empty()) {
                    flush();
                    continue;
                }
                const Seg& t = segs[live[k + 1]];
                const double xl = x_at(s, ym), xr = x_at(t, ym);
                if (!(xl < xr)) {
                    if (run && run_t == live[k]) run_t = live[k + 1];  // a zero-width gap joins the run
                    continue;
                }
                if (!g.decided) decide(g, s, t, 0.5 * (xl + xr), ym);
                else ++b.reused;
                if (run && run_t == live[k] && run_best == g.best && run_lay == g.lay) {
                    run_t = live[k + 1];
                    continue;
                }
                flush();
                run = true, run_s = live[k], run_t = live[k + 1], run_best = g.best, run_lay = g.lay;
            }
            flush();
        }

        // The nearest opaque facet of gap g (between segments s and t) at (xm, ym), and the
        // transparent ones in front, front to back.
        void decide(Gap& g, const Seg& s, const Seg& t, double xm, double ym) {
            ++b.decisions;
            int best = -1;
            for (int f : g.cover)
                if (!b.transparent[f] && (best < 0 || b.nearer(f, best, xm, ym))) best = f;
            g.lay.clear();
            for (int f : g.cover)
                if (b.transparent[f] && (best < 0 || b.nearer(f, best, xm, ym))) g.lay.push_back(f);
            std::sort(g.lay.begin(), g.lay.end(), [&](int u, int v) { return b.nearer(u, v, xm, ym); });
            g.best = best;
            // Kept for the sub-strips below only when the point of decision is strictly
            // between the two segments and strictly inside every facet covering the gap
            // (exact tests): in a sliver it may lie outside. (bones.off at 64x48: the
            // decision at the one-ulp apex of a gap, where a mesh edge shared by facets 65
            // and 72 meets it, fell on the far side of that edge, and facet 65 was kept in
            // front for the sub-strips below: 3e-4 px^2 where facet 72 is.)
            // Nor when a side of the gap is a piercing segment: its ends are rounded from the exact
            // line where two depth planes meet, so a point near the gap's apex may lie on the
            // far side of that line although it is inside the gap, and the order it gives would
            // be kept where the gap widens below. (mask_cone.off at 200x150: the decision at the
            // apex where two piercing segments cross gave facet 1024 in front of 167 for the next
            // sub-strip: 1.3e-3 px^2.) Such a gap is decided again in every sub-strip, at its
            // middle.
            const Vec2 pm(xm, ym);
            g.decided = s.facet >= 0 && t.facet >= 0 &&
                        exact::orient2d(s.a, s.b, pm) * exact::orient2d(t.a, t.b, pm) < 0 &&
                        std::all_of(g.cover.begin(), g.cover.end(),
                                    [&](int f) { return strictly_inside(b.facets[f], pm); });
        }

        // Closes the open trapezoids not continued in this sub-strip; the new ones are open.
        void advance_open() {
            for (const Open& o : open)
                if (o.s != SIZE_MAX) close(o, ya);
            for (const Open& o : open)
                if (o.s != SIZE_MAX) open_left[o.s] = -1;
            for (const Open& o : next) open_left[o.s] = -1;
            open.swap(next);
            next.clear();
            for (size_t k = 0; k < open.size(); ++k) open_left[open[k].s] = int(k);
        }
    };
};

}  // namespace

VisibleMap scanline_visible_map(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent, int width,
                                int height, Stats* stats) {
    Builder b{facets, transparent, width, height, {}, {}, {}, {}, 0, 0, 0, 0, 0, 0};
    b.planes.reserve(facets.size());
    for (const ScreenFacet& f : facets) b.planes.push_back(depth_plane(f));
    // Facets by the rows they may touch.
    std::vector<std::vector<int>> rows(std::max(0, height));
    for (size_t f = 0; f < facets.size(); ++f) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const ScreenRing& r : facets[f].rings)
            for (const ScreenVertex& v : r) lo = std::min(lo, v.p.y), hi = std::max(hi, v.p.y);
        if (!(lo < hi)) continue;
        const int r0 = std::max(0, int(std::floor(lo))), r1 = std::min(height - 1, int(std::floor(hi)));
        for (int j = r0; j <= r1; ++j) rows[j].push_back(int(f));
    }
    for (int j = 0; j < height; ++j)
        if (!rows[j].empty()) b.strip(j, rows[j]);
    // Regions by pixel.
    VisibleMap m(width, height);
    for (const Raw& r : b.raws) ++m.pixel_first[r.pixel + 1];
    for (size_t p = 0; p < m.pixel_count(); ++p) m.pixel_first[p + 1] += m.pixel_first[p];
    m.regions.resize(b.raws.size());
    std::vector<uint32_t> next(m.pixel_first.begin(), m.pixel_first.end() - 1);
    for (const Raw& r : b.raws) {
        VisibleRegion v;
        v.facet = r.facet >= 0 ? facets[r.facet].facet : -1;
        v.id = r.id;
        v.first = r.first;
        v.count = r.count;
        v.layer_first = r.layer_first;
        v.layer_count = r.layer_count;
        m.regions[next[r.pixel]++] = v;
    }
    m.points = std::move(b.pts);
    m.layers = std::move(b.layers);
    if (stats) {
        (*stats)["scanline_exact"] = {{"trapezoids", b.trapezoids},     {"piercing_segments", b.piercing},
                                      {"events", b.events},             {"facet_pairs_tested", b.pairs},
                                      {"gaps_decided", b.decisions},    {"gaps_reused", b.reused},
                                      {"regions", m.regions.size()}};
    }
    return m;
}

VisibleMap scanline_exact_map(const RenderContext& ctx, Stats& stats) {
    ProjectedScene proj;
    {
        PhaseTimer t(stats, "project");
        proj = project_scene(ctx);
    }
    PhaseTimer t(stats, "visibility");
    std::vector<ScreenFacet> facets;
    std::vector<bool> transparent;
    for (const std::vector<int>* list : {&proj.opaque, &proj.transparent})
        for (int f : *list) {
            facets.push_back(std::move(proj.facets[f]));
            transparent.push_back(list == &proj.transparent);
        }
    stats["algorithm"] = "scanline";
    stats["facets_in_view"] = facets.size();
    const Camera& cam = ctx.camera();
    return scanline_visible_map(facets, transparent, cam.width, cam.height, &stats);
}

}  // namespace avis
