#include "core/exact/pipeline.hpp"

#include "core/exact/exact_render.hpp"
#include "core/shadow.hpp"

#include <algorithm>
#include <cstdio>

namespace avis {

ExactView exact_view(const ExactProducer& producer, const RenderContext& ctx, const ExactOptions& opt, Stats& stats) {
    ExactView v;
    v.map = producer(ctx, stats);
    if (const Shadows* sh = ctx.shadows()) v.map = sh->split(v.map, ctx, stats, opt.threads);
    if (opt.frame) v.frame = render_exact(v.map, ctx, opt.threads);
    return v;
}

std::vector<double> visible_area_by_id(const VisibleMap& map, const Scene& scene) {
    std::vector<double> area(std::max(size_t(scene.max_id() + 1), scene.report.input_faces), 0.0);
    for (size_t p = 0; p < map.pixel_count(); ++p)
        for (uint32_t k = map.begin(p); k < map.end(p); ++k) {
            const VisibleRegion& r = map.regions[k];
            if (r.facet >= 0) area[size_t(scene.facets[size_t(r.facet)].id)] += map.area(p, r);
        }
    return area;
}

std::string visible_area_csv(const std::vector<double>& area_by_id) {
    std::string out = "id,visible_area_px2\n";
    char line[64];
    for (size_t id = 0; id < area_by_id.size(); ++id) {
        std::snprintf(line, sizeof line, "%zu,%.17g\n", id, area_by_id[id]);
        out += line;
    }
    return out;
}

}  // namespace avis
