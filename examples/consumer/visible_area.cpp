// visible_area MESH [WxH]: loads a mesh (or scene file), fits a camera to it, computes its exact
// visible map (exact coverage by tiles) and prints the visible area of every facet id in pixels^2,
// in the CSV format of `avis render MESH --size WxH --aa exact --areas F.csv`.
#include "bsp/tiles.hpp"
#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/exact/pipeline.hpp"
#include "core/io/io.hpp"
#include "core/shading.hpp"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: visible_area MESH [WxH]\n");
        return 2;
    }
    int width = 800, height = 600;
    if (argc == 3 && std::sscanf(argv[2], "%dx%d", &width, &height) != 2) {
        std::fprintf(stderr, "visible_area: '%s': expected WxH\n", argv[2]);
        return 2;
    }

    // Errors are values: Result<T> holds a T or an Error naming the file, line and problem.
    avis::Result<avis::Scene> scene = avis::load_input(argv[1]);
    if (!scene) {
        std::fprintf(stderr, "visible_area: %s\n", scene.error().what().c_str());
        return 1;
    }
    const avis::Bounds bounds = scene->bounds();
    const avis::CameraSpec spec = avis::fit_camera(bounds, width, height, 40.0, false);
    avis::Result<avis::Camera> camera = avis::make_camera(spec, bounds);
    if (!camera) {
        std::fprintf(stderr, "visible_area: %s\n", camera.error().what().c_str());
        return 1;
    }

    // The exact visible map: disjoint regions per pixel, each tagged with the facet seen there.
    const avis::RenderContext ctx(*scene, *camera, avis::ShadingMode::flat);
    avis::Stats stats;
    const avis::VisibleMap map = avis::tiles_exact_map(ctx, stats);

    std::fputs(avis::visible_area_csv(avis::visible_area_by_id(map, *scene)).c_str(), stdout);
    return 0;
}
