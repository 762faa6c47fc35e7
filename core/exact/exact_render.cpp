// The box filter over exact regions (see exact_render.hpp).
#include "core/exact/exact_render.hpp"

namespace avis {

namespace {
// The facet's shading at the region's centroid `at`, with its texture over the region `piece`.
Vec3 facet_color(const RenderContext& ctx, int facet, const Vec2& at, const Ring2& piece, uint32_t shadow) {
    const bool tex = ctx.texture(facet) != nullptr;
    if (ctx.mode() == ShadingMode::flat && !tex) return ctx.color(facet, Attr{}, shadow);
    const Attr a = ctx.attr_at(facet, at);
    return tex ? ctx.color(facet, a, shadow, ctx.texture_color(facet, a.uv, at, piece)) : ctx.color(facet, a, shadow);
}
}  // namespace

Vec3 region_color(const VisibleMap& map, size_t pixel, const VisibleRegion& r, const RenderContext& ctx) {
    const Scene& scene = ctx.scene();
    // Flat shading without textures needs no point of the region (one colour per facet and shadow mask).
    const bool point = ctx.mode() != ShadingMode::flat || ctx.textured();
    const Vec2 c = point ? map.centroid(pixel, r) : Vec2(0);
    thread_local Ring2 piece;
    piece.clear();
    if (ctx.textured()) map.ring(pixel, r, piece);
    Vec3 col = r.facet >= 0 ? facet_color(ctx, r.facet, c, piece, r.shadow) : scene.background;
    // Back to front over the layers: I = Kt Ir + (1 - Kt) I_behind.
    for (uint32_t l = r.layer_count; l-- > 0;) {
        const int f = map.layers[r.layer_first + l].facet;
        const double kt = ctx.material(f).kt;
        col = kt * facet_color(ctx, f, c, piece, 0) + (1 - kt) * col;
    }
    return col;
}

Frame render_exact(const VisibleMap& map, const RenderContext& ctx, int threads) {
    Frame fr;
    const bool shadows = ctx.shadows() != nullptr;
    PhaseTimer timer(fr.stats, "resolve");
    const int W = map.width, H = map.height;
    const Vec3 bg = ctx.scene().background;
    fr.color = Image(W, H, 3);
    fr.alpha = Image(W, H, 1);
    fr.ids = Image(W, H, 1, -1.f);
    if (shadows) fr.shadow = Image(W, H, 1);
    parallel_rows(H, threads, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x) {
                const size_t p = size_t(y) * W + x;
                Vec3 c(0);
                double a = 0, sh = 0;
                for (uint32_t k = map.begin(p); k < map.end(p); ++k) {
                    const VisibleRegion& r = map.regions[k];
                    const double ar = map.area(p, r);
                    a += ar;
                    if (r.facet >= 0 && (r.shadow & 1u)) sh += ar;
                    c += ar * region_color(map, p, r, ctx);
                }
                c += std::max(0.0, 1.0 - a) * bg;
                float* px = fr.color.at(x, y);
                for (int ch = 0; ch < 3; ++ch) px[ch] = float(c[ch]);
                *fr.alpha.at(x, y) = float(a);
                if (shadows) *fr.shadow.at(x, y) = float(sh);
                if (const VisibleRegion* r = map.at_center(p))
                    *fr.ids.at(x, y) = float(r->layer_count ? map.layers[r->layer_first].id : r->id);
            }
    });
    fr.stats["regions"] = map.regions.size();
    fr.stats["samples_per_pixel"] = "exact";
    return fr;
}

}  // namespace avis
