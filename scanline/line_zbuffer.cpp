// The course's simple scanline variant: "on applique ensuite la technique du Z-Buffer à chaque
// ligne de balayage" — a one-line depth buffer filled span by span with core fill's exact
// formulas (depth interpolated from the span's crossings, incrementally from its first pixel
// centre), so that depths are bit-identical to the z-buffer's and so are the ids, ties included.
#include "scanline/sweep.hpp"

#include <algorithm>
#include <cmath>

namespace avis::scan {

void resolve_line_zbuffer(Line& line, Counters& c) {
    const int W = line.width;
    for (const FacetSpan& s : line.spans) {
        if (s.facet >= line.scene_facets) continue;  // a shadow polygon: invisible
        const ScanEdge& L = *s.L;
        const ScanEdge& R = *s.R;
        const int i0 = std::max(0, (int)std::ceil(L.x - 0.5));
        const int i1 = std::min(W, (int)std::ceil(R.x - 0.5));
        if (i0 >= i1) continue;
        ++c.spans;
        const double span = R.x - L.x;
        const double t0 = (i0 + 0.5 - L.x) / span, dt = 1.0 / span;
        double z = L.z + (R.z - L.z) * t0;
        const double dz = (R.z - L.z) * dt;
        c.comparisons += uint64_t(i1 - i0);
        // Nearer wins; on equal depth the facet earlier in the scene (drawn first by the z-buffer).
        for (int i = i0; i < i1; ++i, z += dz)
            if (z < line.depth[i] || (z == line.depth[i] && s.facet < line.winner[i])) {
                line.depth[i] = z;
                line.winner[i] = s.facet;
            }
    }
}

}  // namespace avis::scan
