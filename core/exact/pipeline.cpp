#include "core/exact/pipeline.hpp"

#include "core/exact/exact_render.hpp"
#include "core/shadow.hpp"

namespace avis {

ExactView exact_view(const ExactProducer& producer, const Shader& shader, const ExactOptions& opt, Stats& stats) {
    ExactView v;
    v.map = producer(shader, stats);
    if (const Shadows* sh = shader.shadows()) v.map = sh->split(v.map, shader, stats);
    if (opt.frame) v.frame = render_exact(v.map, shader, opt.threads);
    return v;
}

}  // namespace avis
