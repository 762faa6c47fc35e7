// zbuffer_bench MESH|gen:KIND:N [WxH] [--aa MODE] [--shading flat|gouraud|phong] [--eye X,Y,Z --target X,Y,Z
//               --up X,Y,Z --fov DEG] [--repeat N] [--threads N]: renders MESH with the z-buffer (at the
// fitted camera unless --eye is given) and prints JSON: machine and build, scene counts, pixels,
// the time of each phase (best of N runs) and the peak resident memory of the process.
#include "core/memory.hpp"
#include "machine.hpp"
#include "scene_arg.hpp"

#include "core/generators.hpp"
#include "core/io/io.hpp"
#include "core/render.hpp"
#include "core/zbuffer.hpp"

#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <iostream>
#include <string>

using namespace avis;

int main(int argc, char** argv) {
    avis::reuse_freed_memory();
    if (argc < 2) {
        std::fprintf(stderr, "usage: zbuffer_bench MESH|gen:KIND:N [WxH] [--aa none|ssaa:N|bartlett:N] [--shading flat|gouraud|phong] "
                             "[--eye X,Y,Z --target X,Y,Z --up X,Y,Z --fov DEG] [--repeat N] [--threads N]\n");
        return 2;
    }
    const std::string path = argv[1];
    int W = 1024, H = 1024, repeat = 3, threads = 0;
    std::string aa = "none", shading = "phong";
    CameraSpec spec;
    bool have_eye = false, have_target = false;
    auto vec = [](const char* s, Vec3& v) { return std::sscanf(s, "%lf,%lf,%lf", &v.x, &v.y, &v.z) == 3; };
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        bool ok = true;
        if (a == "--aa" && more) aa = argv[++i];
        else if (a == "--shading" && more) shading = argv[++i];
        else if (a == "--eye" && more) ok = vec(argv[++i], spec.eye), have_eye = true;
        else if (a == "--target" && more) ok = vec(argv[++i], spec.target), have_target = true;
        else if (a == "--up" && more) ok = vec(argv[++i], spec.up);
        else if (a == "--fov" && more) ok = std::sscanf(argv[++i], "%lf", &spec.fov_deg) == 1 && spec.fov_deg > 0 && spec.fov_deg < 180;
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
        else if (std::sscanf(a.c_str(), "%dx%d", &W, &H) != 2 || W <= 0 || H <= 0) {
            ok = false;
        }
        if (!ok) {
            std::fprintf(stderr, "zbuffer_bench: bad argument '%s'\n", a.c_str());
            return 2;
        }
    }
    if (shading != "flat" && shading != "gouraud" && shading != "phong") {
        std::fprintf(stderr, "zbuffer_bench: --shading '%s': expected flat, gouraud or phong\n", shading.c_str());
        return 2;
    }
    auto t0 = std::chrono::steady_clock::now();
    Result<Scene> scene = bench::scene_arg(path);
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
    const Bounds bounds = scene->bounds();
    auto camera = bench::camera_arg(bounds, spec, have_eye, have_target, W, H);
    if (!camera) {
        std::fprintf(stderr, "zbuffer_bench: %s\n", camera.error().what().c_str());
        return 2;
    }
    const Camera cam = *camera;
    RenderOptions opt;
    opt.shading = shading == "flat" ? ShadingMode::flat : shading == "gouraud" ? ShadingMode::gouraud : ShadingMode::phong;
    opt.aa = *mode;
    opt.threads = threads;
    nlohmann::ordered_json best;
    double best_total = 1e300, best_cpu = 1e300;
    for (int r = 0; r < repeat; ++r) {
        const auto t = std::chrono::steady_clock::now();
        timespec c0{}, c1{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
        Frame f = render_samples(*scene, cam, opt, [&](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, threads); });
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
        best_cpu = std::min(best_cpu, double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec));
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
    out["shading"] = shading;
    out["repeat"] = repeat;
    out["load_seconds"] = load;
    best["render_cpu_best"] = best_cpu;  // the least process CPU time of one render
    out["best_time"] = best;
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    out["peak_rss_mib"] = double(ru.ru_maxrss) / 1024.0;
    std::cout << out.dump(2) << "\n";
    return 0;
}
