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
            // Canonical end first: smaller (y, x).
            if (b->p.y < a->p.y || (b->p.y == a->p.y && b->p.x < a->p.x)) std::swap(a, b);
            if (!(a->p.y < b->p.y)) continue;  // horizontal (or NaN): covers no scanline centre
            const int first = std::max(y0, (int)std::ceil(a->p.y - 0.5));
            const int end = std::min(y1, (int)std::ceil(b->p.y - 0.5));
            if (first >= end) continue;
            const double h = b->p.y - a->p.y;
            const double t = (first + 0.5 - a->p.y) / h, dt = 1.0 / h;
            DepthEdge d;
            d.first = first;
            d.lines = end - first;
            d.dx = (b->p.x - a->p.x) * dt;
            d.x = a->p.x + (b->p.x - a->p.x) * t;
            d.dz = (b->p.z - a->p.z) * dt;
            d.z = a->p.z + (b->p.z - a->p.z) * t;
            edge(d, *a, *b, t, dt);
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
