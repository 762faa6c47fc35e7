// The edge table of the course's scanline algorithm ("prétraitement : on associe à chaque ligne
// une liste d'arêtes commençant à cette ligne"), for all facets of the scene at once (Watkins
// 1970), built from core's projection and core fill's edge set-up.
#include "scanline/edge_table.hpp"

#include "core/fill.hpp"
#include "core/render.hpp"
#include "scanline/shadow_count.hpp"

#include <algorithm>
#include <cmath>

namespace avis::scan {

std::vector<std::vector<int>> facets_by_block(const ProjectedScene& proj, int height) {
    std::vector<std::vector<int>> blocks((height + kRowBlock - 1) / kRowBlock);
    for (int f : proj.opaque) {
        const int lo = std::max(0, proj.ylo[f]), hi = std::min(height - 1, proj.yhi[f]);
        for (int b = lo / kRowBlock; lo <= hi && b <= hi / kRowBlock; ++b) blocks[b].push_back(f);
    }
    return blocks;
}

void depth_edges(const ScreenFacet& f, int facet, int y0, int y1, std::vector<ScanEdge>& out) {
    for_each_edge(f, y0, y1, [&](const DepthEdge& d, const ScreenVertex&, const ScreenVertex&, double, double) {
        out.push_back(ScanEdge{d.x, d.dx, d.z, d.dz, d.lines, d.first, facet});
    });
}

void build_edge_table(const ProjectedScene& proj, const std::vector<int>& facets, int y0, int y1, EdgeTable& et,
                      const ShadowSpans* shadows) {
    thread_local std::vector<ScanEdge> all;
    all.clear();
    for (int f : facets) depth_edges(proj.facets[f], f, y0, y1, all);
    if (shadows && shadows->active()) shadow_edges(*shadows, y0 / kRowBlock, int(proj.facets.size()), y0, y1, all);
    // Counting sort by first scanline (stable).
    const int rows = y1 - y0;
    et.row_start.assign(rows + 1, 0);
    for (const ScanEdge& e : all) ++et.row_start[e.first - y0 + 1];
    for (int r = 0; r < rows; ++r) et.row_start[r + 1] += et.row_start[r];
    et.edges.resize(all.size());
    thread_local std::vector<int> next;
    next.assign(et.row_start.begin(), et.row_start.end() - 1);
    for (const ScanEdge& e : all) et.edges[next[e.first - y0]++] = e;
}

}  // namespace avis::scan
