// The z-buffer of the classic course ("tampon de profondeur": Zbuff[i][j] and Int[i][j], facets
// in any order), with transparency after the opaque facets. Depth ties keep the facet drawn
// first (the one that comes first in the scene), so the result does not depend on anything
// but the scene order.
#include "core/zbuffer.hpp"

#include "core/fill.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <limits>

namespace avis {

namespace {

struct Layer {
    size_t pixel;
    double z;
    int facet;  // order of drawing: ties keep the scene order
    int id;
    Vec3 color;
    double kt;
};

}  // namespace

SampleImage render_zbuffer(const Shader& shader, Stats& stats, int threads) {
    const Scene& scene = shader.scene();
    const Camera& cam = shader.camera();
    const int W = cam.width, H = cam.height;
    SampleImage img(W, H, scene.background);
    const int F = int(scene.facets.size());

    std::vector<ScreenFacet> proj(F);
    std::vector<char> visible(F, 0);
    std::vector<int> ylo(F, 0), yhi(F, -1);
    {
        PhaseTimer t(stats, "project");
        tbb::parallel_for(0, F, [&](int f) {
            if (!shader.project(f, proj[f])) return;
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (const ScreenRing& r : proj[f].rings)
                for (const ScreenVertex& v : r) {
                    lo = std::min(lo, v.p.y);
                    hi = std::max(hi, v.p.y);
                }
            ylo[f] = std::max(0, int(std::floor(lo)) - 1);
            yhi[f] = std::min(H - 1, int(std::ceil(hi)) + 1);
            visible[f] = ylo[f] <= yhi[f];
        });
    }
    std::vector<int> opaque, transparent;
    for (int f = 0; f < F; ++f)
        if (visible[f]) (shader.material(f).transparent() ? transparent : opaque).push_back(f);

    std::vector<double> depth(size_t(W) * H, std::numeric_limits<double>::infinity());
    std::atomic<long long> writes{0}, tested{0}, layers{0};
    {
        PhaseTimer t(stats, "visibility");
        parallel_rows(H, threads, [&](int y0, int y1) {
            long long w = 0, n = 0;
            for (int f : opaque) {
                if (yhi[f] < y0 || ylo[f] >= y1) continue;
                fill(proj[f], W, y0, y1, [&](int i, int j, double z, const Attr& a) {
                    ++n;
                    const size_t k = size_t(j) * W + i;
                    if (!(z < depth[k])) return;
                    depth[k] = z;
                    img.color[k] = shader.color(f, a);
                    img.id[k] = proj[f].id;
                    img.cover[k] = 1;
                    ++w;
                });
            }
            if (!transparent.empty()) {
                std::vector<Layer> list;
                for (int f : transparent) {
                    if (yhi[f] < y0 || ylo[f] >= y1) continue;
                    fill(proj[f], W, y0, y1, [&](int i, int j, double z, const Attr& a) {
                        ++n;
                        const size_t k = size_t(j) * W + i;
                        if (z < depth[k]) list.push_back({k, z, f, proj[f].id, shader.color(f, a), shader.material(f).kt});
                    });
                }
                // Per sample, back to front; equal depths in reverse scene order, so that the
                // facet first in the scene ends in front, as for opaque ties.
                std::sort(list.begin(), list.end(), [](const Layer& a, const Layer& b) {
                    if (a.pixel != b.pixel) return a.pixel < b.pixel;
                    if (a.z != b.z) return a.z > b.z;
                    return a.facet > b.facet;
                });
                for (const Layer& l : list) {
                    img.color[l.pixel] = l.kt * l.color + (1 - l.kt) * img.color[l.pixel];
                    img.id[l.pixel] = l.id;
                    img.cover[l.pixel] = 1;
                }
                layers += (long long)list.size();
            }
            writes += w;
            tested += n;
        });
    }
    stats["algorithm"] = "zbuffer";
    stats["facets_projected"] = opaque.size() + transparent.size();
    stats["facets_culled"] = F - (opaque.size() + transparent.size());
    stats["transparent_facets"] = transparent.size();
    stats["samples_tested"] = tested.load();
    stats["depth_writes"] = writes.load();
    stats["transparent_layers"] = layers.load();
    return img;
}

}  // namespace avis
