#include "core/samples.hpp"

#include "core/fill.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <limits>

namespace avis {

ProjectedScene project_scene(const RenderContext& ctx, ProjectMode mode) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    const int H = cam.height;
    const int F = int(scene.facets.size());
    ProjectedScene ps;
    reserve_huge(ps.facets, size_t(F));
    ps.facets.resize(F);
    ps.ylo.assign(F, 0);
    ps.yhi.assign(F, -1);
    reserve_huge(ps.tri, size_t(F) * 3);
    ps.tri.assign(size_t(F) * 3, Vec3(std::numeric_limits<double>::quiet_NaN()));
    std::vector<char> in_view(size_t(F), 0);
    tbb::parallel_for(0, F, [&](int f) {
        const Facet& facet = scene.facets[size_t(f)];
        Vec3* t = &ps.tri[size_t(f) * 3];
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        if (mode == ProjectMode::compact && facet.rings.size() == 1 && facet.rings[0].size() == 3 &&
            !ctx.material(f).transparent() && project_triangle(cam, facet.rings[0].data(), t)) {
            ps.facets[f].facet = f;
            ps.facets[f].id = facet.id;
            for (int k = 0; k < 3; ++k) lo = std::min(lo, t[k].y), hi = std::max(hi, t[k].y);
        } else {
            if (!ctx.project(f, ps.facets[f])) return;
            if (ps.facets[f].rings.size() == 1 && ps.facets[f].rings[0].size() == 3)
                for (int k = 0; k < 3; ++k) t[k] = ps.facets[f].rings[0][k].p;
            for (const ScreenRing& r : ps.facets[f].rings)
                for (const ScreenVertex& v : r) {
                    lo = std::min(lo, v.p.y);
                    hi = std::max(hi, v.p.y);
                }
        }
        in_view[size_t(f)] = 1;
        ps.ylo[f] = std::max(0, int(std::floor(lo)) - 1);
        ps.yhi[f] = std::min(H - 1, int(std::ceil(hi)) + 1);
    });
    for (int f = 0; f < F; ++f)
        if (ps.ylo[f] <= ps.yhi[f] && in_view[size_t(f)])
            (ctx.material(f).transparent() ? ps.transparent : ps.opaque).push_back(f);
    return ps;
}

const ProjectedScene& RenderContext::projected() const {
    if (!projected_) projected_ = std::make_shared<const ProjectedScene>(project_scene(*this, ProjectMode::compact));
    return *projected_;
}

namespace {
struct Layer {
    size_t pixel;
    double z;
    int facet;
    Vec3 color;
};
}  // namespace

long long shade_visible(const RenderContext& ctx, const ProjectedScene& proj, const std::vector<int>& winner,
                        const std::vector<double>& depth, SampleImage& img, int threads, Stats* stats,
                        const std::vector<uint32_t>* shadow) {
    const int W = img.width;
    std::vector<uint32_t> classified;
    if (!shadow && ctx.shadows()) {
        Stats ignored;
        ctx.shadows()->classify(ctx, proj, winner, depth, classified, stats ? *stats : ignored, threads);
        shadow = &classified;
    }
    if (shadow) {
        img.shadow.assign(winner.size(), 0.f);
        for (size_t k = 0; k < winner.size(); ++k) img.shadow[k] = winner[k] >= 0 && ((*shadow)[k] & 1u) ? 1.f : 0.f;
    }
    // Flat shading without textures needs no attributes: every sample is shaded from its winner alone. Otherwise
    // the facets that won a sample are filled again for their interpolated attributes (the
    // others, hidden everywhere, are skipped).
    const bool flat = ctx.mode() == ShadingMode::flat && !ctx.textured();
    std::vector<char> won;
    if (!flat) {
        won.assign(proj.facets.size(), 0);
        for (int f : winner)
            if (f >= 0) won[size_t(f)] = 1;
    }
    std::atomic<long long> layers{0};
    // Rows of the sample grid; img, winner and depth hold rows [row0, row0 + height).
    const int row0 = img.row0;
    parallel_rows(img.height, threads, [&](int r0, int r1) {
        const int y0 = row0 + r0, y1 = row0 + r1;
        if (flat) {
            const Attr none;
            for (size_t k = size_t(r0) * W, e = size_t(r1) * W; k < e; ++k) {
                const int f = winner[k];
                if (f < 0) continue;
                img.color[k] = ctx.color(f, none, shadow ? (*shadow)[k] : 0u);
                img.id[k] = proj.facets[f].id;
                img.cover[k] = 1;
            }
        } else {
            ScreenFacet again;  // a compact facet projected again with its attributes
            for (int f : proj.opaque) {
                if (!won[size_t(f)] || !proj.in_rows(f, y0, y1)) continue;
                const int id = proj.facets[f].id;
                const bool textured = ctx.textured() && ctx.texture(f);
                const bool compact = proj.facets[f].rings.empty();
                if (compact) ctx.project(f, again);
                fill(compact ? again : proj.facets[f], W, y0, y1, [&](int i, int j, double, const Attr& a) {
                    const size_t k = size_t(j - row0) * W + i;
                    if (winner[k] != f) return;
                    const uint32_t mask = shadow ? (*shadow)[k] : 0u;
                    img.color[k] = textured ? ctx.shade(f, a, Vec2(i + 0.5, j + 0.5), mask) : ctx.color(f, a, mask);
                    img.id[k] = id;
                    img.cover[k] = 1;
                });
            }
        }
        if (proj.transparent.empty()) return;
        std::vector<Layer> list;
        for (int f : proj.transparent) {
            if (!proj.in_rows(f, y0, y1)) continue;
            fill(proj.facets[f], W, y0, y1, [&](int i, int j, double z, const Attr& a) {
                const size_t k = size_t(j - row0) * W + i;
                if (z < depth[k]) list.push_back({k, z, f, ctx.shade(f, a, Vec2(i + 0.5, j + 0.5))});
            });
        }
        std::sort(list.begin(), list.end(), [](const Layer& a, const Layer& b) {
            if (a.pixel != b.pixel) return a.pixel < b.pixel;
            if (a.z != b.z) return a.z > b.z;
            return a.facet > b.facet;
        });
        for (const Layer& l : list) {
            const double kt = ctx.material(l.facet).kt;
            img.color[l.pixel] = kt * l.color + (1 - kt) * img.color[l.pixel];
            img.id[l.pixel] = proj.facets[l.facet].id;
            img.cover[l.pixel] = 1;
        }
        layers += (long long)list.size();
    });
    return layers.load();
}

}  // namespace avis
