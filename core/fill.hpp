// Polygon fill of the classic course: an edge table keyed by first scanline and an active edge
// list holding, per edge, x, dx, the attributes and their increments and the count of lines
// left. Samples are pixel centres (i + 0.5, j + 0.5); rings are filled by the even-odd rule.
// The top-left rule: an edge covers the scanlines whose centre y satisfies ymin <= y < ymax, and
// a span covers the centres x with xl <= x < xr. Edges are evaluated from their canonical end
// (the one with the smaller (y, x)), so two facets sharing an edge compute bit-identical
// crossings and every pixel centre on the shared edge belongs to exactly one of them: a closed
// mesh is watertight. Depth (ndc z) is interpolated linearly in raster space, the attributes
// perspective-correctly (attr/w and 1/w linearly).
#pragma once

#include "core/project.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

namespace avis {

// An edge as every rasterizer that must agree with fill sets it up: x and ndc depth at the centre
// of its first scanline, their increments per line.
struct DepthEdge {
    double x, dx;  // crossing at the current scanline centre, increment per line
    double z, dz;  // ndc depth at the crossing
    int lines;     // scanlines left
    int first;     // first scanline
};

struct FillEdge : DepthEdge {
    double iw, diw;  // 1/w
    Attr a, da;      // attr/w
};

// The DepthEdge of the edge from a to b (canonical order: a has the smaller (y, x)) clamped to rows
// [y0, y1), with t and dt as for_each_edge gives them; false when it covers no scanline centre there.
[[gnu::always_inline]] inline bool depth_edge(const Vec3& a, const Vec3& b, int y0, int y1, DepthEdge& d, double& t,
                                              double& dt) {
    if (!(a.y < b.y)) return false;  // horizontal (or NaN): covers no scanline centre
    const int first = std::max(y0, (int)std::ceil(a.y - 0.5));
    const int end = std::min(y1, (int)std::ceil(b.y - 0.5));
    if (first >= end) return false;
    const double h = b.y - a.y;
    t = (first + 0.5 - a.y) / h, dt = 1.0 / h;
    d.first = first;
    d.lines = end - first;
    d.dx = (b.x - a.x) * dt;
    d.x = a.x + (b.x - a.x) * t;
    d.dz = (b.z - a.z) * dt;
    d.z = a.z + (b.z - a.z) * t;
    return true;
}

// The canonical order of an edge's ends: true when b comes first (smaller (y, x)).
[[gnu::always_inline]] inline bool canonical_swap(const Vec3& a, const Vec3& b) {
    return b.y < a.y || (b.y == a.y && b.x < a.x);
}

// Fill's edge set-up: calls edge(d, a, b, t, dt) for every edge of `f` that covers scanline
// centres of rows [y0, y1) (horizontal and NaN edges cover none), where a and b are its ends in
// canonical order (a has the smaller (y, x)), d its DepthEdge clamped to [y0, y1), t the
// parameter along a -> b of the centre of row d.first and dt that of one row. Callers that
// interpolate more (fill's 1/w and attributes) use a + (b - a) * t and (b - a) * dt likewise.
template <class EdgeFn>
[[gnu::always_inline]] inline void for_each_edge(const ScreenFacet& f, int y0, int y1, EdgeFn&& edge) {
    for (const ScreenRing& r : f.rings) {
        const size_t n = r.size();
        for (size_t i = 0; i < n; ++i) {
            const ScreenVertex* a = &r[i];
            const ScreenVertex* b = &r[(i + 1) % n];
            if (canonical_swap(a->p, b->p)) std::swap(a, b);
            DepthEdge d;
            double t, dt;
            if (depth_edge(a->p, b->p, y0, y1, d, t, dt)) edge(d, *a, *b, t, dt);
        }
    }
}

// Builds the edge table of a facet: edges bucketed by first scanline, clamped to [y0, y1).
void build_edges(const ScreenFacet& f, int y0, int y1, std::vector<FillEdge>& edges);

namespace detail {

// The scanline loop of fill over an edge table (FillEdge: with 1/w and attributes; DepthEdge:
// depth only, attr is then zero).
template <class Edge, class PixelFn>
void fill_edges(std::vector<Edge>& edges, std::vector<Edge*>& active, int width, int y1, PixelFn&& pixel) {
    constexpr bool interpolate = std::is_same_v<Edge, FillEdge>;
    if (edges.empty()) return;
    // The edge table: by first scanline, and by x within it, so that the edges entering at a
    // scanline arrive sorted and merge into the active list in linear time.
    std::sort(edges.begin(), edges.end(),
              [](const Edge& a, const Edge& b) { return a.first != b.first ? a.first < b.first : a.x < b.x; });
    active.clear();
    size_t next = 0;
    int j = edges.front().first;
    const auto by_x = [](const Edge* a, const Edge* b) { return a->x < b->x; };
    while (j < y1 && (next < edges.size() || !active.empty())) {
        if (active.empty() && next < edges.size() && edges[next].first > j) j = edges[next].first;
        // The active edges stay sorted from line to line but where two of them cross
        // (insertion sort: nearly sorted already); then the entering edges are merged in.
        for (size_t a = 1; a < active.size(); ++a)
            for (size_t b = a; b > 0 && active[b]->x < active[b - 1]->x; --b) std::swap(active[b], active[b - 1]);
        const size_t old = active.size();
        while (next < edges.size() && edges[next].first == j) active.push_back(&edges[next++]);
        if (old > 0 && active.size() > old) {
            // std::inplace_merge's stable merge (an equal x keeps the old edge first), without
            // its temporary buffer allocation.
            thread_local std::vector<Edge*> merged;
            merged.clear();
            size_t p = 0, q = old;
            while (p < old && q < active.size()) merged.push_back(by_x(active[q], active[p]) ? active[q++] : active[p++]);
            while (p < old) merged.push_back(active[p++]);
            while (q < active.size()) merged.push_back(active[q++]);
            std::copy(merged.begin(), merged.end(), active.begin());
        }
        for (size_t k = 0; k + 1 < active.size(); k += 2) {
            const Edge& L = *active[k];
            const Edge& R = *active[k + 1];
            int i0 = std::max(0, (int)std::ceil(L.x - 0.5));
            int i1 = std::min(width, (int)std::ceil(R.x - 0.5));
            if (i0 >= i1) continue;
            const double span = R.x - L.x;
            const double t0 = (i0 + 0.5 - L.x) / span, dt = 1.0 / span;
            double z = L.z + (R.z - L.z) * t0, dz = (R.z - L.z) * dt;
            if constexpr (!interpolate) {
                const Attr zero;
                for (int i = i0; i < i1; ++i, z += dz) pixel(i, j, z, zero);
            } else {
                double iw = L.iw + (R.iw - L.iw) * t0, diw = (R.iw - L.iw) * dt;
                Attr a = L.a + (R.a - L.a) * t0, da = (R.a - L.a) * dt;
                for (int i = i0; i < i1; ++i, z += dz, iw += diw, a += da) pixel(i, j, z, a * (1.0 / iw));
            }
        }
        // Next scanline: advance, drop finished edges.
        ++j;
        size_t w = 0;
        for (Edge* e : active) {
            if (--e->lines <= 0) continue;
            e->x += e->dx;
            e->z += e->dz;
            if constexpr (interpolate) {
                e->iw += e->diw;
                e->a += e->da;
            }
            active[w++] = e;
        }
        active.resize(w);
    }
}

}  // namespace detail

namespace detail {

// The span of one scanline between crossings L and R (L.x <= R.x) as fill_edges walks it: the
// centres x with L.x <= x < R.x, depth from L's towards R's.
template <class PixelFn>
[[gnu::always_inline]] inline void depth_span(const DepthEdge& L, const DepthEdge& R, int j, int width, PixelFn& pixel) {
    const int i0 = std::max(0, (int)std::ceil(L.x - 0.5));
    const int i1 = std::min(width, (int)std::ceil(R.x - 0.5));
    if (i0 >= i1) return;
    const double span = R.x - L.x;
    const double t0 = (i0 + 0.5 - L.x) / span, dt = 1.0 / span;
    double z = L.z + (R.z - L.z) * t0;
    const double dz = (R.z - L.z) * dt;
    const Attr zero;
    for (int i = i0; i < i1; ++i, z += dz) pixel(i, j, z, zero);
}

// fill_edges without attributes for a triangle, without its edge table: the same edges (for_each_edge),
// the same crossings advanced line by line, the same spans in the same order. On every scanline of a
// triangle exactly two edges are active: the one joining its lowest and highest vertices, and one of
// the two others, which cover consecutive runs of lines; with two crossings the even-odd span lies
// between the smaller and the larger x (equal x: no centre), whatever fill_edges' list order. False,
// having called nothing, when the edges are not in that arrangement (non-finite vertices): the
// caller then runs fill_edges.
template <class PixelFn>
bool fill_triangle_depth(const Vec3* p, int width, int y0, int y1, PixelFn& pixel) {
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(p[k].x)) return false;
    DepthEdge e[3];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
        const Vec3* a = &p[k];
        const Vec3* b = &p[(k + 1) % 3];
        if (canonical_swap(*a, *b)) std::swap(a, b);
        double t, dt;
        if (depth_edge(*a, *b, y0, y1, e[n], t, dt)) ++n;
    }
    if (n == 0) return true;
    // The long edge: the one whose lines hold the others'.
    int a = 0;
    for (int k = 1; k < n; ++k)
        if (e[k].lines > e[a].lines) a = k;
    DepthEdge A = e[a];
    DepthEdge s[2];
    int m = 0;
    for (int k = 0; k < n; ++k)
        if (k != a) s[m++] = e[k];
    if (m == 2 && s[1].first < s[0].first) std::swap(s[0], s[1]);
    const int end = A.first + A.lines;
    const bool ok = m == 1 ? s[0].first == A.first && s[0].lines == A.lines
                           : m == 2 && s[0].first == A.first && s[0].first + s[0].lines == s[1].first &&
                                 s[1].first + s[1].lines == end;
    if (!ok) return false;
    for (int q = 0; q < m; ++q) {
        DepthEdge B = s[q];
        for (int j = B.first, last = B.first + B.lines; j < last; ++j) {
            if (B.x < A.x) depth_span(B, A, j, width, pixel);
            else depth_span(A, B, j, width, pixel);
            if (--A.lines > 0) A.x += A.dx, A.z += A.dz;
            if (--B.lines > 0) B.x += B.dx, B.z += B.dz;
        }
    }
    return true;
}

}  // namespace detail

// Calls pixel(i, j, z, attr) for every pixel centre of rows [y0, y1) and columns [0, width)
// inside `f` by the even-odd rule. `attr` is the perspective-correct interpolated attribute.
// `interpolate` = false skips attribute work (depth and coverage only, with edges that carry no
// attributes): attr is then zero. Crossings and depths are the same doubles either way.
template <class PixelFn>
void fill(const ScreenFacet& f, int width, int y0, int y1, PixelFn&& pixel, bool interpolate = true) {
    if (interpolate) {
        thread_local std::vector<FillEdge> edges;
        thread_local std::vector<FillEdge*> active;
        build_edges(f, y0, y1, edges);
        detail::fill_edges(edges, active, width, y1, pixel);
    } else {
        if (f.rings.size() == 1 && f.rings[0].size() == 3) {
            const Vec3 p[3] = {f.rings[0][0].p, f.rings[0][1].p, f.rings[0][2].p};
            if (detail::fill_triangle_depth(p, width, y0, y1, pixel)) return;
        }
        thread_local std::vector<DepthEdge> edges;
        thread_local std::vector<DepthEdge*> active;
        edges.clear();
        for_each_edge(f, y0, y1, [&](const DepthEdge& d, const ScreenVertex&, const ScreenVertex&, double, double) {
            edges.push_back(d);
        });
        detail::fill_edges(edges, active, width, y1, pixel);
    }
}

}  // namespace avis
