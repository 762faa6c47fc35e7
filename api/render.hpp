// Rendering as every front end asks for it (`avis render`, the Python module's avis.render and
// avis.visible_map): the settings as the user gave them (the CLI's flag values), checked in one
// place with the CLI's messages, then a Renderer that prepares a scene once and renders any view.
#pragma once

#include "api/algorithms.hpp"
#include "api/camera_args.hpp"

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/exact/visible_map.hpp"
#include "core/render.hpp"
#include "core/scene.hpp"
#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace avis::api {

// The flags of `avis render` that shape the image (the camera flags included), as given.
struct RenderSettings : CameraArgs {
    std::string algo;  // empty: default_algorithm (zbuffer; with --aa exact the fastest exact producer)
    std::string aa = "none";
    std::string shading = "phong";
    std::string texture_filter = "mipmap";  // none | bilinear | mipmap | ripmap | sat | exact
    std::vector<std::string> lights;  // --light X,Y,Z[,I]: replace the scene's lights
    std::string shadows = "none";     // none | volume | map | object
    double shadow_bias = ShadowOptions{}.bias;
    int shadow_map_size = ShadowOptions{}.map_size;
    int threads = 0;
    AlgoOptions algo_options;
};

// The settings checked.
struct RenderPlan {
    std::string algo;  // the algorithm to run (the default resolved)
    AntiAlias aa;
    ShadingMode shading = ShadingMode::phong;
    TextureFilter texture_filter = TextureFilter::mipmap;
    ShadowOptions shadow;
    std::vector<Light> lights;
    CameraFlags camera;
    AlgoOptions algo_options;
    int threads = 0;

    bool exact() const { return aa.mode == AAMode::exact; }
};

// Every setting checked before any work; the error names the flag (the CLI's messages).
Result<RenderPlan> plan_render(const RenderSettings& s);
// Gives `scene` the plan's lights (when there are some) and, for Gouraud and Phong shading, the
// averaged vertex normals (what load_scene does for a file).
void prepare_scene(const RenderPlan& plan, Scene& scene);
// Loads INPUT (empty: the demo scene) and prepares it for the plan.
Result<Scene> load_for(const RenderPlan& plan, const std::string& input);

// What a view gives: the pixels, and with --aa exact the VisibleMap (split by the shadows when
// there are some) with the context it was computed in (for write_svg).
struct RenderedView {
    CameraSpec spec;
    Frame frame;
    VisibleMap map;                        // empty unless the plan is exact
    std::unique_ptr<Camera> camera;        // the view's camera (ctx refers to it)
    std::unique_ptr<RenderContext> ctx;    // the exact map's context; null unless the plan is exact
    Image depth;                           // depth_image (core/depth.hpp), when asked for
    Image shadow_counts, shadow_hidden;    // the counter's layers of the first light, when asked for
                                           // (shadowvol.hpp: shadow_count_images)
};

struct ViewRequest {
    bool frame = true;  // exact plans: resolve the map into pixels (false: the map only)
    bool depth = false; // also compute RenderedView::depth
    bool shadow_counts = false;  // also compute RenderedView::shadow_counts and shadow_hidden
    bool edge_lines = false;     // exact plans: keep the lines of the region edges (VisibleMap::lines, for SVG)
    // Exact plans: the rows of the raster asked for, [row_begin, row_end) (-1: the last row). A
    // producer that renders bands of rows (tiles) computes only those; the frame's pixels in them
    // are those of the whole view, bit for bit; the others are not meant to be read.
    int row_begin = 0, row_end = -1;
};

// A scene prepared for a plan: the view-independent work (e.g. the BSP tree) done once.
class Renderer {
public:
    // `scene` must outlive the renderer. The build's statistics go to `build_stats`.
    static Result<Renderer> create(const RenderPlan& plan, const Scene& scene, Stats& build_stats);

    // The camera of the plan's flags for the scene (the flags, the scene file's, or fitted);
    // `fitted` says whether it was fitted.
    CameraSpec camera(bool& fitted) const;
    // Renders view `spec`; shadow errors (e.g. too many lights) are returned here.
    Result<RenderedView> render(const CameraSpec& spec, const ViewRequest& request = {}) const;

    const RenderPlan& plan() const { return plan_; }
    const Scene& scene() const { return *scene_; }

private:
    Renderer() = default;
    RenderPlan plan_;
    const Scene* scene_ = nullptr;
    Bounds bounds_;
    PreparedAlgorithm prepared_;
    ShadowFactory shadows_;
    std::shared_ptr<std::optional<Error>> shadow_error_;
};

}  // namespace avis::api
