// Span coherence (Watkins 1970; the course's scanline algorithm, with depth resolved along the
// span including facets that pierce each other): between two consecutive crossings of the
// scanline the set of facets covering the span is fixed, so the visible facet is decided at the
// span's first pixel centre and changes only where its depth line is crossed by another's. Each
// such crossing is located (double estimate, exact correction) and the span split there; no
// per-pixel depth comparison between opaque facets.
#include "scanline/depth_order.hpp"
#include "scanline/sweep.hpp"

#include <algorithm>

namespace avis::scan {

namespace {

// A set of spans with O(1) insert and erase.
struct SpanSet {
    std::vector<int> items;
    std::vector<int> pos;  // per span of the line: index in items, or -1
    void reset(size_t spans) {
        items.clear();
        pos.assign(spans, -1);
    }
    void insert(int s) {
        pos[s] = int(items.size());
        items.push_back(s);
    }
    void erase(int s) {
        const int p = pos[s];
        items[p] = items.back();
        pos[items[p]] = p;
        items.pop_back();
        pos[s] = -1;
    }
};

// The depth of span s at pixel centre i: core fill's linear interpolation between the crossings.
inline double span_depth(const FacetSpan& s, int i) {
    return s.L->z + (s.R->z - s.L->z) * ((i + 0.5 - s.L->x) / (s.R->x - s.L->x));
}

void emit(Line& line, const FacetSpan& s, int i0, int i1) {
    for (int i = i0; i < i1; ++i) {
        line.winner[i] = s.facet;
        line.depth[i] = span_depth(s, i);
    }
}

// Resolves pixels [p0, p1), covered by the spans `set`.
void resolve_span(Line& line, const std::vector<int>& set, int p0, int p1, Counters& c) {
    const std::vector<FacetSpan>& sp = line.spans;
    // The visible facet at the first pixel centre.
    int f = set[0];
    for (size_t k = 1; k < set.size(); ++k) {
        ++c.comparisons;
        if (hides(sp[set[k]], sp[f], p0 + 0.5)) f = set[k];
    }
    int i = p0;
    thread_local std::vector<int> cands;
    while (true) {
        // The first pixel after i where another facet hides f: the next crossing of depth lines.
        int next = p1;
        cands.clear();
        if (i + 1 < p1)
            for (int g : set) {
                if (g == f) continue;
                ++c.comparisons;
                if (!hides(sp[g], sp[f], p1 - 0.5)) continue;  // not in front before the span ends
                const int p = first_hiding(sp[g], sp[f], i + 1, p1 - 1, c.comparisons);
                if (p < next) {
                    next = p;
                    cands.clear();
                }
                if (p == next) cands.push_back(g);
            }
        emit(line, sp[f], i, next);
        if (next >= p1) return;
        ++c.crossings;
        // Whatever hides f at `next` is among those whose crossing is there (the order at a point
        // is total), so the new visible facet is the nearest of them.
        f = cands[0];
        for (size_t k = 1; k < cands.size(); ++k) {
            ++c.comparisons;
            if (hides(sp[cands[k]], sp[f], next + 0.5)) f = cands[k];
        }
        i = next;
    }
}

}  // namespace

void resolve_spans(Line& line, Counters& c) {
    const int W = line.width;
    thread_local SpanSet set;
    set.reset(line.spans.size());
    const size_t n = line.crossings.size();
    for (size_t k = 0; k + 1 < n; ++k) {
        if (const int ev = line.event[k]; ev >= 0) {
            const int s = ev >> 1;
            // Spans covering no pixel centre never enter, nor do shadow polygons' (invisible).
            if (line.spans[s].i0 < line.spans[s].i1 && line.spans[s].facet < line.scene_facets) {
                if ((ev & 1) == 0) set.insert(s);
                else set.erase(s);
            }
        }
        if (set.items.empty()) continue;
        const int p0 = first_centre(line.crossings[k]->x, W);
        const int p1 = first_centre(line.crossings[k + 1]->x, W);
        if (p0 >= p1) continue;
        ++c.spans;
        resolve_span(line, set.items, p0, p1, c);
    }
}

}  // namespace avis::scan
