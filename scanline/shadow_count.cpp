// The shadow-volume counter along the scanline (the course's "ombres portées", volumes d'ombre,
// with the shadow polygons as invisible polygons of the scanline algorithm): see shadow_count.hpp.
// Depths of the shadow polygons are core fill's (same edge set-up, same span interpolation), so
// the count equals that of a counter that rasterizes each polygon with core fill over the same
// row blocks, sample for sample.
#include "scanline/shadow_count.hpp"

#include "core/render.hpp"
#include "scanline/edge_table.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace avis::scan {

ShadowSpans project_shadow_polygons(const RenderContext& ctx) {
    ShadowSpans sh;
    const Shadows* s = ctx.shadows();
    if (!s || s->method() != ShadowMethod::volume) return sh;
    sh.shadows = s;
    sh.scene = &ctx.scene();
    sh.lights = int(std::min<size_t>(ctx.lights().size(), kMaxShadowLights));
    const Camera& cam = ctx.camera();
    const std::vector<ShadowPolygon>& polys = s->polygons();
    std::vector<ScreenFacet> all(polys.size());
    std::vector<char> keep(polys.size(), 0);
    tbb::parallel_for(size_t(0), polys.size(), [&](size_t k) {
        const ShadowPolygon& p = polys[k];
        if (p.sign == 0 || p.light < 0 || p.light >= sh.lights || p.ring.size() < 3) return;
        ClipRing ring;
        ring.reserve(p.ring.size());
        for (const Vec3& v : p.ring) ring.push_back({cam.clip(v), Attr{}});
        keep[k] = project_facet(cam, {ring}, int(k), -1, all[k]);
    });
    const int H = cam.height;
    sh.by_block.resize((H + kRowBlock - 1) / kRowBlock);
    for (size_t k = 0; k < polys.size(); ++k) {
        if (!keep[k]) continue;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const ScreenRing& r : all[k].rings)
            for (const ScreenVertex& v : r) {
                lo = std::min(lo, v.p.y);
                hi = std::max(hi, v.p.y);
            }
        const int ylo = std::max(0, int(std::floor(lo)) - 1), yhi = std::min(H - 1, int(std::ceil(hi)) + 1);
        if (ylo > yhi) continue;
        const int q = int(sh.polys.size());
        sh.polys.push_back(std::move(all[k]));
        sh.ylo.push_back(ylo);
        sh.yhi.push_back(yhi);
        for (int b = ylo / kRowBlock; b <= yhi / kRowBlock; ++b) sh.by_block[b].push_back(q);
    }
    return sh;
}

void shadow_edges(const ShadowSpans& sh, int block, int offset, int y0, int y1, std::vector<ScanEdge>& out) {
    // The facets' set-up (core fill's), so that the polygons' depths are fill's doubles.
    for (int q : sh.by_block[block]) depth_edges(sh.polys[q], offset + q, y0, y1, out);
}

void count_shadow_spans(const Line& line, const ShadowSpans& sh, std::vector<int>& count, Counters& c) {
    const int W = line.width;
    const std::vector<ShadowPolygon>& polys = sh.shadows->polygons();
    for (const FacetSpan& s : line.spans) {
        if (s.facet < line.scene_facets) continue;
        const ShadowPolygon& p = polys[sh.polys[s.facet - line.scene_facets].facet];
        const ScanEdge& L = *s.L;
        const ScanEdge& R = *s.R;
        // core fill's span: centres [i0, i1) (pair_crossings' bounds), depth from the first centre,
        // incrementally.
        const int i0 = s.i0, i1 = s.i1;
        if (i0 >= i1) continue;
        ++c.shadow_spans;
        c.shadow_tests += uint64_t(i1 - i0);
        const double span = R.x - L.x;
        const double t0 = (i0 + 0.5 - L.x) / span, dt = 1.0 / span;
        double z = L.z + (R.z - L.z) * t0;
        const double dz = (R.z - L.z) * dt;
        int* cnt = count.data() + size_t(p.light) * W;
        for (int i = i0; i < i1; ++i, z += dz) {
            const int w = line.winner[i];
            if (shadow_counts(*sh.scene, p, w, z, line.depth[i])) cnt[i] += p.sign;
        }
    }
}

void shadow_masks(const Line& line, const ShadowSpans& sh, int y, const std::vector<int>& count, uint32_t* mask) {
    const int W = line.width;
    for (int i = 0; i < W; ++i) {
        if (line.winner[i] < 0) continue;
        uint32_t m = 0;
        for (int j = 0; j < sh.lights; ++j)
            if (sh.shadows->start_count(j, i + 0.5, y + 0.5) + count[size_t(j) * W + i] > 0) m |= 1u << j;
        mask[i] = m;
    }
}

}  // namespace avis::scan
