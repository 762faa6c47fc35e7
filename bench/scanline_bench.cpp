// Scanline benchmark: the scanline algorithm (span coherence, and the one-line z-buffer
// variant) timed against the z-buffer and, when avis_bsp is built, the BSP painter, as facets and
// resolution grow: on the libcgal demo meshes, on tori of growing size, and on scenes of large
// concave facets with many holes piercing each other, where span coherence should win. Every
// algorithm renders the same RenderContext at one sample per pixel; times are the best of --repeat runs;
// ratios (time / z-buffer time) are within this one run. Prints JSON; --csv FILE adds a table.
//
//   scanline_bench [--meshes DIR] [--sizes 256,512,1024] [--repeat N] [--threads N] [--csv FILE] [--quick]
//                  [--only SCENE_SUBSTRING] [--no-bsp]
// The BSP painter is skipped at larger sizes of a scene once one of its renders took over 20 s.
#include "core/memory.hpp"
#include "bench_common.hpp"

#include "core/generators.hpp"
#include "core/zbuffer.hpp"
#include "scanline/scanline.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using namespace avis;
using namespace avis::bench;

namespace {

// `layers` large square facets, each with g x g square holes (a concave facet with many rings),
// on tilted planes that pierce each other.
Scene holes_scene(int layers, int g) {
    Scene s;
    for (int l = 0; l < layers; ++l) {
        Facet f;
        f.id = l;
        const double a = 0.02 * (l % 2 ? 1 : -1), b = 0.015 * (l % 3 - 1), c = -0.5 * l;
        auto P = [&](double x, double y) { return Vec3(x, y, a * x + b * y + c); };
        const double o = 0.37 * l;  // offset the hole grids so layers show through each other
        f.rings.push_back({P(-10, -10), P(10, -10), P(10, 10), P(-10, 10)});
        const double cell = 20.0 / g;
        for (int i = 0; i < g; ++i)
            for (int j = 0; j < g; ++j) {
                const double x = -10 + (i + 0.2) * cell + o * cell * 0.1, y = -10 + (j + 0.2) * cell;
                const double w = 0.55 * cell;
                f.rings.push_back({P(x, y), P(x, y + w), P(x + w, y + w), P(x + w, y)});
            }
        s.facets.push_back(std::move(f));
    }
    return s;
}

struct Row {
    std::string scene, algo;
    size_t facets;
    int size;
    double total, visibility, cpu, ratio_total, ratio_visibility, ratio_cpu;
};

}  // namespace

int main(int argc, char** argv) {
    avis::reuse_freed_memory();
    CommonArgs args;
    std::vector<int> sizes{256, 512, 1024};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
        if (args.take(a, next)) continue;
        if (a == "--sizes") {
            sizes = parse_list(next());
        } else {
            std::fprintf(stderr, "usage: scanline_bench [--meshes DIR] [--sizes 256,512] [--repeat N] [--threads N] "
                                 "[--csv FILE] [--quick]\n");
            return 2;
        }
    }
    if (args.quick) sizes = {256}, args.repeat = 1;
    const bool quick = args.quick;
    const int repeat = args.repeat, threads = args.threads;

    // The scenes: (name, scene).
    std::vector<std::pair<std::string, Scene>> scenes;
    for (int g : quick ? std::vector<int>{10, 40} : std::vector<int>{10, 40, 100})
        scenes.emplace_back("holes_4x" + std::to_string(g * g), holes_scene(4, g));
    if (!quick) scenes.emplace_back("holes_12x1600", holes_scene(12, 40));
    for (int n : quick ? std::vector<int>{32} : std::vector<int>{32, 64, 128, 256})
        scenes.emplace_back("torus_" + std::to_string(2 * n * n / 2), gen::torus(n, n / 2));
    for (const char* m : {"bunny00.off", "armadillo.off", "ChineseDragon-10kv.off", "elephant.off"}) {
        if (quick && std::string(m) != "bunny00.off") continue;
        if (auto s = load_mesh("scanline_bench", args, m)) scenes.emplace_back(m, std::move(*s));
    }

    nlohmann::ordered_json out = header("scanline", args, argc, argv);
    out["shading"] = "phong";
    std::vector<Row> rows;
    for (auto& [name, scene] : scenes) {
        if (!args.only.empty() && name.find(args.only) == std::string::npos) continue;
        compute_vertex_normals(scene);
        std::vector<Algo> algos{
            {"zbuffer", [&](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, threads); }},
            {"scanline", [&](const RenderContext& s, Stats& st) { return render_scanline(s, st, ScanlineMode::span, threads); }},
            {"scanline-zbuf",
             [&](const RenderContext& s, Stats& st) { return render_scanline(s, st, ScanlineMode::zbuf, threads); }},
        };
        nlohmann::ordered_json sj;
        sj["scene"] = name;
        sj["facets"] = scene.facets.size();
        add_bsp(scene, args, sj, algos);  // the BSP tree is view independent: built once, timed apart
        bool slow_bsp = false;
        for (int size : sizes) {
            const Camera cam = *make_camera(fit_camera(scene.bounds(), size, size, 40, false), scene.bounds());
            RenderContext ctx(scene, cam, ShadingMode::phong);
            nlohmann::ordered_json rj;
            rj["size"] = size;
            double z_total = 0, z_vis = 0, z_cpu = 0;
            for (const Algo& a : algos) {
                if (a.name == "bsp" && slow_bsp) continue;
                double best = 1e300, vis = 0, cpu = 1e300;
                Stats keep;
                for (int r = 0; r < repeat; ++r) {
                    Stats st;
                    const auto t = Clock::now();
                    const double c0 = cpu_now();
                    const SampleImage img = a.render(ctx, st);
                    const double total = since(t);
                    cpu = std::min(cpu, cpu_now() - c0);
                    if (a.name == "bsp" && total > 20) r = repeat;  // one slow run is enough
                    if (total < best) {
                        best = total;
                        vis = st["time"].contains("visibility") ? st["time"]["visibility"].get<double>() : total;
                        keep = st;
                    }
                }
                if (a.name == "zbuffer") z_total = best, z_vis = vis, z_cpu = cpu;
                if (a.name == "bsp" && best > 20) slow_bsp = true;
                nlohmann::ordered_json aj;
                aj["total_seconds"] = best;
                aj["visibility_seconds"] = vis;
                aj["ratio_total"] = best / z_total;
                aj["ratio_visibility"] = vis / z_vis;
                aj["cpu_seconds"] = cpu;
                aj["ratio_cpu"] = cpu / z_cpu;
                aj["time"] = keep["time"];
                if (keep.contains("scanline")) aj["scanline"] = keep["scanline"];
                rj[a.name] = aj;
                rows.push_back({name, a.name, scene.facets.size(), size, best, vis, cpu, best / z_total, vis / z_vis, cpu / z_cpu});
                std::fprintf(stderr, "%-24s %5d %-14s total %8.4f s (x%.2f)  visibility %8.4f s (x%.2f)  cpu %8.4f s (x%.2f)\n",
                             name.c_str(), size, a.name.c_str(), best, best / z_total, vis, vis / z_vis, cpu, cpu / z_cpu);
            }
            sj["runs"].push_back(rj);
        }
        out["scenes"].push_back(sj);
    }
    std::cout << out.dump(2) << "\n";
    if (!args.csv.empty()) {
        std::ofstream f(args.csv);
        f << "scene,facets,size,algorithm,total_seconds,visibility_seconds,cpu_seconds,ratio_total,ratio_visibility,"
             "ratio_cpu\n";
        for (const Row& r : rows)
            f << r.scene << "," << r.facets << "," << r.size << "," << r.algo << "," << r.total << "," << r.visibility
              << "," << r.cpu << "," << r.ratio_total << "," << r.ratio_visibility << "," << r.ratio_cpu << "\n";
    }
    return 0;
}
