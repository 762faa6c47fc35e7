// exact_bench MESH [WxH] [--order depth|bsp] [--shading flat|gouraud|phong] [--repeat N] [--threads N]:
// times exact area coverage (core/exact/coverage.hpp, Catmull 1978 per pixel) on MESH at the fitted
// camera and prints JSON: projection, front-to-back order, accumulation, VisibleMap assembly, the
// box-filter resolve, with the accumulator's counts. `--order depth` sorts the projected facets by
// their nearest vertex (a correct front-to-back order only for scenes without overlapping depth
// ranges: a timing proxy); `--order bsp` is `avis render --algo bsp --aa exact`'s producer,
// bsp_exact_map (the BSP's front-to-back walk with subtree culling, projection and accumulation in
// "visibility", then "finish"; the tree is built once, outside best_time).
#include "machine.hpp"

#include "core/exact/coverage.hpp"
#include "core/exact/exact_render.hpp"
#include "core/io/io.hpp"
#include "core/samples.hpp"
#include "bsp/bsp.hpp"

#include <algorithm>
#include <chrono>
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
    if (argc < 2) {
        std::fprintf(stderr, "usage: exact_bench MESH [WxH] [--order depth|bsp] [--shading flat|gouraud|phong] "
                             "[--repeat N] [--threads N]\n");
        return 2;
    }
    const std::string path = argv[1];
    int W = 1024, H = 1024, repeat = 3, threads = 0;
    std::string order = "depth", shading = "flat";
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--order" && i + 1 < argc) order = argv[++i];
        else if (a == "--shading" && i + 1 < argc) shading = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
        else if (std::sscanf(a.c_str(), "%dx%d", &W, &H) != 2 || W <= 0 || H <= 0) {
            std::fprintf(stderr, "exact_bench: bad argument '%s'\n", a.c_str());
            return 2;
        }
    }
    auto scene = load_input(path);
    if (!scene) {
        std::fprintf(stderr, "exact_bench: %s\n", scene.error().what().c_str());
        return 1;
    }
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
    nlohmann::ordered_json best;
    double best_total = 1e300;
    for (int r = 0; r < repeat; ++r) {
        nlohmann::ordered_json t;
        const auto t0 = std::chrono::steady_clock::now();
        Shader shader(*scene, cam, mode);
        std::vector<ScreenFacet> frags;
        auto tp = std::chrono::steady_clock::now();
        if (order == "depth") {
            ProjectedScene proj = project_scene(shader);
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
            for (const ScreenFacet& f : frags) acc.add(f, shader.material(f.facet).transparent());
            t["accumulate"] = since(tp);
            acc.stats().write(s);
            tp = std::chrono::steady_clock::now();
            map = acc.finish();
            t["finish"] = since(tp);
        }
        else {
            Stats st;
            map = bsp_exact_map(*tree, shader, st);
            t["visibility"] = st["time"]["visibility"];
            t["finish"] = st["time"]["finish"];
            t["fragments_visited"] = st["fragments_visited"];
            t["subtrees_culled"] = st["subtrees_culled"];
            s = st["coverage"];
        }
        tp = std::chrono::steady_clock::now();
        Frame fr = render_exact(map, shader, threads);
        t["resolve"] = since(tp);
        const double total = since(t0);
        t["total"] = total;
        t["coverage"] = s;
        t["regions"] = map.regions.size();
        t["points"] = map.points.size();
        if (total < best_total) best_total = total, best = t;
    }
    nlohmann::ordered_json out;
    out["benchmark"] = "exact";
    out["machine"] = bench::machine();
    out["mesh"] = path;
    out["facets"] = scene->facets.size();
    out["size"] = {W, H};
    out["order"] = order;
    out["shading"] = shading;
    out["repeat"] = repeat;
    if (order == "bsp") out["bsp_build_seconds"] = bsp_build;  // once per scene, not in best_time
    out["best_time"] = best;
    std::cout << out.dump(2) << "\n";
    return 0;
}
