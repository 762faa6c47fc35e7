#include "cli/commands.hpp"
#include "api/parse.hpp"
#include "cli/progress_bar.hpp"

#include "api/render.hpp"
#include "core/exact/pipeline.hpp"
#include "core/io/io.hpp"
#include "core/exact/svg.hpp"
#include "core/io/exr.hpp"
#include "core/render.hpp"
#include "core/shading.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace avis::cli {

int fail(const std::string& what, int code) {
    std::fprintf(stderr, "avis: error: %s\n", what.c_str());
    return code;
}

namespace {

// The file an output goes to for view v of n (n == 0: a single view, the name as given).
std::string view_name(const std::string& path, int v, int n) {
    if (n <= 0) return path;
    const std::string ext = extension(path);
    const std::string stem = ext.empty() ? path : path.substr(0, path.size() - ext.size() - 1);
    char num[16];
    std::snprintf(num, sizeof num, "-%03d", v);
    return stem + num + (ext.empty() ? "" : "." + ext);
}

// --shadow-counts F.pfm: the hidden layer goes to F-hidden.pfm (empty: none).
std::string hidden_name(const std::string& path) {
    if (path.empty()) return path;
    return path.substr(0, path.size() - extension(path).size() - 1) + "-hidden.pfm";
}

Status write_json(const std::string& path, const Stats& j) { return write_file_atomic(path, j.dump(2) + "\n"); }

}  // namespace

int cmd_render(const RenderArgs& a) {
    const auto t0 = std::chrono::steady_clock::now();
    // 1. Every flag is checked before any work (api/render.cpp: the settings; here: the files).
    auto plan = plan_render(a);
    if (!plan) return fail(plan.error().what(), 2);
    for (const std::string& e : {check_output("-o", a.output, {"png", "pfm", "exr", "svg"}), check_output("--alpha", a.alpha, {"pfm"}),
                                 check_output("--ids", a.ids, {"pfm"}), check_output("--shadow-mask", a.shadow_mask, {"pfm"}),
                                 check_output("--depth", a.depth, {"pfm"}), check_output("--stats", a.stats, {"json"}),
                                 check_output("--areas", a.areas, {"csv"}), check_output("--shadow-counts", a.shadow_counts, {"pfm"})})
        if (!e.empty()) return fail(e, 2);
    if (!a.shadow_mask.empty() && plan->shadow.method == ShadowMethod::none)
        return fail("--shadow-mask '" + a.shadow_mask + "': needs --shadows volume or --shadows map", 2);
    if (a.views < 0 || a.views > 10000) return fail("--views must be in 0..10000", 2);
    const bool svg = extension(a.output) == "svg", exr = extension(a.output) == "exr";
    bool layer_ids = false, layer_depth = false, layer_alpha = false, layer_shadow = false;
    if (exr && !exr_supported()) return fail("-o '" + a.output + "': " + encode_exr({}).error().message, 2);
    if (!a.layers.empty() && !exr) return fail("--layers '" + a.layers + "': layers go into an EXR file (-o F.exr)", 2);
    if (a.exr_type != "half" && a.exr_type != "float") return fail("--exr-type '" + a.exr_type + "': expected half or float", 2);
    for (const std::string& l : split_list(a.layers)) {
        bool& b = l == "ids" ? layer_ids : l == "depth" ? layer_depth : l == "alpha" ? layer_alpha : layer_shadow;
        if (l != "ids" && l != "depth" && l != "alpha" && l != "shadow")
            return fail("--layers: unknown layer '" + l + "' (known: ids, depth, alpha, shadow)", 2);
        b = true;
    }
    if (layer_shadow && plan->shadow.method == ShadowMethod::none)
        return fail("--layers shadow: needs --shadows volume or --shadows map", 2);
    if (svg && !plan->exact()) return fail("-o '" + a.output + "': SVG output is the exact VisibleMap: it needs --aa exact", 2);
    if (!a.areas.empty() && !plan->exact())
        return fail("--areas '" + a.areas + "': the visible area per facet is the exact VisibleMap's: it needs --aa exact", 2);

    Stats stats;
    stats["avis_version"] = AVIS_VERSION;
    stats["input"] = a.input.empty() ? "(demo scene)" : a.input;
    stats["algorithm"] = plan->algo;
    stats["aa"] = plan->aa.str();
    stats["shading"] = a.shading;
    stats["texture_filter"] = a.texture_filter;
    stats["threads"] = a.threads;
    stats["shadows"] = a.shadows;
    stats["time"] = Stats::object();

    // 2. Load.
    Scene scene;
    {
        PhaseTimer t(stats, "load");
        auto s = load_for(*plan, a.input);
        if (!s) return fail(s.error().what());
        scene = std::move(*s);
    }
    if (!a.input.empty()) {  // the load rate, in bytes of the input file (a scene file: its own bytes)
        std::error_code ec;
        const auto bytes = std::filesystem::file_size(a.input, ec);
        const double sec = stats["time"]["load"].get<double>();
        if (!ec) stats["load"] = {{"bytes", bytes}, {"mb_per_second", sec > 0 ? double(bytes) / 1e6 / sec : 0.0}};
    }
    const Bounds bounds = scene.bounds();
    for (const std::string& w : scene.report.warnings)
        if (!a.quiet) std::fprintf(stderr, "avis: warning: %s\n", w.c_str());

    // 3. View-independent preparation (e.g. the BSP tree), once for all views.
    ProgressBar bar(!a.quiet);
    Stats algo_stats;
    auto renderer = [&] {
        PhaseTimer t(stats, "build");
        return Renderer::create(*plan, scene, algo_stats);
    }();
    if (!renderer) return fail(renderer.error().what());

    // 4. The camera: flags, else the scene file's, else fitted to the bounding box.
    bool fitted = false;
    const CameraSpec spec = renderer->camera(fitted);
    if (fitted && !a.quiet) std::printf("camera: %s\n", spec.flags().c_str());

    const int nviews = a.views;
    for (int v = 0; v < std::max(1, nviews); ++v) {
        CameraSpec vs = spec;
        if (nviews > 0 && !vs.classic) {  // orbit the target about the up axis
            const Mat4 rot = glm::rotate(Mat4(1.0), 2.0 * glm::pi<double>() * v / nviews, vs.up);
            vs.eye = vs.target + Vec3(rot * Vec4(vs.eye - vs.target, 0.0));
        }
        if (auto cam = make_camera(vs, bounds); !cam) return fail(cam.error().what(), 2);  // a flag error
        auto view = renderer->render(vs, {true, !a.depth.empty() || layer_depth, !a.shadow_counts.empty()});
        if (!view) {  // a shadow error (e.g. too many lights): the input's
            const Error& e = view.error();
            return fail(e.file.empty() && !a.input.empty() ? a.input + ": " + e.what() : e.what());
        }
        Frame& frame = view->frame;

        // 5. Output: every file through a temporary file and a rename.
        {
            PhaseTimer t(stats, "output");
            if (svg) {
                const Status s = write_svg(view_name(a.output, v, nviews), view->map, *view->ctx);
                if (!s) return fail(s.error().what());
            }
            if (!a.areas.empty()) {
                const Status s =
                    write_file_atomic(view_name(a.areas, v, nviews), visible_area_csv(visible_area_by_id(view->map, scene)));
                if (!s) return fail(s.error().what());
            }
            if (exr) {
                ExrImage e;
                e.color = &frame.color;
                e.alpha = layer_alpha ? &frame.alpha : nullptr;
                e.depth = layer_depth ? &view->depth : nullptr;
                e.ids = layer_ids ? &frame.ids : nullptr;
                e.shadow = layer_shadow ? &frame.shadow : nullptr;
                e.half = a.exr_type == "half";
                const Status s = write_exr(view_name(a.output, v, nviews), e);
                if (!s) return fail(s.error().what());
            }
            for (auto [path, img] : {std::pair{svg || exr ? std::string() : a.output, &frame.color}, std::pair{a.alpha, &frame.alpha},
                                     std::pair{a.ids, &frame.ids}, std::pair{a.shadow_mask, &frame.shadow},
                                     std::pair{a.depth, &view->depth}, std::pair{a.shadow_counts, &view->shadow_counts},
                                     std::pair{hidden_name(a.shadow_counts), &view->shadow_hidden}}) {
                if (path.empty()) continue;
                const Status s = write_image(view_name(path, v, nviews), *img);
                if (!s) return fail(s.error().what());
            }
        }
        for (auto& [k, val] : frame.stats.items()) {
            if (k == "time") {
                for (auto& [tk, tv] : val.items()) stats["time"][tk] = (stats["time"].contains(tk) ? stats["time"][tk].get<double>() : 0.0) + tv.get<double>();
            } else {
                stats["render"][k] = val;
            }
        }
        if (nviews == 0) stats["camera"] = vs.flags();
    }
    for (auto& [k, val] : algo_stats.items()) {
        if (k == "time")
            for (auto& [tk, tv] : val.items()) stats["time"]["build_" + tk] = tv;
        else
            stats["build"][k] = val;
    }
    const SceneReport& rep = scene.report;
    stats["scene"] = {{"facets", scene.facets.size()},     {"input_faces", rep.input_faces},
                      {"vertices", rep.input_vertices},    {"rings", rep.rings},
                      {"non_planar", rep.non_planar},      {"triangulated_pieces", rep.triangulated_pieces},
                      {"zero_area", rep.zero_area},        {"duplicate", rep.duplicate},
                      {"degenerate_dropped", rep.degenerate_dropped}};
    stats["size"] = {spec.width, spec.height};
    stats["pixels"] = (long long)spec.width * spec.height * std::max(1, nviews);
    stats["views"] = std::max(1, nviews);
    stats["time"]["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (a.demo && !a.quiet)
        std::printf("avis: rendered the built-in demo scene to %s (%dx%d, exact coverage%s, %.2f s); render a mesh with: "
                    "avis render MESH.off -o mesh.png --aa exact --shadows volume\n",
                    a.output.c_str(), spec.width, spec.height, plan->shadow.method == ShadowMethod::volume || plan->shadow.method == ShadowMethod::object ? " and exact shadows" : "",
                    stats["time"]["total"].get<double>());
    if (!a.stats.empty()) {
        const Status s = write_json(a.stats, stats);
        if (!s) return fail(s.error().what());
    }
    return 0;
}

}  // namespace avis::cli
