// exact_bench MESH|--gen KIND:N [WxH] [--order depth|bsp|tiles] [--cull|--cull-both] [--shading flat|gouraud|phong]
//             [--repeat N (0: no run)] [--threads N] [--write-off PATH]:
// times exact area coverage (core/exact/coverage.hpp, Catmull 1978 per pixel) on MESH at the fitted
// camera and prints JSON: projection, front-to-back order, accumulation, VisibleMap assembly, the
// box-filter resolve, with the accumulator's counts. `--order depth` sorts the projected facets by
// their nearest vertex (a correct front-to-back order only for scenes without overlapping depth
// ranges: a timing proxy); `--order bsp` is `avis render --algo bsp --aa exact`'s producer,
// bsp_exact_map (the BSP's front-to-back walk with subtree culling, projection and accumulation in
// "visibility", then "finish"; the tree is built once, outside best_time); `--order tiles` is
// `--algo tiles`'s producer, tiles_exact_map (bsp/tiles.hpp: "project", "bin", "visibility" with
// its "merge"; --threads applies to it and to the resolve). `--gen KIND:N` renders a
// generated scene (core/generators.hpp, e.g. bumpy:1000000, a closed bumpy sphere of 1M facets)
// instead of a file, `--write-off` writes the scene loaded or generated (for other programs), and
// `--cull` lets bsp_exact_map skip the back faces of closed objects (core/backface.hpp; the closed
// objects are found once, timed as "closed_objects_seconds", outside best_time); `--cull-both`
// alternates runs without and with culling (best_time, best_time_culled). "cpu" is the process's
// CPU time of a run, steadier than wall time on a shared machine.
#include "core/memory.hpp"
#include "machine.hpp"

#include "core/backface.hpp"
#include "core/exact/coverage.hpp"
#include "core/generators.hpp"
#include "core/exact/exact_render.hpp"
#include "core/io/io.hpp"
#include "core/samples.hpp"
#include "bsp/bsp.hpp"
#include "bsp/tiles.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <string>

using namespace avis;

namespace {
double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

int main(int argc, char** argv) {
    avis::reuse_freed_memory();
    if (argc < 2) {
        std::fprintf(stderr, "usage: exact_bench MESH|--gen KIND:N [WxH] [--order depth|bsp|tiles] [--cull|--cull-both] "
                             "[--shading flat|gouraud|phong] [--repeat N] [--threads N] [--write-off PATH]\n");
        return 2;
    }
    std::string path;
    int W = 1024, H = 1024, repeat = 3, threads = 0;
    std::string order = "depth", shading = "flat", gen_spec, write_path;
    bool cull = false, both = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (i == 1 && a.rfind("--", 0) != 0) path = a;
        else if (a == "--gen" && i + 1 < argc) gen_spec = argv[++i];
        else if (a == "--write-off" && i + 1 < argc) write_path = argv[++i];
        else if (a == "--cull") cull = true;
        else if (a == "--cull-both") cull = both = true;
        else if (a == "--order" && i + 1 < argc) order = argv[++i];
        else if (a == "--shading" && i + 1 < argc) shading = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(0, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
        else if (std::sscanf(a.c_str(), "%dx%d", &W, &H) != 2 || W <= 0 || H <= 0) {
            std::fprintf(stderr, "exact_bench: bad argument '%s'\n", a.c_str());
            return 2;
        }
    }
    if (path.empty() == gen_spec.empty()) {
        std::fprintf(stderr, "exact_bench: give a MESH or --gen KIND:N\n");
        return 2;
    }
    Result<Scene> scene = Error{};
    if (!gen_spec.empty()) {
        const size_t colon = gen_spec.find(':');
        const int n = colon == std::string::npos ? 0 : std::atoi(gen_spec.c_str() + colon + 1);
        gen::Generated g = gen::generate(gen_spec.substr(0, colon), n);
        if (g.name.empty() || n <= 0) {
            std::fprintf(stderr, "exact_bench: --gen '%s': unknown generator or size\n", gen_spec.c_str());
            return 2;
        }
        scene = std::move(g.scene);
        path = g.name;
    } else {
        scene = load_input(path);
    }
    if (!scene) {
        std::fprintf(stderr, "exact_bench: %s\n", scene.error().what().c_str());
        return 1;
    }
    if (!write_path.empty()) {
        if (const Status st = write_off(*scene, write_path); !st) {
            std::fprintf(stderr, "exact_bench: %s\n", st.error().what().c_str());
            return 1;
        }
    }
    if (repeat == 0) return 0;  // --repeat 0: only load or generate (and write)
    compute_vertex_normals(*scene);
    const Camera cam = *make_camera(fit_camera(scene->bounds(), W, H, 40, false), scene->bounds());
    const ShadingMode mode = shading == "phong" ? ShadingMode::phong
                             : shading == "gouraud" ? ShadingMode::gouraud : ShadingMode::flat;
    Result<BspTree> tree = Error{};
    double bsp_build = 0;
    if (order == "bsp") {
        const auto tb = std::chrono::steady_clock::now();
        tree = build_bsp(*scene);
        bsp_build = since(tb);
        if (!tree) {
            std::fprintf(stderr, "exact_bench: %s\n", tree.error().what().c_str());
            return 1;
        }
    }
    ClosedObjects closed;
    double closed_seconds = 0;
    if (cull) {
        const auto tc = std::chrono::steady_clock::now();
        closed = find_closed_objects(*scene);
        closed_seconds = since(tc);
    }
    // One timed run; `use_cull`: bsp_exact_map skips back faces. `--cull-both` alternates without and
    // with culling in each repeat (one process, one tree: the ratio of the two is the measurement).
    auto run_once = [&](bool use_cull) {
        nlohmann::ordered_json t;
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        RenderContext ctx(*scene, cam, mode);
        std::vector<ScreenFacet> frags;
        auto tp = std::chrono::steady_clock::now();
        if (order == "depth") {
            ProjectedScene proj = project_scene(ctx);
            t["project"] = since(tp);
            tp = std::chrono::steady_clock::now();
            std::vector<std::pair<double, int>> key;
            for (int f : proj.opaque) {
                double z = 1e300;
                for (const ScreenRing& ring : proj.facets[f].rings)
                    for (const ScreenVertex& v : ring) z = std::min(z, v.p.z);
                key.push_back({z, f});
            }
            std::sort(key.begin(), key.end());
            for (auto& [z, f] : key) frags.push_back(std::move(proj.facets[f]));
            t["order"] = since(tp);
        }
        VisibleMap map;
        Stats s;
        if (order == "depth") {
            tp = std::chrono::steady_clock::now();
            CoverageAccumulator acc(W, H);
            for (const ScreenFacet& f : frags) acc.add(f, ctx.material(f.facet).transparent());
            t["accumulate"] = since(tp);
            acc.stats().write(s);
            tp = std::chrono::steady_clock::now();
            map = acc.finish();
            t["finish"] = since(tp);
        }
        else if (order == "tiles") {
            Stats st;
            TilesOptions to;
            to.threads = threads;
            map = tiles_exact_map(ctx, st, to, use_cull ? &closed : nullptr);
            for (const char* k : {"project", "bin", "visibility", "merge", "back_faces"})
                if (st["time"].contains(k)) t[k] = st["time"][k];
            for (const char* k : {"window_facets", "pairs_tested_exactly", "constraints", "windows_split_dense",
                                  "windows_subdivided", "windows_local_bsp", "back_faces_culled"})
                if (st.contains(k)) t[k] = st[k];
            s = st["coverage"];
        }
        else {
            Stats st;
            map = bsp_exact_map(*tree, ctx, st, use_cull ? &closed : nullptr);
            t["visibility"] = st["time"]["visibility"];
            t["finish"] = st["time"]["finish"];
            t["fragments_visited"] = st["fragments_visited"];
            t["subtrees_culled"] = st["subtrees_culled"];
            if (use_cull) {
                t["back_faces"] = st["time"]["back_faces"];
                t["back_faces_culled"] = st["back_faces_culled"];
            }
            s = st["coverage"];
        }
        tp = std::chrono::steady_clock::now();
        Frame fr = render_exact(map, ctx, threads);
        t["resolve"] = since(tp);
        const double total = since(t0);
        t["total"] = total;
        t["cpu"] = double(std::clock() - c0) / CLOCKS_PER_SEC;  // process CPU seconds (a loaded machine)
        t["coverage"] = s;
        t["regions"] = map.regions.size();
        t["points"] = map.points.size();
        return t;
    };
    nlohmann::ordered_json best, best_culled;
    double best_total = 1e300, best_culled_total = 1e300;
    for (int r = 0; r < repeat; ++r) {
        if (!cull || both) {
            nlohmann::ordered_json t = run_once(false);
            if (t["total"].get<double>() < best_total) best_total = t["total"].get<double>(), best = t;
        }
        if (cull) {
            nlohmann::ordered_json t = run_once(true);
            if (t["total"].get<double>() < best_culled_total) best_culled_total = t["total"].get<double>(), best_culled = t;
        }
    }
    nlohmann::ordered_json out = bench::run_header("exact");
    out["mesh"] = path;
    out["facets"] = scene->facets.size();
    out["size"] = {W, H};
    out["order"] = order;
    out["shading"] = shading;
    out["repeat"] = repeat;
    if (order == "bsp") out["bsp_build_seconds"] = bsp_build;  // once per scene, not in best_time
    out["cull"] = cull;
    if (cull) {
        out["closed_objects_seconds"] = closed_seconds;  // once per scene, not in best_time
        out["closed_objects"] = closed.items.size();
    }
    if (!cull || both) out["best_time"] = best;
    if (cull) out[both ? "best_time_culled" : "best_time"] = best_culled;
    out["peak_rss_mib"] = bench::peak_rss_mib();  // the whole process: scene, tree or tiles, maps
    std::cout << out.dump(2) << "\n";
    return 0;
}
