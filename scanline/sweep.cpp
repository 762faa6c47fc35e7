// The course's scanline structures ("algorithme à balayage de lignes"): the crossings of the
// active edge list (laa) on one scanline paired, facet by facet, into the segments ("segments")
// that the facet covers by the even-odd rule (Watkins 1970: all facets' crossings in one sorted
// list).
#include "scanline/sweep.hpp"

#include <algorithm>

namespace avis::scan {

void Counters::add(const Counters& o) {
    lines += o.lines;
    active_sum += o.active_sum;
    active_max = std::max(active_max, o.active_max);
    spans += o.spans;
    comparisons += o.comparisons;
    crossings += o.crossings;
    shadow_spans += o.shadow_spans;
    shadow_tests += o.shadow_tests;
}

void pair_crossings(Line& line) {
    const size_t n = line.crossings.size();
    line.spans.clear();
    line.event.assign(n, -1);
    for (size_t k = 0; k < n; ++k) {
        const int f = line.crossings[k]->facet;
        const int o = line.open[f];
        if (o < 0) {
            line.open[f] = int(k);
            continue;
        }
        const ScanEdge* L = line.crossings[o];
        const ScanEdge* R = line.crossings[k];
        const int s = int(line.spans.size());
        line.spans.push_back({L, R, f, first_centre(L->x, line.width), first_centre(R->x, line.width)});
        line.event[o] = 2 * s;
        line.event[k] = 2 * s + 1;
        line.open[f] = -1;
    }
    // A closed ring crosses a scanline an even number of times, so every crossing pairs; this
    // only restores the scratch array should non-finite input break that.
    for (size_t k = 0; k < n; ++k)
        if (line.event[k] < 0) line.open[line.crossings[k]->facet] = -1;
}

}  // namespace avis::scan
