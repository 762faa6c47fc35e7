// The painter's algorithm over the BSP (course notes, "Arbre BSP", Affichage: "affichage des
// polygones les plus éloignés de l'obs d'abord"): fragments back to front, each filled over what
// is already there with no depth test; a transparent facet composites over what lies behind it
// (course, transparency: I = Kt Ir + (1 - Kt) I_behind).
#include "bsp/bsp.hpp"

#include "core/fill.hpp"
#include "core/project.hpp"
#include "core/samples.hpp"
#include "core/shadow.hpp"
#include "bsp/internal/painter.hpp"

#include <chrono>

namespace avis {

SampleImage render_bsp(const BspTree& tree, const RenderContext& ctx, Stats& stats, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    SampleImage img(cam.width, cam.height, scene.background);

    auto t0 = std::chrono::steady_clock::now();
    const std::vector<uint32_t> order = bsp_order(tree, BspView::of(cam), BspOrder::back_to_front);
    const double t_traverse = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Project every fragment once (in parallel, each into its own slot), with its row range.
    t0 = std::chrono::steady_clock::now();
    std::vector<ScreenFacet> screen(order.size());
    std::vector<int> y0(order.size(), 0), y1(order.size(), 0);
    parallel_rows(int(order.size()), threads, [&](int b, int e) {
        for (int i = b; i < e; ++i) {
            const BspFragment& f = tree.fragments[order[i]];
            const std::vector<ClipRing> rings = ctx.clip_rings(f.facet, {fragment_ring(tree, f)});
            if (!project_facet(cam, rings, f.facet, scene.facets[f.facet].id, screen[i])) continue;
            bsp::row_range(screen[i], cam.height, y0[i], y1[i]);
        }
    });
    const double t_project = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    t0 = std::chrono::steady_clock::now();
    bsp::paint_in_order(ctx, screen, y0, y1, img, stats, threads);
    const double t_fill = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    auto add = [&](const char* phase, double s) {
        auto& t = stats["time"][phase];
        t = (t.is_number() ? t.get<double>() : 0.0) + s;
    };
    add("bsp_traversal", t_traverse);
    add("bsp_projection", t_project);
    add("bsp_fill", t_fill);
    auto& drawn = stats["bsp"]["fragments_drawn"];
    drawn = (drawn.is_number() ? drawn.get<size_t>() : size_t(0)) + order.size();
    return img;
}

namespace bsp {

void row_range(const ScreenFacet& sf, int height, int& y0, int& y1) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const ScreenRing& r : sf.rings)
        for (const ScreenVertex& v : r) lo = std::min(lo, v.p.y), hi = std::max(hi, v.p.y);
    if (!(lo <= hi)) {
        y0 = y1 = 0;
        return;
    }
    y0 = std::max(0, int(std::floor(lo)));
    y1 = std::min(height, int(std::ceil(hi)) + 1);
}

void paint_in_order(const RenderContext& ctx, const std::vector<ScreenFacet>& screen, const std::vector<int>& y0,
                    const std::vector<int>& y1, SampleImage& img, Stats& stats, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    // Shadows need the visible point of every sample before anything is shaded: a first
    // painter's pass over the opaque fragments records, per sample, the last one drawn (the
    // visible one) and its depth; the shadows classify them; the shading pass below then shades
    // a sample of the visible facet with its mask (earlier, overdrawn fragments are not shaded
    // with it: they are painted over).
    std::vector<uint32_t> mask;
    std::vector<int> winner;
    if (const Shadows* sh = ctx.shadows()) {
        const size_t N = size_t(cam.width) * cam.height;
        winner.assign(N, -1);
        std::vector<double> depth(N, std::numeric_limits<double>::infinity());
        parallel_rows(cam.height, threads, [&](int r0, int r1) {
            for (size_t i = 0; i < screen.size(); ++i) {
                if (y1[i] <= r0 || y0[i] >= r1 || screen[i].rings.empty()) continue;
                const ScreenFacet& sf = screen[i];
                if (scene.materials[scene.facets[sf.facet].material].kt < 1) continue;
                fill(sf, cam.width, std::max(r0, y0[i]), std::min(r1, y1[i]), [&](int x, int y, double z, const Attr&) {
                    const size_t s = size_t(y) * cam.width + x;
                    winner[s] = sf.facet;
                    depth[s] = z;
                }, false);
            }
        });
        ProjectedScene none;
        sh->classify(ctx, none, winner, depth, mask, stats, threads);
        img.shadow.assign(N, 0.f);
        for (size_t s = 0; s < N; ++s) img.shadow[s] = winner[s] >= 0 && (mask[s] & 1u) ? 1.f : 0.f;
    }

    // Fill back to front, row block by row block: each sample sees the same sequence of writes
    // whatever the number of threads.
    parallel_rows(cam.height, threads, [&](int r0, int r1) {
        for (size_t i = 0; i < screen.size(); ++i) {
            if (y1[i] <= r0 || y0[i] >= r1 || screen[i].rings.empty()) continue;
            const ScreenFacet& sf = screen[i];
            const Facet& facet = scene.facets[sf.facet];
            const double kt = scene.materials[facet.material].kt;
            fill(sf, cam.width, std::max(r0, y0[i]), std::min(r1, y1[i]), [&](int x, int y, double, const Attr& a) {
                const size_t s = size_t(y) * cam.width + x;
                const Vec3 c = ctx.shade(sf.facet, a, Vec2(x + 0.5, y + 0.5), !mask.empty() && winner[s] == sf.facet ? mask[s] : 0u);
                img.color[s] = kt < 1 ? kt * c + (1 - kt) * img.color[s] : c;
                img.cover[s] = 1.f;
                img.id[s] = sf.id;
            });
        }
    });
}

}  // namespace bsp

}  // namespace avis
