// Internal to scanline/: the per-scanline state shared by the two visibility variants of the
// scanline algorithm (Watkins 1970; course, "algorithme à balayage de lignes"): the laa, the
// course's "liste des arêtes actives", i.e. the active edge list.
#pragma once

#include "core/project.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace avis::scan {

// An edge of the edge table (an entry of the laa, the active edge list): x and z at the current scanline centre,
// their increments per line and the count of lines left, set up exactly as core's build_edges
// does (the attributes are left to core's deferred shading), and the facet it bounds.
struct ScanEdge {
    double x, dx;
    double z, dz;
    int lines;  // scanlines left
    int first;  // first scanline
    int facet;  // index into Scene::facets; also the scene order used by the tie rule
};

// One even-odd span of one facet on the current scanline: from its left crossing L to its right
// crossing R (consecutive crossings of that facet in x order), covering the pixel centres
// [i0, i1) exactly as core fill does.
struct FacetSpan {
    const ScanEdge* L;
    const ScanEdge* R;
    int facet;
    int i0, i1;
};

struct Counters {
    uint64_t lines = 0, active_sum = 0, active_max = 0, spans = 0, comparisons = 0, crossings = 0;
    uint64_t shadow_spans = 0, shadow_tests = 0;  // shadow polygons' spans counted, samples tested
    void add(const Counters& o);
};

// One scanline: the active edges sorted by x, the facet spans, and the output row.
struct Line {
    int width = 0;
    std::vector<const ScanEdge*> crossings;  // active edges sorted by x at this scanline
    std::vector<FacetSpan> spans;
    std::vector<int> event;                  // per crossing: 2 * span + (0 opens, 1 closes), -1 none
    std::vector<int> open;                   // scratch, per facet: open crossing or -1
    int* winner = nullptr;                   // output row: facet visible at each pixel centre, or -1
    double* depth = nullptr;                 // output row: its ndc depth (+inf where none)
    // Crossings of facets >= scene_facets are shadow polygons (invisible: counted, never seen).
    int scene_facets = 0;
};

// The first pixel centre at or right of x (i + 0.5 >= x), clamped to [0, width]: core fill's
// span bounds.
inline int first_centre(double x, int width) {
    const double c = std::ceil(x - 0.5);
    return c <= 0 ? 0 : c >= width ? width : int(c);
}

// Pairs the sorted crossings facet by facet (even-odd) into line.spans and line.event.
// line.open must have one entry per facet, all -1 (restored on return).
void pair_crossings(Line& line);

// Visibility along the line, written to line.winner and line.depth (which must hold -1 and +inf).
void resolve_spans(Line& line, Counters& c);        // span coherence (--algo scanline)
void resolve_line_zbuffer(Line& line, Counters& c);  // one-line z-buffer (--algo scanline-zbuf)

}  // namespace avis::scan
