#include "cli/commands.hpp"
#include "api/parse.hpp"
#include "cli/progress_bar.hpp"
#include "scaleout/group.hpp"

#include "bsp/bsp.hpp"

#include "api/render.hpp"
#include "core/exact/pipeline.hpp"
#include "core/io/io.hpp"
#include "core/exact/svg.hpp"
#include "core/io/exr.hpp"
#include "core/render.hpp"
#include "core/shading.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sys/resource.h>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace avis::cli {

namespace {
bool g_errors_printed = true;
}

int fail(const std::string& what, int code) {
    if (g_errors_printed) std::fprintf(stderr, "avis: error: %s\n", what.c_str());
    return code;
}

void print_errors(bool on) { g_errors_printed = on; }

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

// A task's result as bytes: named strings (a file's path and bytes, a frame layer's rows, the
// stats), each a 64-bit length then the bytes.
using Bundle = std::vector<std::pair<std::string, std::string>>;

void put_string(std::string& out, const std::string& s) {
    const uint64_t n = s.size();
    out.append(reinterpret_cast<const char*>(&n), 8);
    out += s;
}

std::string pack(const Bundle& b) {
    std::string out;
    for (const auto& [k, v] : b) put_string(out, k), put_string(out, v);
    return out;
}

Bundle unpack(const std::string& s) {
    Bundle b;
    size_t at = 0;
    auto get = [&] {
        uint64_t n = 0;
        std::memcpy(&n, s.data() + at, 8);
        at += 8;
        std::string v = s.substr(at, n);
        at += n;
        return v;
    };
    while (at < s.size()) {
        std::string k = get();
        b.emplace_back(std::move(k), get());
    }
    return b;
}

// Rows [r0, r1) of an image as bytes, and back into an image of the whole view.
std::string image_rows(const Image& img, int r0, int r1) {
    const size_t row = size_t(img.width) * img.channels;
    return std::string(reinterpret_cast<const char*>(img.data.data() + size_t(r0) * row), size_t(r1 - r0) * row * sizeof(float));
}

void put_rows(Image& img, int r0, const std::string& bytes) {
    const size_t row = size_t(img.width) * img.channels;
    std::memcpy(img.data.data() + size_t(r0) * row, bytes.data(), std::min(bytes.size(), (img.data.size() - size_t(r0) * row) * sizeof(float)));
}

// Adds a view's stats to the run's: times summed, the rest of the last view kept.
void merge_view_stats(Stats& stats, const Stats& view) {
    for (auto& [k, val] : view.items()) {
        if (k == "time") {
            for (auto& [tk, tv] : val.items())
                stats["time"][tk] = (stats["time"].contains(tk) ? stats["time"][tk].get<double>() : 0.0) + tv.get<double>();
        } else {
            stats["render"][k] = val;
        }
    }
}

// CPU seconds (user + system, every thread) of this process so far.
double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int cmd_render(const RenderArgs& a, scaleout::Group& group) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool root = group.rank() == 0;
    // Errors a rank may meet alone (its files, its memory) are agreed on: every rank tells rank 0,
    // which prints the first, and every rank exits with its code; none is left waiting for the
    // others. Returns 0 when every rank may go on.
    auto agree = [&](int code, const std::string& what) -> int {
        if (group.size() == 1) return code ? fail(what, code) : 0;
        const std::vector<std::string> all = group.gather(code ? std::to_string(code) + " " + what : std::string());
        std::string verdict;
        for (size_t r = 0; r < all.size() && verdict.empty(); ++r)
            if (!all[r].empty()) {
                const size_t sp = all[r].find(' ');
                verdict = all[r].substr(0, sp + 1) + (r == 0 ? "" : "rank " + std::to_string(r) + ": ") + all[r].substr(sp + 1);
            }
        group.broadcast(verdict);
        if (verdict.empty()) return 0;
        const size_t sp = verdict.find(' ');
        return fail(verdict.substr(sp + 1), std::atoi(verdict.c_str()));
    };

    // 1. Every flag is checked before any work (api/render.cpp: the settings; here: the files).
    // The checks read only the flags, so every rank meets the same verdict, but for the output
    // directories: each rank looks at its own file system, so that verdict is agreed on.
    auto plan = plan_render(a);
    if (!plan) return fail(plan.error().what(), 2);
    std::string first_bad_output;
    for (const std::string& e : {check_output("-o", a.output, {"png", "pfm", "exr", "svg"}), check_output("--alpha", a.alpha, {"pfm"}),
                                 check_output("--ids", a.ids, {"pfm"}), check_output("--shadow-mask", a.shadow_mask, {"pfm"}),
                                 check_output("--depth", a.depth, {"pfm"}), check_output("--stats", a.stats, {"json"}),
                                 check_output("--areas", a.areas, {"csv"}), check_output("--shadow-counts", a.shadow_counts, {"pfm"})})
        if (!e.empty() && first_bad_output.empty()) first_bad_output = e;
    if (int c = agree(first_bad_output.empty() ? 0 : 2, first_bad_output)) return c;
    // Every output its own file: the derived names (--shadow-counts' hidden layer) included.
    {
        std::vector<std::pair<std::string, std::string>> outs{{"-o", a.output}, {"--alpha", a.alpha}, {"--ids", a.ids},
                                                              {"--shadow-mask", a.shadow_mask}, {"--depth", a.depth},
                                                              {"--stats", a.stats}, {"--areas", a.areas},
                                                              {"--shadow-counts", a.shadow_counts},
                                                              {"--shadow-counts (hidden layer)", hidden_name(a.shadow_counts)}};
        for (size_t i = 0; i < outs.size(); ++i)
            for (size_t k = i + 1; k < outs.size(); ++k)
                if (!outs[i].second.empty() && outs[i].second == outs[k].second)
                    return fail(outs[i].first + " and " + outs[k].first + " name the same file '" + outs[i].second + "'", 2);
    }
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
    // --tiles N: N bands of whole rows of one image (tasks of their own).
    const int nbands = std::max(1, a.tiles);
    if (a.tiles < 0 || a.tiles > 4096) return fail("--tiles must be in 1..4096", 2);
    if (a.tiles > 1) {
        if (!plan->exact()) return fail("--tiles " + std::to_string(a.tiles) + ": bands of an image are rendered by the exact producers: it needs --aa exact", 2);
        if (svg) return fail("--tiles " + std::to_string(a.tiles) + ": -o '" + a.output + "': SVG output is the whole VisibleMap (use one band)", 2);
        if (!a.areas.empty()) return fail("--tiles " + std::to_string(a.tiles) + ": --areas sums the whole VisibleMap (use one band)", 2);
        if (!a.depth.empty() || layer_depth) return fail("--tiles " + std::to_string(a.tiles) + ": --depth is computed for whole images (use one band)", 2);
        if (!a.shadow_counts.empty()) return fail("--tiles " + std::to_string(a.tiles) + ": --shadow-counts is computed for whole images (use one band)", 2);
    }
    if (a.share != "rebuild" && a.share != "broadcast")
        return fail("--share '" + a.share + "': expected rebuild or broadcast", 2);
    if (!a.bsp_file.empty() && plan->algo != "bsp")
        return fail("--bsp '" + a.bsp_file + "': only --algo bsp renders with a saved BSP tree", 2);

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
    Stats rank_stats;  // this rank's own phases (--stats "ranks")
    rank_stats["rank"] = group.rank();
    rank_stats["time"] = Stats::object();

    // 2. Load.
    Scene scene;
    {
        PhaseTimer t(stats, "load");
        PhaseTimer tr(rank_stats, "load");
        auto s = load_for(*plan, a.input);
        if (int c = agree(s ? 0 : 1, s ? std::string() : s.error().what())) return c;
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
        if (!a.quiet && root) std::fprintf(stderr, "avis: warning: %s\n", w.c_str());

    // 3. View-independent preparation (e.g. the BSP tree), once for all views: a saved tree
    // (--bsp), or over MPI with --share broadcast rank 0's tree sent to every rank, else built here.
    RenderPlan rplan = *plan;
    if (!a.bsp_file.empty()) {
        PhaseTimer t(stats, "bsp_load");
        PhaseTimer tr(rank_stats, "bsp_load");
        auto tree = load_bsp(a.bsp_file, scene);
        if (int c = agree(tree ? 0 : 1, tree ? std::string() : tree.error().what())) return c;
        if (!a.algo_options.bsp_heuristic.empty()) {
            auto o = BspOptions::parse(a.algo_options.bsp_heuristic);
            const bool other = o && (o->str() != tree->options.str() || a.algo_options.seed != tree->options.seed);
            if (int c = agree(other ? 2 : 0, other ? "--bsp '" + a.bsp_file + "': the tree was built with --bsp-heuristic " +
                                                        tree->options.str() + " --seed " + std::to_string(tree->options.seed) +
                                                        ", not the flags given"
                                                  : std::string()))
                return c;
        }
        rplan.algo_options.tree = std::make_shared<const BspTree>(std::move(*tree));
    } else if (group.size() > 1 && a.share == "broadcast" && plan->algo == "bsp") {
        std::string bytes;
        if (root) {
            auto o = a.algo_options.bsp_heuristic.empty() ? Result<BspOptions>(BspOptions{}) : BspOptions::parse(a.algo_options.bsp_heuristic);
            if (o) {
                o->seed = a.algo_options.seed;
                const auto tb = std::chrono::steady_clock::now();
                auto tree = build_bsp(scene, *o);
                rank_stats["time"]["build"] = since(tb);
                if (tree) {
                    const auto ts = std::chrono::steady_clock::now();
                    bytes = serialize_bsp(*tree, scene);
                    rank_stats["time"]["serialize"] = since(ts);
                    rplan.algo_options.tree = std::make_shared<const BspTree>(std::move(*tree));
                }
            }
        }
        {
            PhaseTimer tr(rank_stats, "broadcast");
            group.broadcast(bytes);
        }
        stats["broadcast_bytes"] = bytes.size();
        std::string error;
        if (!root && !bytes.empty()) {
            PhaseTimer tr(rank_stats, "deserialize");
            auto tree = deserialize_bsp(bytes, scene, "the broadcast BSP tree");
            if (tree) rplan.algo_options.tree = std::make_shared<const BspTree>(std::move(*tree));
            else error = tree.error().what();
        }
        if (int c = agree(error.empty() ? 0 : 1, error)) return c;
        // An empty broadcast: rank 0 could not build; every rank builds and meets the same error.
    }
    ProgressBar bar(!a.quiet && root);
    Stats algo_stats;
    auto renderer = [&] {
        PhaseTimer t(stats, "build");
        PhaseTimer tr(rank_stats, "prepare");
        return Renderer::create(rplan, scene, algo_stats);
    }();
    if (int c = agree(renderer ? 0 : 1, renderer ? std::string() : renderer.error().what())) return c;

    // 4. The camera: flags, else the scene file's, else fitted to the bounding box.
    bool fitted = false;
    const CameraSpec spec = renderer->camera(fitted);
    if (fitted && !a.quiet && root) std::printf("camera: %s\n", spec.flags().c_str());
    const int nviews = a.views;
    const int nv = std::max(1, nviews);
    std::vector<CameraSpec> views(static_cast<size_t>(nv), spec);
    for (int v = 0; v < nv; ++v) {
        CameraSpec& vs = views[size_t(v)];
        if (nviews > 0 && !vs.classic) {  // orbit the target about the up axis
            const Mat4 rot = glm::rotate(Mat4(1.0), 2.0 * glm::pi<double>() * v / nviews, vs.up);
            vs.eye = vs.target + Vec3(rot * Vec4(vs.eye - vs.target, 0.0));
        }
        if (auto cam = make_camera(vs, bounds); !cam) return fail(cam.error().what(), 2);  // a flag error
    }
    // The bands of --tiles: whole rows, multiples of 16 (the tiles producer's tile side).
    const int H = spec.height, tile_rows = (H + 15) / 16;
    if (nbands > 1 && nbands > tile_rows)
        return fail("--tiles " + std::to_string(nbands) + ": the image has " + std::to_string(H) + " rows, at most " +
                        std::to_string(tile_rows) + " bands of 16 rows",
                    2);
    // Band b: the tile rows [b T / B, (b + 1) T / B) of the T tile rows, so no band is empty.
    const int band_rows = 16 * ((tile_rows + nbands - 1) / nbands);  // the largest band's
    auto band_range = [&](int b) {
        return std::pair{std::min(H, 16 * (b * tile_rows / nbands)), std::min(H, 16 * ((b + 1) * tile_rows / nbands))};
    };

    // The files of a whole view, encoded.
    auto encode_view = [&](int v, const Frame& frame, const Image& depth, const RenderedView* view, Bundle& out) -> Status {
        if (svg) out.push_back({view_name(a.output, v, nviews), encode_svg(view->map, *view->ctx)});
        if (!a.areas.empty())
            out.push_back({view_name(a.areas, v, nviews), visible_area_csv(visible_area_by_id(view->map, scene))});
        if (exr) {
            ExrImage e;
            e.color = &frame.color;
            e.alpha = layer_alpha ? &frame.alpha : nullptr;
            e.depth = layer_depth ? &depth : nullptr;
            e.ids = layer_ids ? &frame.ids : nullptr;
            e.shadow = layer_shadow ? &frame.shadow : nullptr;
            e.half = a.exr_type == "half";
            auto bytes = encode_exr(e);
            if (!bytes) return Error{view_name(a.output, v, nviews), 0, bytes.error().message};
            out.push_back({view_name(a.output, v, nviews), std::move(*bytes)});
        }
        for (auto [path, img] : {std::pair{svg || exr ? std::string() : a.output, &frame.color}, std::pair{a.alpha, &frame.alpha},
                                 std::pair{a.ids, &frame.ids}, std::pair{a.shadow_mask, &frame.shadow}, std::pair{a.depth, &depth},
                                 std::pair{view ? a.shadow_counts : std::string(), view ? &view->shadow_counts : nullptr},
                                 std::pair{view ? hidden_name(a.shadow_counts) : std::string(), view ? &view->shadow_hidden : nullptr}}) {
            if (path.empty()) continue;
            const std::string name = view_name(path, v, nviews);
            if (extension(name) == "png") {
                auto bytes = encode_png(*img);
                if (!bytes) return Error{name, 0, bytes.error().message};
                out.push_back({name, std::move(*bytes)});
            } else {
                out.push_back({name, encode_pfm(*img)});
            }
        }
        return Ok{};
    };

    // 5. The tasks: view v, band b is task v * nbands + b. A task returns the encoded files of its
    // view (one band) or its band's rows of the frame's layers; rank 0 writes every file through a
    // temporary file and a rename.
    auto work = [&](size_t task) -> Result<std::string> {
        const int v = int(task / size_t(nbands)), b = int(task % size_t(nbands));
        const auto [r0, r1] = band_range(b);
        ViewRequest req{true, !a.depth.empty() || layer_depth, !a.shadow_counts.empty()};
        if (nbands > 1) req.row_begin = r0, req.row_end = r1;
        req.edge_lines = svg;
        auto view = renderer->render(views[size_t(v)], req);
        if (!view) {  // a shadow error (e.g. too many lights): the input's
            const Error& e = view.error();
            return Error{"", 0, e.file.empty() && !a.input.empty() ? a.input + ": " + e.what() : e.what()};
        }
        Bundle out;
        if (nbands == 1) {
            const auto te = std::chrono::steady_clock::now();
            if (Status s = encode_view(v, view->frame, view->depth, &*view, out); !s) return s.error();
            view->frame.stats["time"]["encode"] = since(te);
        } else {
            const Frame& f = view->frame;
            out.push_back({"color", image_rows(f.color, r0, r1)});
            out.push_back({"alpha", image_rows(f.alpha, r0, r1)});
            out.push_back({"ids", image_rows(f.ids, r0, r1)});
            if (f.shadow.width > 0) out.push_back({"shadow", image_rows(f.shadow, r0, r1)});
        }
        out.push_back({"", view->frame.stats.dump()});
        return pack(out);
    };
    struct Assembly {
        Frame frame;
        int bands = 0;
    };
    std::map<int, Assembly> partial;  // rank 0: the views whose bands are arriving
    auto write_all = [&](const Bundle& files) -> Status {
        PhaseTimer t(stats, "output");
        for (const auto& [path, bytes] : files)
            if (!path.empty())
                if (Status s = write_file_atomic(path, bytes); !s) return s;
        return Ok{};
    };
    auto sink = [&](size_t task, std::string& bytes) -> Status {
        const int v = int(task / size_t(nbands)), b = int(task % size_t(nbands));
        Bundle parts = unpack(bytes);
        bytes.clear();
        for (const auto& [k, val] : parts)
            if (k.empty()) merge_view_stats(stats, Stats::parse(val));
        if (nviews == 0) stats["camera"] = views[size_t(v)].flags();
        if (nbands == 1) {
            parts.pop_back();  // the stats
            return write_all(parts);
        }
        Assembly& as = partial[v];
        if (as.bands == 0) {
            as.frame.color = Image(spec.width, H, 3);
            as.frame.alpha = Image(spec.width, H, 1);
            as.frame.ids = Image(spec.width, H, 1, -1.f);
        }
        const int r0 = band_range(b).first;
        for (const auto& [k, val] : parts) {
            if (k == "shadow" && as.frame.shadow.width == 0) as.frame.shadow = Image(spec.width, H, 1);
            Image* img = k == "color" ? &as.frame.color : k == "alpha" ? &as.frame.alpha : k == "ids" ? &as.frame.ids
                       : k == "shadow" ? &as.frame.shadow : nullptr;
            if (img) put_rows(*img, r0, val);
        }
        if (++as.bands < nbands) return Ok{};
        Bundle files;
        const auto te = std::chrono::steady_clock::now();
        Status s = encode_view(v, as.frame, Image(), nullptr, files);
        stats["time"]["encode"] = (stats["time"].contains("encode") ? stats["time"]["encode"].get<double>() : 0.0) + since(te);
        partial.erase(v);
        if (!s) return s;
        return write_all(files);
    };
    size_t done_here = 0;
    const auto tw = std::chrono::steady_clock::now();
    const Status ran = group.run(size_t(nv) * size_t(nbands), work, sink, done_here);
    rank_stats["time"]["tasks"] = since(tw);
    rank_stats["tasks"] = done_here;
    if (!ran) return fail(ran.error().what());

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
    stats["pixels"] = (long long)spec.width * spec.height * nv;
    stats["views"] = nv;
    if (nbands > 1) stats["tiles"] = {{"bands", nbands}, {"rows", band_rows}};
    // Per rank: its phases and tasks; rank 0 gathers them.
    rank_stats["time"]["total"] = since(t0);
    rank_stats["cpu_seconds"] = cpu_seconds();
    const std::vector<std::string> ranks = group.gather(rank_stats.dump());
    if (!root) return 0;
    stats["time"]["total"] = since(t0);
    stats["processes"] = {{"ranks", group.size()}, {"ranks_per_machine", group.local_size()}, {"share", a.share}};
    stats["ranks"] = Stats::array();
    for (const std::string& r : ranks) stats["ranks"].push_back(Stats::parse(r));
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
