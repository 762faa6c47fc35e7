// The scanline hidden-surface algorithm over all facets of the scene at once (Watkins 1970; the
// course's "algorithme à balayage de lignes"): the edge table by first scanline, the active edge
// list (laa) with x, dx, z, dz and the count of lines left, updated incrementally from line to
// line (edges enter when they start, leave when their count reaches 0); per line the crossings
// sorted, paired facet by facet (even-odd) and visibility resolved, by span coherence or by a
// one-line z-buffer. The visible samples are then shaded by core's deferred shading, which also
// composites the transparent facets, exactly as for the z-buffer. With shadow volumes, the shadow
// polygons ride in the same edge table and active edge list as invisible polygons, and the
// course's counter is evaluated along their spans (shadow_count.hpp).
//
// Incremental accumulation restarts at every block of kRowBlock rows, exactly as core fill does
// under parallel_rows, so crossings are bit-identical to the z-buffer's and the output does not
// depend on the thread count.
#include "scanline/scanline.hpp"

#include "core/samples.hpp"
#include "scanline/edge_table.hpp"
#include "scanline/shadow_count.hpp"
#include "scanline/sweep.hpp"

#include <algorithm>
#include <limits>
#include <mutex>

namespace avis {

namespace {

// Rows [y0, y1): one edge table, one active edge list.
// With active shadows, their polygons are in the same edge table and active edge list
// (invisible), and `mask` receives each sample's shadow mask.
void render_block(const ProjectedScene& proj, const std::vector<int>& facets, ScanlineMode mode, int width, int y0,
                  int y1, std::vector<int>& winner, std::vector<double>& depth, scan::Counters& cnt,
                  const scan::ShadowSpans& shadows, std::vector<uint32_t>& mask) {
    thread_local scan::EdgeTable et;
    thread_local scan::Line line;
    thread_local std::vector<scan::ScanEdge*> active;
    thread_local std::vector<int> count;
    scan::build_edge_table(proj, facets, y0, y1, et, &shadows);
    const size_t ids = proj.facets.size() + shadows.polys.size();
    if (line.open.size() != ids) line.open.assign(ids, -1);
    line.width = width;
    line.scene_facets = int(proj.facets.size());
    active.clear();
    for (int j = y0; j < y1; ++j) {
        // Sorted by x: an insertion sort of the edges kept from the last line (their order barely
        // changes), then the edges that start on this line, sorted, merged in.
        for (size_t a = 1; a < active.size(); ++a)
            for (size_t c = a; c > 0 && active[c]->x < active[c - 1]->x; --c) std::swap(active[c], active[c - 1]);
        const size_t kept = active.size();
        for (int k = et.row_start[j - y0]; k < et.row_start[j - y0 + 1]; ++k) active.push_back(&et.edges[k]);
        const auto by_x = [](const scan::ScanEdge* a, const scan::ScanEdge* b) { return a->x < b->x; };
        if (active.size() > kept) {
            std::stable_sort(active.begin() + kept, active.end(), by_x);
            std::inplace_merge(active.begin(), active.begin() + kept, active.end(), by_x);
        }
        ++cnt.lines;
        cnt.active_sum += active.size();
        cnt.active_max = std::max<uint64_t>(cnt.active_max, active.size());
        line.crossings.assign(active.begin(), active.end());
        line.winner = winner.data() + size_t(j) * width;
        line.depth = depth.data() + size_t(j) * width;
        scan::pair_crossings(line);
        if (mode == ScanlineMode::span) scan::resolve_spans(line, cnt);
        else scan::resolve_line_zbuffer(line, cnt);
        if (shadows.active()) {
            count.assign(size_t(shadows.lights) * width, 0);
            scan::count_shadow_spans(line, shadows, count, cnt);
            scan::shadow_masks(line, shadows, j, count, mask.data() + size_t(j) * width);
        }
        // Next line: as core fill, decrement the count, drop finished edges, step the others.
        size_t w = 0;
        for (scan::ScanEdge* se : active) {
            if (--se->lines <= 0) continue;
            se->x += se->dx;
            se->z += se->dz;
            active[w++] = se;
        }
        active.resize(w);
    }
}

}  // namespace

ScanlineSamples scanline_samples(const RenderContext& ctx, Stats& stats, ScanlineMode mode, int threads) {
    const Camera& cam = ctx.camera();
    const int W = cam.width, H = cam.height;
    ScanlineSamples out;
    {
        PhaseTimer t(stats, "project");
        out.proj = project_scene(ctx);
    }
    const ProjectedScene& proj = out.proj;
    out.winner.assign(size_t(W) * H, -1);
    out.depth.assign(size_t(W) * H, std::numeric_limits<double>::infinity());
    scan::Counters total;
    scan::ShadowSpans shadows;
    {
        PhaseTimer t(stats, "shadow_polygons");
        shadows = scan::project_shadow_polygons(ctx);
        if (shadows.active()) out.shadow.assign(size_t(W) * H, 0);
    }
    {
        PhaseTimer t(stats, "visibility");
        const std::vector<std::vector<int>> blocks = scan::facets_by_block(proj, H);
        std::mutex m;
        parallel_rows(H, threads, [&](int y0, int y1) {
            scan::Counters c;
            render_block(proj, blocks[y0 / kRowBlock], mode, W, y0, y1, out.winner, out.depth, c, shadows, out.shadow);
            std::lock_guard<std::mutex> lock(m);
            total.add(c);
        });
    }
    Stats& s = stats["scanline"];
    s["lines"] = total.lines;
    s["active_edges"] = {{"max", total.active_max},
                         {"mean", total.lines ? double(total.active_sum) / double(total.lines) : 0.0}};
    s["spans"] = total.spans;  // span: spans between crossings resolved; zbuf: facet spans filled
    s["depth_comparisons"] = total.comparisons;
    s["crossings_found"] = total.crossings;
    if (shadows.active()) {
        s["shadow_polygons_in_view"] = shadows.polys.size();
        s["shadow_spans"] = total.shadow_spans;
        s["shadow_tests"] = total.shadow_tests;
    }
    return out;
}

SampleImage render_scanline(const RenderContext& ctx, Stats& stats, ScanlineMode mode, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    SampleImage img(cam.width, cam.height, scene.background);
    const ScanlineSamples v = scanline_samples(ctx, stats, mode, threads);
    const ProjectedScene& proj = v.proj;
    long long layers;
    {
        PhaseTimer t(stats, "shading");
        // The volume method's counter ran along the spans: its masks replace classify().
        layers = shade_visible(ctx, proj, v.winner, v.depth, img, threads, &stats,
                               v.shadow.empty() ? nullptr : &v.shadow);
    }
    stats["algorithm"] = mode == ScanlineMode::span ? "scanline" : "scanline-zbuf";
    stats["facets_in_view"] = proj.opaque.size() + proj.transparent.size();
    stats["facets_culled"] = scene.facets.size() - (proj.opaque.size() + proj.transparent.size());
    stats["transparent_facets"] = proj.transparent.size();
    stats["transparent_layers"] = layers;
    return img;
}

}  // namespace avis
