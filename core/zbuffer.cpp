// The z-buffer of the classic course ("tampon de profondeur": Zbuff[i][j] and Int[i][j], facets
// in any order), with transparency after the opaque facets. The intensity array is filled by
// deferred shading (core/samples.hpp): the depth pass keeps, per sample, the nearest opaque
// facet, and only the winners are shaded. Depth ties keep the facet drawn first (the one that
// comes first in the scene), so the result depends on nothing but the scene.
#include "core/zbuffer.hpp"

#include "core/fill.hpp"
#include "core/memory.hpp"
#include "core/samples.hpp"

#include <algorithm>
#include <atomic>
#include <limits>

namespace avis {

SampleImage render_zbuffer(const RenderContext& ctx, Stats& stats, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    // The rows asked for (a band when render_samples supersamples): filled in the same fixed row
    // blocks as the whole grid (row_begin is a multiple of kRowBlock), so they are the same samples.
    const int row0 = ctx.row_begin();
    const int W = cam.width, H = ctx.row_end() - row0;
    SampleImage img(W, H, scene.background);
    img.row0 = row0;

    const ProjectedScene* projected;
    {
        PhaseTimer t(stats, "project");
        projected = &ctx.projected();
    }
    const ProjectedScene& proj = *projected;
    std::vector<double> depth;
    std::vector<int> winner;
    reserve_huge(depth, size_t(W) * H);
    reserve_huge(winner, size_t(W) * H);
    depth.assign(size_t(W) * H, std::numeric_limits<double>::infinity());
    winner.assign(size_t(W) * H, -1);
    std::atomic<long long> writes{0}, tested{0};
    {
        PhaseTimer t(stats, "visibility");
        // The opaque facets of each row block, in scene order (the order of the depth ties):
        // block b holds facet f when f's rows meet rows [row0 + b kRowBlock, ...) (in_rows).
        const int blocks = (H + kRowBlock - 1) / kRowBlock;
        std::vector<size_t> start(size_t(blocks) + 1, 0);
        auto block_span = [&](int f, int& b0, int& b1) {
            const int lo = std::max(proj.ylo[f], row0), hi = std::min(proj.yhi[f], row0 + H - 1);
            b0 = (lo - row0) / kRowBlock, b1 = lo <= hi ? (hi - row0) / kRowBlock + 1 : b0;
        };
        for (int f : proj.opaque) {
            int b0, b1;
            block_span(f, b0, b1);
            for (int b = b0; b < b1; ++b) ++start[size_t(b) + 1];
        }
        for (int b = 0; b < blocks; ++b) start[size_t(b) + 1] += start[size_t(b)];
        // Each entry carries the facet's triangle (ProjectedScene::tri), so that a block reads its
        // facets in one sequential pass instead of gathering them across the scene.
        struct Binned {
            Vec3 p[3];
            int f;
        };
        std::vector<Binned> in_block;
        reserve_huge(in_block, start.back());
        in_block.resize(start.back());
        {
            std::vector<size_t> cursor(start.begin(), start.end() - 1);
            for (int f : proj.opaque) {
                int b0, b1;
                block_span(f, b0, b1);
                const Vec3* t = &proj.tri[size_t(f) * 3];
                for (int b = b0; b < b1; ++b) {
                    Binned& e = in_block[cursor[size_t(b)]++];
                    e.p[0] = t[0], e.p[1] = t[1], e.p[2] = t[2];
                    e.f = f;
                }
            }
        }
        parallel_rows(H, threads, [&](int r0, int r1) {
            const int y0 = row0 + r0, y1 = row0 + r1;
            const int b = r0 / kRowBlock;
            long long w = 0, n = 0;
            for (size_t q = start[size_t(b)]; q < start[size_t(b) + 1]; ++q) {
                const int f = in_block[q].f;
                fill_depth(ctx, proj, f, in_block[q].p, W, y0, y1,
                                    [&](int i, int j, double z, const Attr&) {
                                        ++n;
                                        const size_t k = size_t(j - row0) * W + i;
                                        if (!(z < depth[k])) return;
                                        depth[k] = z;
                                        winner[k] = f;
                                        ++w;
                                    });
            }
            writes += w;
            tested += n;
        });
    }
    long long layers;
    {
        PhaseTimer t(stats, "shading");
        layers = shade_visible(ctx, proj, winner, depth, img, threads, &stats);
    }
    stats["algorithm"] = "zbuffer";
    stats["facets_in_view"] = proj.opaque.size() + proj.transparent.size();
    stats["facets_culled"] = scene.facets.size() - (proj.opaque.size() + proj.transparent.size());
    stats["transparent_facets"] = proj.transparent.size();
    auto add = [&](const char* key, long long v) { stats[key] = (stats.contains(key) ? stats[key].get<long long>() : 0) + v; };
    add("samples_tested", tested.load());  // summed over the bands
    add("depth_writes", writes.load());
    add("transparent_layers", layers);
    return img;
}

}  // namespace avis
