#include "core/exact/pipeline.hpp"

#include "core/exact/exact_render.hpp"
#include "core/shadow.hpp"

namespace avis {

ExactView exact_view(const ExactProducer& producer, const RenderContext& ctx, const ExactOptions& opt, Stats& stats) {
    ExactView v;
    v.map = producer(ctx, stats);
    if (const Shadows* sh = ctx.shadows()) v.map = sh->split(v.map, ctx, stats);
    if (opt.frame) v.frame = render_exact(v.map, ctx, opt.threads);
    return v;
}

}  // namespace avis
