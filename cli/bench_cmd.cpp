// `avis bench`: the matrix algorithms x antialiasing modes x scenes x image sizes, timed
// in one run so that ratios between algorithms are taken on the same machine at the same moment.
// Scenes: libcgal-demo's meshes (--data DIR, else cli/cgal_data.hpp's cache of the package's meshes) and the
// generated scenes of core/generators.hpp at rising sizes (or the --scenes given: KIND:N or mesh
// files). Writes bench.json (with the machine, build and versions of core/machine.hpp, and the
// log-log slopes of the first two plots per algorithm), bench.csv and three SVG plots: time against
// facets, time against pixels, and error against time per antialiasing mode (error: mean absolute
// difference of the linear colour and of the alpha from a reference frame, the z-buffer at
// ssaa:8, at the first image size). Shadows are one more dimension (--shadows, default none,
// volume and object, the last with its light pass in every row): a scene without lights gets one point light beside the camera (35 degrees about the up
// axis, raised) so that its shadows are visible, for every run alike; each row with shadows also
// gets its time ratio to the same run without them. With --peers (a build with bench/peers), Embree
// and llvmpipe run on the same scenes and cameras (cli/bench_peers.hpp): their rows are named by what
// they did ("embree 4x4", "llvmpipe msaa 4") beside the avis mode they compare with, and every row gets
// its time ratio to them and its ids / alpha agreement with them.
#include "cli/bench_peers.hpp"
#include "cli/cgal_data.hpp"
#include "cli/commands.hpp"
#include "api/parse.hpp"
#include "cli/svg_plot.hpp"

#include "core/exact/hidden_lines.hpp"
#include "core/exact/pipeline.hpp"
#include "core/generators.hpp"
#include "core/io/image.hpp"
#include "core/io/io.hpp"
#include "bench/machine.hpp"
#include "core/render.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

namespace avis::cli {

namespace {

namespace fs = std::filesystem;

struct BenchScene {
    std::string name, source;  // source: "generated" or the mesh file
    Scene scene;
};

struct Row {
    std::string scene, source, algo, aa, shadows = "none";
    size_t facets = 0;
    int width = 0, height = 0;
    double build_s = 0, render_s = 0, cpu_s = 0;
    std::optional<size_t> strokes;         // algorithm "draw": the visible strokes
    std::optional<double> stroke_length;   // and their total length (px)
    double ratio = std::nan("");  // render_s / the z-buffer's at the same scene, aa, size and shadows
    double shadow_ratio = std::nan("");  // render_s / the same run's without shadows
    std::optional<double> err_color, err_alpha;
    // --peers: render_s / the peer's at the same scene, aa and size (peers cast no shadows); ids agreement (fraction of
    // pixel centres with the same facet id) and mean |alpha difference| against the peer's frame.
    double ratio_embree = std::nan(""), ratio_llvmpipe = std::nan("");
    std::optional<double> ids_embree, ids_llvmpipe, alpha_embree, alpha_llvmpipe;
};

double ids_agreement(const Image& a, const Image& b) {
    if (a.data.empty() || a.data.size() != b.data.size()) return std::nan("");
    size_t same = 0;
    for (size_t k = 0; k < a.data.size(); ++k) same += a.data[k] == b.data[k];
    return double(same) / double(a.data.size());
}

double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }

double mean_abs(const Image& a, const Image& b) {
    if (a.data.size() != b.data.size() || a.data.empty()) return std::nan("");
    double s = 0;
    for (size_t k = 0; k < a.data.size(); ++k) s += std::abs(double(a.data[k]) - b.data[k]);
    return s / double(a.data.size());
}

std::string csv_num(double v) {
    if (!std::isfinite(v)) return "";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

}  // namespace

int cmd_bench(const BenchArgs& a) {
    const auto t_start = std::chrono::steady_clock::now();
    // Flags first.
    std::vector<std::pair<int, int>> sizes;
    for (const std::string& s : split_list(a.sizes.empty() ? (a.quick ? "160x120,320x240" : "320x240,640x480,1280x960") : a.sizes)) {
        auto v = parse_size("--sizes", s);
        if (!v) return fail(v.error().what(), 2);
        sizes.push_back(*v);
    }
    std::vector<AntiAlias> aas;
    for (const std::string& s : split_list(a.aa.empty() ? (a.quick ? "none,ssaa:2,bartlett:3" : "none,ssaa:2,ssaa:4,bartlett:3,bartlett:5") : a.aa)) {
        auto v = AntiAlias::parse(s);
        if (!v) return fail(v.error().what(), 2);
        aas.push_back(*v);
    }
    // "draw" in --algos: the exact hidden-line drawing (avis draw) beside the renderers; run by
    // default (no --algos) and otherwise only when listed.
    bool run_draw = a.algos.empty();
    std::string render_algos;
    for (const std::string& n : split_list(a.algos)) {
        if (n == "draw") run_draw = true;
        else render_algos += (render_algos.empty() ? "" : ",") + n;
    }
    auto algo_list = render_algos.empty() ? parse_algorithm_list("zbuffer") : parse_algorithm_list(render_algos);
    if (!algo_list) return fail(algo_list.error().what(), 2);
    std::vector<std::string> algos = a.algos.empty() ? algorithm_names() : std::move(*algo_list);
    if (std::find(algos.begin(), algos.end(), "zbuffer") == algos.end()) algos.insert(algos.begin(), "zbuffer");
    std::vector<std::pair<std::string, ShadowOptions>> shadow_modes;
    auto shadow_error = std::make_shared<std::optional<Error>>();
    for (const std::string& s : split_list(a.shadows.empty() ? "none,volume,object" : a.shadows)) {
        auto m = ShadowOptions::parse(s);
        if (!m) return fail(m.error().what(), 2);
        ShadowOptions so;
        so.method = *m;
        auto f = shadow_factory(so, shadow_error);
        if (!f) {
            if (!a.shadows.empty()) return fail(f.error().what(), 2);
            continue;  // the default, in a build without shadows
        }
        shadow_modes.push_back({s, so});
    }
    if (a.peers && !BenchPeers::available()) return fail("--peers: " + BenchPeers::missing(), 2);
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (ec || !fs::is_directory(a.out)) return fail("--out '" + a.out + "': cannot create the directory", 2);

    // Scenes: --scenes, else generated, then meshes.
    std::vector<BenchScene> scenes;
    for (const std::string& sc : split_list(a.scenes)) {
        const size_t colon = sc.find(':');
        if (colon != std::string::npos && !fs::exists(sc)) {
            char* end = nullptr;
            const long n = std::strtol(sc.c_str() + colon + 1, &end, 10);
            gen::Generated g = n > 0 && n <= 100'000'000 && *end == 0 ? gen::generate(sc.substr(0, colon), int(n), a.seed)
                                                                       : gen::Generated{};
            if (g.name.empty()) return fail("--scenes '" + sc + "': unknown generator or size (KIND:N, e.g. bumpy:100000)", 2);
            scenes.push_back({g.name, "generated", std::move(g.scene)});
            continue;
        }
        auto s = load_input(sc);
        if (!s) return fail(s.error().what());
        scenes.push_back({fs::path(sc).stem().string(), sc, std::move(*s)});
    }
    if (a.scenes.empty()) {
        std::vector<std::pair<std::string, std::vector<int>>> gens =
            a.quick ? std::vector<std::pair<std::string, std::vector<int>>>{{"soup", {100, 1000}}, {"quads", {8, 24}},
                                                                            {"holes", {16, 128}}, {"terrain", {16, 48}}, {"textured", {48}},
                                                                            {"icosphere", {2, 4}}, {"bumpy", {2000}}}
                    : std::vector<std::pair<std::string, std::vector<int>>>{{"soup", {100, 1000, 10000}},
                                                                            {"quads", {8, 32, 96}},
                                                                            {"holes", {16, 256, 2048}},
                                                                            {"terrain", {16, 64, 192}},
                                                                            {"textured", {64}},
                                                                            {"icosphere", {2, 4, 6}},
                                                                            {"sphere", {16, 64}},
                                                                            {"bumpy", {10000, 100000}}};
        for (const auto& [kind, ns] : gens)
            for (int n : ns) {
                gen::Generated g = gen::generate(kind, n, a.seed);
                scenes.push_back({g.name, "generated", std::move(g.scene)});
            }
    }
    std::string data = a.data;
    if (data.empty() && a.scenes.empty()) {  // libcgal-demo's meshes, from the cache (unpacked there once)
        auto dir = cgal_meshes_dir(a.quiet);
        if (dir) data = *dir;
        else std::fprintf(stderr, "avis: warning: %s: generated scenes only\n", dir.error().what().c_str());
    }
    if (!data.empty()) {
        if (!fs::is_directory(data)) return fail("--data '" + data + "': no such directory", 2);
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(data)) {
            const std::string ext = extension(e.path().string());
            if (e.is_regular_file() && (ext == "off" || ext == "obj" || ext == "ply" || ext == "stl")) files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        if (a.quick) {  // three representative meshes when present, else the first three
            std::vector<fs::path> pick;
            for (const char* n : {"fandisk.off", "bunny00.off", "knot1.off"})
                if (fs::exists(fs::path(data) / n)) pick.push_back(fs::path(data) / n);
            for (size_t k = 0; pick.size() < 3 && k < files.size(); ++k)
                if (std::find(pick.begin(), pick.end(), files[k]) == pick.end()) pick.push_back(files[k]);
            files = pick;
        }
        for (const fs::path& p : files) {
            auto s = load_input(p.string());
            if (!s) {
                std::fprintf(stderr, "avis: warning: bench: skipping %s\n", s.error().what().c_str());
                continue;
            }
            if (s->facets.empty() || s->facets.size() > size_t(a.max_facets)) continue;
            scenes.push_back({p.stem().string(), p.string(), std::move(*s)});
        }
    }

    // The matrix. Per scene and size: a reference frame at the first size, each algorithm prepared
    // once, then every aa mode (all modes at the first size, the first mode at the others).
    std::vector<Row> rows;
    RenderOptions base;
    base.shading = ShadingMode::phong;
    base.threads = a.threads;
    for (BenchScene& bs : scenes) {
        compute_vertex_normals(bs.scene);
        const Bounds bounds = bs.scene.bounds();
        if (bs.scene.lights.empty()) {  // one light beside the fitted camera, so that shadows show
            const CameraSpec spec = fit_camera(bounds, sizes[0].first, sizes[0].second, 40, false);
            const Mat4 rot = glm::rotate(Mat4(1.0), glm::radians(35.0), spec.up);
            Light l;
            l.position = spec.target + Vec3(rot * Vec4(spec.eye - spec.target, 0.0)) +
                         spec.up * (0.5 * glm::length(spec.eye - spec.target));
            bs.scene.lights.push_back(l);
        }
        if (!a.quiet) std::fprintf(stderr, "bench: %s (%zu facets)\n", bs.name.c_str(), bs.scene.facets.size());
        std::optional<Frame> ref;
        // The peers at every size first (their rows beside the avis rows), once per scene for Embree's BVH.
        std::vector<std::vector<PeerRun>> peer_runs(sizes.size());
        if (a.peers) {
            BenchPeers peers(bs.scene, a.threads);
            std::vector<std::string> notes;
            for (size_t si = 0; si < sizes.size(); ++si) {
                auto cam = make_camera(fit_camera(bounds, sizes[si].first, sizes[si].second, 40, false), bounds);
                if (!cam) continue;
                std::vector<AntiAlias> modes;
                for (const AntiAlias& aa : aas)
                    if (si == 0 || aa.mode == AAMode::none) modes.push_back(aa);
                peer_runs[si] = peers.run(*cam, modes, notes);
                for (const PeerRun& p : peer_runs[si]) {
                    Row row;
                    row.scene = bs.name, row.source = bs.source, row.algo = p.what, row.aa = p.aa;
                    row.facets = bs.scene.facets.size();
                    row.width = sizes[si].first, row.height = sizes[si].second;
                    row.build_s = p.build_s, row.render_s = p.render_s, row.cpu_s = std::nan("");
                    rows.push_back(row);
                }
            }
            std::sort(notes.begin(), notes.end());
            notes.erase(std::unique(notes.begin(), notes.end()), notes.end());
            for (const std::string& n : notes) std::fprintf(stderr, "avis: warning: bench: %s: %s\n", bs.name.c_str(), n.c_str());
        }
        for (const std::string& algo : algos) {
            Stats st;
            const auto t0 = std::chrono::steady_clock::now();
            auto prepared = prepare_algorithm(algo, bs.scene, a.algo_options, a.threads, st);
            const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (!prepared) {
                std::fprintf(stderr, "avis: warning: bench: %s on %s: %s\n", algo.c_str(), bs.name.c_str(),
                             prepared.error().what().c_str());
                continue;
            }
            for (size_t si = 0; si < sizes.size(); ++si) {
                const CameraSpec spec = fit_camera(bounds, sizes[si].first, sizes[si].second, 40, false);
                auto cam = make_camera(spec, bounds);
                if (!cam) continue;
                const bool all_exact = std::all_of(aas.begin(), aas.end(), [](const AntiAlias& x) { return x.mode == AAMode::exact; });
                if (si == 0 && !ref && !all_exact) {  // (exact modes are compared with nothing)
                    RenderOptions ro = base;
                    ro.aa = AntiAlias{AAMode::ssaa, 8};
                    Stats rs;
                    auto zb = prepare_algorithm("zbuffer", bs.scene, a.algo_options, a.threads, rs);
                    ref = render_samples(bs.scene, *cam, ro, zb->render);
                }
                for (const AntiAlias& aa : aas)
                    for (const auto& [shadow_name, shadow_opt] : shadow_modes) {
                        if (si > 0 && aa.str() != aas.front().str()) continue;  // the first mode at every size
                        if (aa.mode == AAMode::exact && !prepared->exact) continue;  // no exact producer
                        if (aa.mode != AAMode::exact && !prepared->render) continue;  // an exact producer only
                        // A factory per run: the object method's light pass (once per scene and
                        // lights in a render) is paid by every row, as by a render of one view.
                        ShadowFactory shadows = *shadow_factory(shadow_opt, shadow_error);
                        RenderOptions ro = base;
                        ro.aa = aa;
                        ro.shadows = shadows;
                        const double c0 = cpu_now();
                        const auto r0 = std::chrono::steady_clock::now();
                        Frame fr;
                        if (aa.mode == AAMode::exact) {  // core's exact pipeline: the VisibleMap, then its pixels
                            RenderContext sh(bs.scene, *cam, ro.shading);
                            Stats es;
                            if (shadows) sh.set_shadows(shadows(sh, es));
                            fr = std::move(exact_view(prepared->exact, sh, {true, a.threads}, es).frame);
                        } else {
                            fr = render_samples(bs.scene, *cam, ro, prepared->render);
                        }
                        if (*shadow_error) {
                            std::fprintf(stderr, "avis: warning: bench: %s on %s: %s\n", algo.c_str(), bs.name.c_str(),
                                         (*shadow_error)->what().c_str());
                            shadow_error->reset();
                            continue;
                        }
                        Row row;
                        row.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
                        row.cpu_s = cpu_now() - c0;
                        row.scene = bs.name;
                        row.source = bs.source;
                        row.algo = algo;
                        row.aa = aa.str();
                        row.shadows = shadow_name;
                        row.facets = bs.scene.facets.size();
                        row.width = sizes[si].first;
                        row.height = sizes[si].second;
                        row.build_s = build_s;
                        if (si == 0 && ref && shadow_name == "none") {
                            row.err_color = mean_abs(fr.color, ref->color);
                            row.err_alpha = mean_abs(fr.alpha, ref->alpha);
                        }
                        for (const PeerRun& p : peer_runs[si]) {
                            if (p.aa != row.aa) continue;
                            const double ids = ids_agreement(fr.ids, p.ids), alpha = mean_abs(fr.alpha, p.alpha);
                            (p.peer == "embree" ? row.ids_embree : row.ids_llvmpipe) = ids;
                            (p.peer == "embree" ? row.alpha_embree : row.alpha_llvmpipe) = alpha;
                        }
                        rows.push_back(row);
                    }
            }
        }
        // The exact hidden-line drawing (`avis draw`, visible lines) at every size: algorithm
        // "draw", aa "lines".
        for (const auto& [w, h] : sizes) {
            if (!run_draw) break;
            auto cam = make_camera(fit_camera(bounds, w, h, 40, false), bounds);
            if (!cam) continue;
            LineOptions lo;
            lo.threads = a.threads;
            const double c0 = cpu_now();
            const auto r0 = std::chrono::steady_clock::now();
            const LineDrawing d = draw_lines(bs.scene, *cam, lo);
            Row row;
            row.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
            row.cpu_s = cpu_now() - c0;
            row.scene = bs.name;
            row.source = bs.source;
            row.algo = "draw";
            row.aa = "lines";
            row.facets = bs.scene.facets.size();
            row.width = w;
            row.height = h;
            row.strokes = d.strokes.size();
            row.stroke_length = d.visible_length;
            rows.push_back(row);
        }
    }
    // Ratios within this run: each render against the z-buffer's on the same scene, aa and size.
    std::map<std::tuple<std::string, std::string, int, int, std::string>, double> zb_time;
    std::map<std::tuple<std::string, std::string, int, int, std::string>, double> unshadowed;
    std::map<std::tuple<std::string, std::string, int, int, std::string>, double> peer_time;  // key: ..., "embree"/"llvmpipe"
    for (const Row& r : rows) {
        if (r.algo.rfind("embree ", 0) == 0) peer_time[{r.scene, r.aa, r.width, r.height, "embree"}] = r.render_s;
        if (r.algo.rfind("llvmpipe ", 0) == 0) peer_time[{r.scene, r.aa, r.width, r.height, "llvmpipe"}] = r.render_s;
        if (r.algo == "zbuffer") zb_time[{r.scene, r.aa, r.width, r.height, r.shadows}] = r.render_s;
        if (r.shadows == "none") unshadowed[{r.scene, r.aa, r.width, r.height, r.algo}] = r.render_s;
    }
    for (Row& r : rows) {
        auto it = zb_time.find({r.scene, r.aa, r.width, r.height, r.shadows});
        if (it != zb_time.end() && it->second > 0) r.ratio = r.render_s / it->second;
        auto un = unshadowed.find({r.scene, r.aa, r.width, r.height, r.algo});
        if (r.shadows != "none" && un != unshadowed.end() && un->second > 0) r.shadow_ratio = r.render_s / un->second;
        auto pe = peer_time.find({r.scene, r.aa, r.width, r.height, "embree"});
        if (pe != peer_time.end() && pe->second > 0) r.ratio_embree = r.render_s / pe->second;
        auto pl = peer_time.find({r.scene, r.aa, r.width, r.height, "llvmpipe"});
        if (pl != peer_time.end() && pl->second > 0) r.ratio_llvmpipe = r.render_s / pl->second;
    }

    // JSON and CSV.
    Stats j;
    j["machine"] = machine_info();
    j["threads"] = a.threads;
    j["quick"] = a.quick;
    j["peers"] = a.peers;
    j["seed"] = a.seed;
    j["reference"] = "zbuffer at ssaa:8, first size, phong shading, fitted camera (fov 40)";
    j["rows"] = Stats::array();
    std::string csv = "scene,source,facets,algorithm,aa,shadows,width,height,pixels,build_s,render_s,cpu_s,ratio_to_zbuffer,"
                      "ratio_to_no_shadows,error_color,error_alpha" +
                      std::string(a.peers ? ",ratio_to_embree,ratio_to_llvmpipe,ids_agreement_embree,ids_agreement_llvmpipe,"
                                            "alpha_diff_embree,alpha_diff_llvmpipe" : "") + "\n";
    auto opt = [](const std::optional<double>& v) { return v ? csv_num(*v) : std::string(); };
    auto jopt = [](const std::optional<double>& v) { return v && std::isfinite(*v) ? Stats(*v) : Stats(); };
    for (const Row& r : rows) {
        Stats e{{"scene", r.scene},     {"source", r.source},         {"facets", r.facets}, {"algorithm", r.algo},
                {"aa", r.aa},           {"shadows", r.shadows},       {"width", r.width},           {"height", r.height}, {"pixels", (long long)r.width * r.height},
                {"build_s", r.build_s}, {"render_s", r.render_s},     {"cpu_s", r.cpu_s}};
        e["ratio_to_zbuffer"] = std::isfinite(r.ratio) ? Stats(r.ratio) : Stats();
        e["ratio_to_no_shadows"] = std::isfinite(r.shadow_ratio) ? Stats(r.shadow_ratio) : Stats();
        e["error_color"] = r.err_color ? Stats(*r.err_color) : Stats();
        e["error_alpha"] = r.err_alpha ? Stats(*r.err_alpha) : Stats();
        if (r.strokes) e["strokes"] = *r.strokes, e["stroke_length_px"] = *r.stroke_length;
        if (a.peers) {
            e["ratio_to_embree"] = std::isfinite(r.ratio_embree) ? Stats(r.ratio_embree) : Stats();
            e["ratio_to_llvmpipe"] = std::isfinite(r.ratio_llvmpipe) ? Stats(r.ratio_llvmpipe) : Stats();
            e["ids_agreement_embree"] = jopt(r.ids_embree);
            e["ids_agreement_llvmpipe"] = jopt(r.ids_llvmpipe);
            e["alpha_diff_embree"] = jopt(r.alpha_embree);
            e["alpha_diff_llvmpipe"] = jopt(r.alpha_llvmpipe);
        }
        j["rows"].push_back(e);
        csv += r.scene + "," + r.source + "," + std::to_string(r.facets) + "," + r.algo + "," + r.aa + "," + r.shadows + "," +
               std::to_string(r.width) + "," + std::to_string(r.height) + "," + std::to_string((long long)r.width * r.height) +
               "," + csv_num(r.build_s) + "," + csv_num(r.render_s) + "," + csv_num(r.cpu_s) + "," + csv_num(r.ratio) + "," +
               csv_num(r.shadow_ratio) + "," +
               (r.err_color ? csv_num(*r.err_color) : "") + "," + (r.err_alpha ? csv_num(*r.err_alpha) : "") +
               (a.peers ? "," + csv_num(r.ratio_embree) + "," + csv_num(r.ratio_llvmpipe) + "," + opt(r.ids_embree) + "," +
                              opt(r.ids_llvmpipe) + "," + opt(r.alpha_embree) + "," + opt(r.alpha_llvmpipe)
                        : std::string()) +
               "\n";
    }
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    // Plots.
    const std::string first_aa = aas.front().str();
    std::vector<PlotSeries> by_facets, by_pixels, by_error;
    for (const std::string& algo : algos) {
        PlotSeries f{algo, {}, true}, p{algo, {}, true};
        std::map<long long, double> total;  // pixels -> total time over the scenes
        for (const Row& r : rows) {
            if (r.algo != algo || r.aa != first_aa || r.shadows != "none") continue;
            if (r.width == sizes[0].first && r.height == sizes[0].second) f.points.push_back({double(r.facets), r.render_s});
            total[(long long)r.width * r.height] += r.render_s;
        }
        for (auto [px, t] : total) p.points.push_back({double(px), t});
        by_facets.push_back(f);
        by_pixels.push_back(p);
    }
    for (const AntiAlias& aa : aas) {
        PlotSeries s{aa.str(), {}, false};
        for (const Row& r : rows)
            if (r.aa == aa.str() && r.err_color && r.shadows == "none") s.points.push_back({r.render_s, *r.err_color});
        by_error.push_back(s);
    }
    // Log-log least-squares slopes of the two plots, per algorithm (time ~ facets^s, time ~ pixels^s).
    auto slope = [](const std::vector<std::pair<double, double>>& pts) -> Stats {
        double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (auto [x, y] : pts)
            if (x > 0 && y > 0) n += 1, sx += std::log(x), sy += std::log(y), sxx += std::log(x) * std::log(x), sxy += std::log(x) * std::log(y);
        const double d = n * sxx - sx * sx;
        return n >= 2 && d > 0 ? Stats((n * sxy - sx * sy) / d) : Stats();
    };
    j["slopes"] = Stats::object();
    for (size_t k = 0; k < algos.size(); ++k) {
        std::vector<std::pair<double, double>> f, p;
        for (const auto& q : by_facets[k].points) f.push_back({q.first, q.second});
        for (const auto& q : by_pixels[k].points) p.push_back({q.first, q.second});
        j["slopes"][algos[k]] = {{"aa", first_aa}, {"time_vs_facets", slope(f)}, {"time_vs_pixels", slope(p)}};
    }
    const std::string size0 = std::to_string(sizes[0].first) + "x" + std::to_string(sizes[0].second);
    const std::vector<std::pair<std::string, std::string>> files = {
        {"bench.json", j.dump(2) + "\n"},
        {"bench.csv", csv},
        {"time_vs_facets.svg", svg_plot({"render time against facets (" + first_aa + ", " + size0 + ")", "facets", "seconds"}, by_facets)},
        {"time_vs_pixels.svg", svg_plot({"render time against pixels (" + first_aa + ", sum over scenes)", "pixels", "seconds"}, by_pixels)},
        {"error_vs_time.svg", svg_plot({"error against time per antialiasing mode (" + size0 + ")", "render seconds",
                                        "mean |colour - reference|"}, by_error)}};
    for (const auto& [name, bytes] : files) {
        const Status s = write_file_atomic((fs::path(a.out) / name).string(), bytes);
        if (!s) return fail(s.error().what());
    }
    std::printf("bench: %zu scenes, %zu algorithms, %zu aa modes, %zu shadow modes, %zu sizes: %zu runs in %.1f s -> %s/{bench.json,bench.csv,*.svg}\n",
                scenes.size(), algos.size(), aas.size(), shadow_modes.size(), sizes.size(), rows.size(), j["seconds"].get<double>(), a.out.c_str());
    return 0;
}

}  // namespace avis::cli
