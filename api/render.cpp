#include "api/render.hpp"

#include "api/parse.hpp"

#include "core/depth.hpp"
#include "shadowvol/shadowvol.hpp"
#include "core/exact/pipeline.hpp"

namespace avis::api {

namespace {

Result<ShadingMode> parse_shading(const std::string& s) {
    if (s == "flat") return ShadingMode::flat;
    if (s == "gouraud") return ShadingMode::gouraud;
    if (s == "phong") return ShadingMode::phong;
    return Error{"", 0, "--shading '" + s + "': expected flat, gouraud or phong"};
}

}  // namespace

Result<RenderPlan> plan_render(const RenderSettings& s) {
    RenderPlan p;
    auto aa = AntiAlias::parse(s.aa);
    if (!aa) return aa.error();
    p.aa = *aa;
    auto shading = parse_shading(s.shading);
    if (!shading) return shading.error();
    p.shading = *shading;
    auto filter = parse_texture_filter(s.texture_filter);
    if (!filter) return filter.error();
    p.texture_filter = *filter;
    auto shadow = parse_shadow_options(s.shadows, s.shadow_bias, s.shadow_map_size);
    if (!shadow) return shadow.error();
    p.shadow = *shadow;
    if (Result<ShadowFactory> f = shadow_factory(p.shadow, std::make_shared<std::optional<Error>>()); !f) return f.error();
    auto lights = parse_lights(s.lights);
    if (!lights) return lights.error();
    p.lights = std::move(*lights);
    auto camera = parse_camera_flags(s);
    if (!camera) return camera.error();
    p.camera = *camera;
    if (s.threads < 0) return Error{"", 0, "--threads must be >= 0"};
    p.threads = s.threads;
    p.algo = s.algo.empty() ? default_algorithm(p.exact()) : s.algo;
    p.algo_options = s.algo_options;
    if (Status st = check_algorithm(p.algo, p.algo_options, p.exact()); !st) return st.error();
    return p;
}

void prepare_scene(const RenderPlan& plan, Scene& scene) {
    if (!plan.lights.empty()) scene.lights = plan.lights;
    if (plan.shading != ShadingMode::flat) compute_vertex_normals(scene);
}

Result<Scene> load_for(const RenderPlan& plan, const std::string& input) {
    return load_scene(input, plan.lights, plan.shading != ShadingMode::flat);
}

Result<Renderer> Renderer::create(const RenderPlan& plan, const Scene& scene, Stats& build_stats) {
    Renderer r;
    r.plan_ = plan;
    r.scene_ = &scene;
    r.bounds_ = scene.bounds();
    r.shadow_error_ = std::make_shared<std::optional<Error>>();
    auto shadows = shadow_factory(plan.shadow, r.shadow_error_);
    if (!shadows) return shadows.error();
    r.shadows_ = std::move(*shadows);
    auto prepared = prepare_algorithm(plan.algo, scene, plan.algo_options, plan.threads, build_stats);
    if (!prepared) return prepared.error();
    r.prepared_ = std::move(*prepared);
    return r;
}

CameraSpec Renderer::camera(bool& fitted) const { return choose_camera(plan_.camera, *scene_, bounds_, fitted); }

Result<RenderedView> Renderer::render(const CameraSpec& spec, const ViewRequest& request) const {
    RenderedView v;
    v.spec = spec;
    auto cam = make_camera(spec, bounds_);
    if (!cam) return cam.error();
    v.camera = std::make_unique<Camera>(std::move(*cam));
    RenderOptions opt;
    opt.aa = plan_.aa;
    opt.shading = plan_.shading;
    opt.texture_filter = plan_.texture_filter;
    opt.threads = plan_.threads;
    opt.shadows = shadows_;
    if (plan_.exact()) {  // core's exact pipeline: the VisibleMap, then its pixels
        v.ctx = std::make_unique<RenderContext>(*scene_, *v.camera, opt.shading);
        v.ctx->set_texture_filter(opt.texture_filter);
        v.ctx->set_rows(request.row_begin, request.row_end);
        v.ctx->set_keep_edge_lines(request.edge_lines);
        Stats exact_stats;
        if (opt.shadows) v.ctx->set_shadows(opt.shadows(*v.ctx, exact_stats));
        ExactView ev = exact_view(prepared_.exact, *v.ctx, {request.frame, opt.threads}, exact_stats);
        v.map = std::move(ev.map);
        v.frame = std::move(ev.frame);
        v.frame.stats.update(exact_stats, true);
    } else {
        v.frame = render_samples(*scene_, *v.camera, opt, prepared_.render);
    }
    if (*shadow_error_) return **shadow_error_;
    if (request.depth) v.depth = depth_image(RenderContext(*scene_, *v.camera, ShadingMode::flat), plan_.threads);
    if (request.shadow_counts) {
        const RenderContext ctx(*scene_, *v.camera, ShadingMode::flat);
        Stats st;
        auto c = shadow_count_images(ctx, plan_.threads, st);
        if (!c) return c.error();
        v.shadow_counts = std::move(c->counts);
        v.shadow_hidden = std::move(c->hidden);
    }
    return v;
}

}  // namespace avis::api
