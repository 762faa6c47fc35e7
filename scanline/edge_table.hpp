// Internal to scanline/: the preprocessing of the course's scanline algorithm ("on associe à
// chaque ligne une liste d'arêtes commençant à cette ligne"): the opaque facets bucketed by row
// block, and per block an edge table keyed by first scanline.
#pragma once

#include "core/samples.hpp"
#include "scanline/sweep.hpp"

#include <vector>

namespace avis::scan {

// Per block of kRowBlock rows: the opaque facets of `proj` whose rows meet it, in scene order.
std::vector<std::vector<int>> facets_by_block(const ProjectedScene& proj, int height);

// Appends the edges of `f` that cover scanline centres of rows [y0, y1) to `out`, with
// ScanEdge::facet = facet: core fill's set-up (for_each_edge), so crossings and depths are fill's
// doubles.
void depth_edges(const ScreenFacet& f, int facet, int y0, int y1, std::vector<ScanEdge>& out);

// The edge table of rows [y0, y1): the edges of each facet clamped to the block, set up by
// depth_edges (so that crossings and depths are bit-identical to core fill's over the same blocks;
// tests/test_scanline_equivalence checks it), bucketed by first scanline; within a row, edges keep
// the scene order of their facets.
struct EdgeTable {
    std::vector<ScanEdge> edges;
    std::vector<int> row_start;  // edges of row y0 + r are [row_start[r], row_start[r + 1])
};
// With `shadows` (active), the shadow polygons of block y0 / kRowBlock join the table as invisible
// polygons, after the facets: ScanEdge::facet = proj.facets.size() + their index in shadows->polys.
struct ShadowSpans;
void build_edge_table(const ProjectedScene& proj, const std::vector<int>& facets, int y0, int y1, EdgeTable& et,
                      const ShadowSpans* shadows = nullptr);

}  // namespace avis::scan
