// The exact VisibleMap from the BSP tree: Catmull's per-pixel hidden-surface computation
// (Catmull 1978, "A hidden-surface algorithm with anti-aliasing") fed by the tree's fragments in
// front-to-back order, so that each fragment's visible part is the fragment minus what the
// fragments before it already cover (core/coverage.hpp).
#include "bsp/bsp.hpp"

#include "core/coverage.hpp"

namespace avis {

VisibleMap bsp_exact_map(const BspTree& tree, const Shader& shader, Stats& stats) {
    const Camera& cam = shader.camera();
    const Scene& scene = shader.scene();
    CoverageAccumulator acc(cam.width, cam.height);
    size_t visited = 0, projected = 0;
    {
        PhaseTimer t(stats, "visibility");
        const std::vector<uint32_t> order = bsp_order(tree, BspView::of(cam), BspOrder::front_to_back);
        for (uint32_t k : order) {
            const BspFragment& fr = tree.fragments[k];
            ++visited;
            ScreenFacet sf;
            if (project_facet(cam, shader.clip_rings(fr.facet, {fragment_ring(tree, fr)}), fr.facet,
                              scene.facets[fr.facet].id, sf)) {
                ++projected;
                acc.add(sf, shader.material(fr.facet).transparent());
            }
            if (acc.all_closed()) break;  // every pixel is covered by opaque fragments
        }
    }
    stats["algorithm"] = "bsp-exact";
    stats["fragments_visited"] = visited;
    stats["fragments_projected"] = projected;
    acc.stats().write(stats["coverage"]);
    PhaseTimer t(stats, "finish");
    return acc.finish();
}

}  // namespace avis
