// The entry point of shadowvol/: option checks and the choice of method.
#include "shadowvol/shadowvol.hpp"

#include "shadowvol/shadow_map.hpp"
#include "shadowvol/volume_shadows.hpp"

#include "core/fill.hpp"
#include "core/render.hpp"
#include "core/samples.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace avis {

Result<ShadowsPtr> make_shadows(const RenderContext& ctx, const ShadowOptions& opt, Stats& stats) {
    if (opt.method == ShadowMethod::none) return ShadowsPtr{};
    const size_t n = ctx.lights().size();
    if (n > size_t(kMaxShadowLights))
        return Error{"", 0, "shadows: " + std::to_string(n) + " lights, at most " + std::to_string(kMaxShadowLights) +
                                " can cast shadows"};
    if (opt.method == ShadowMethod::volume) return ShadowsPtr(std::make_shared<shadow::VolumeShadows>(ctx, stats));
    if (opt.method == ShadowMethod::object)
        return Error{"", 0, "shadows: object-space shadows are built by the BSP's shadow fragments, not here"};
    if (!(opt.map_size >= 1 && opt.map_size <= 16384))
        return Error{"", 0, "--shadow-map-size " + std::to_string(opt.map_size) + ": expected 1..16384"};
    if (!(std::isfinite(opt.bias) && opt.bias >= 0))
        return Error{"", 0, "--shadow-bias: expected a finite value >= 0"};
    return ShadowsPtr(std::make_shared<shadow::ShadowMap>(ctx, opt, stats));
}

Result<ShadowCountImages> shadow_count_images(const RenderContext& ctx, int threads, Stats& stats) {
    if (ctx.lights().size() > size_t(kMaxShadowLights))
        return Error{"", 0, "shadows: " + std::to_string(ctx.lights().size()) + " lights, at most " +
                                std::to_string(kMaxShadowLights) + " can cast shadows"};
    const Camera& cam = ctx.camera();
    const int W = cam.width, H = cam.height;
    // The z-buffer's visible point at each pixel centre: the opaque facets of each row block in
    // scene order, strictly nearer wins (render_zbuffer's rule, so the same winner and depth).
    const ProjectedScene& proj = ctx.projected();
    std::vector<double> depth(size_t(W) * H, std::numeric_limits<double>::infinity());
    std::vector<int> winner(size_t(W) * H, -1);
    parallel_rows(H, threads, [&](int y0, int y1) {
        for (int f : proj.opaque) {
            if (!proj.in_rows(f, y0, y1)) continue;
            fill_depth(ctx, proj, f, &proj.tri[size_t(f) * 3], W, y0, y1, [&](int i, int j, double z, const Attr&) {
                const size_t k = size_t(j) * W + i;
                if (z < depth[k]) depth[k] = z, winner[k] = f;
            });
        }
    });
    const shadow::VolumeShadows vs(ctx, stats);
    const shadow::VolumeShadows::CountLayers c = vs.count_layers(0, winner, depth, threads);
    ShadowCountImages out{Image(W, H, 3), Image(W, H, 1)};
    for (size_t k = 0; k < winner.size(); ++k) {
        out.counts.data[3 * k] = float(c.c0[k]);
        out.counts.data[3 * k + 1] = float(c.front[k]);
        out.counts.data[3 * k + 2] = float(c.back[k]);
        out.hidden.data[k] = float(c.hidden[k]);
    }
    return out;
}

}  // namespace avis
