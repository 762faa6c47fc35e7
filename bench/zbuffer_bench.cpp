// zbuffer_bench MESH [WxH] [--aa MODE] [--repeat N] [--threads N]: renders MESH with the
// z-buffer at the fitted camera and prints JSON: machine and build, scene counts, pixels, and
// the time of each phase (best of N runs).
#include "machine.hpp"

#include "core/io/io.hpp"
#include "core/render.hpp"
#include "core/zbuffer.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

using namespace avis;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: zbuffer_bench MESH [WxH] [--aa none|ssaa:N|bartlett:N] [--repeat N] [--threads N]\n");
        return 2;
    }
    const std::string path = argv[1];
    int W = 1024, H = 1024, repeat = 3, threads = 0;
    std::string aa = "none";
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--aa" && i + 1 < argc) aa = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
        else if (std::sscanf(a.c_str(), "%dx%d", &W, &H) != 2 || W <= 0 || H <= 0) {
            std::fprintf(stderr, "zbuffer_bench: bad argument '%s'\n", a.c_str());
            return 2;
        }
    }
    auto t0 = std::chrono::steady_clock::now();
    auto scene = load_input(path);
    if (!scene) {
        std::fprintf(stderr, "zbuffer_bench: %s\n", scene.error().what().c_str());
        return 1;
    }
    const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    compute_vertex_normals(*scene);
    auto mode = AntiAlias::parse(aa);
    if (!mode) {
        std::fprintf(stderr, "zbuffer_bench: %s\n", mode.error().what().c_str());
        return 2;
    }
    const Camera cam = *make_camera(fit_camera(scene->bounds(), W, H, 40, false), scene->bounds());
    RenderOptions opt;
    opt.aa = *mode;
    opt.threads = threads;
    nlohmann::ordered_json best;
    double best_total = 1e300;
    for (int r = 0; r < repeat; ++r) {
        const auto t = std::chrono::steady_clock::now();
        Frame f = render_samples(*scene, cam, opt, [&](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, threads); });
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        if (total < best_total) {
            best_total = total;
            best = f.stats["time"];
            best["render_total"] = total;
        }
    }
    nlohmann::ordered_json out = bench::run_header("zbuffer");
    out["threads"] = threads;
    out["mesh"] = path;
    out["facets"] = scene->facets.size();
    out["size"] = {W, H};
    out["pixels"] = (long long)W * H;
    out["aa"] = opt.aa.str();
    out["repeat"] = repeat;
    out["load_seconds"] = load;
    out["best_time"] = best;
    std::cout << out.dump(2) << "\n";
    return 0;
}
