// peers_bench MESH|gen:KIND:N [WxH] [--eye X,Y,Z --target X,Y,Z --up X,Y,Z --fov DEG] [--ns 2,4] [--frames N]
//             [--repeat N] [--threads N] [--no-exact]:
// avis against its peers (bench/peers) on one scene and camera, flat shading, and prints JSON:
// - avis: the exact coverage (`--algo bsp --aa exact`: the BSP built once, then the view:
//   bsp_exact_map + render_exact; `--algo tiles --aa exact`, the default: tiles_exact_map +
//   render_exact, no preprocessing), the z-buffer at 1 spp and at ssaa:n for every n of --ns;
// - Embree 3: the BVH build once, then per n (1 and --ns) the n x n coverage rays and the centre ids;
// - llvmpipe (OSMesa, GL 3.3 core): the VBO upload once, then the 1-spp colour + id frame and the MSAA
//   coverage frame at the largest sample count it offers (at most 16), over warm frames.
// Every row has its time (best of --repeat, warm frames for GL) and the process CPU time of that run
// (per frame for GL, llvmpipe's threads included), its ids agreement (fraction of pixel
// centres with the facet id of avis's z-buffer at 1 spp) and its alpha agreement (mean |alpha
// difference| against avis's exact coverage); `comparisons` pairs avis's modes with the peers'.
// MESH is a mesh or scene file, or gen:KIND:N a generated scene of core/generators.hpp (e.g.
// gen:icosphere:5, a closed sphere of 20 * 4^5 triangles).
// The camera is avis's (core/camera.hpp): the flags as for `avis render`, else fitted (fov 40).
// --threads applies to avis, Embree and llvmpipe alike (LP_NUM_THREADS); default 1.
// --no-exact skips avis's exact coverage (the BSP build of a large mesh takes long): the alpha
// reference is then avis's z-buffer at 1 spp.
#include "core/memory.hpp"
#include "machine.hpp"
#include "peers/peers.hpp"
#include "scene_arg.hpp"

#include "bsp/bsp.hpp"
#include "bsp/tiles.hpp"
#include "core/exact/exact_render.hpp"
#include "core/generators.hpp"
#include "core/io/io.hpp"
#include "core/render.hpp"
#include "core/zbuffer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

using namespace avis;

namespace {

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

bool parse_vec(const char* s, Vec3& v) { return std::sscanf(s, "%lf,%lf,%lf", &v.x, &v.y, &v.z) == 3; }

nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

struct Row {
    std::string renderer, mode;
    double seconds = 0, cpu_seconds = std::nan(""), build_seconds = std::nan("");
    double ids = std::nan(""), alpha = std::nan("");
    nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

}  // namespace

int main(int argc, char** argv) {
    avis::reuse_freed_memory();
    const char* usage = "usage: peers_bench MESH|gen:KIND:N [WxH] [--eye X,Y,Z --target X,Y,Z --up X,Y,Z --fov DEG] [--ns 2,4] "
                        "[--frames N] [--repeat N] [--threads N] [--no-exact]\n";
    if (argc < 2) {
        std::fputs(usage, stderr);
        return 2;
    }
    const std::string path = argv[1];
    int W = 1024, H = 1024, repeat = 3, threads = 1, frames = 5;
    std::vector<int> ns = {2, 4};
    CameraSpec spec;
    bool have_eye = false, have_target = false, no_exact = false;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        bool ok = true;
        if (a == "--eye" && more) ok = parse_vec(argv[++i], spec.eye), have_eye = true;
        else if (a == "--target" && more) ok = parse_vec(argv[++i], spec.target), have_target = true;
        else if (a == "--up" && more) ok = parse_vec(argv[++i], spec.up);
        else if (a == "--fov" && more) ok = std::sscanf(argv[++i], "%lf", &spec.fov_deg) == 1 && spec.fov_deg > 0 && spec.fov_deg < 180;
        else if (a == "--ns" && more) {
            ns.clear();
            std::stringstream ss(argv[++i]);
            for (std::string t; std::getline(ss, t, ',');) ns.push_back(std::atoi(t.c_str()));
            ok = !ns.empty() && std::all_of(ns.begin(), ns.end(), [](int n) { return n >= 1 && n <= 16; });
        }
        else if (a == "--frames" && more) ok = (frames = std::atoi(argv[++i])) >= 1;
        else if (a == "--repeat" && more) ok = (repeat = std::atoi(argv[++i])) >= 1;
        else if (a == "--threads" && more) ok = (threads = std::atoi(argv[++i])) >= 0;
        else if (a == "--no-exact") no_exact = true;
        else ok = std::sscanf(a.c_str(), "%dx%d", &W, &H) == 2 && W > 0 && H > 0;
        if (!ok) {
            std::fprintf(stderr, "peers_bench: bad argument '%s'\n%s", a.c_str(), usage);
            return 2;
        }
    }
    Result<Scene> scene = bench::scene_arg(path);
    if (!scene) {
        std::fprintf(stderr, "peers_bench: %s\n", scene.error().what().c_str());
        return 1;
    }
    const Bounds bounds = scene->bounds();
    auto cam = bench::camera_arg(bounds, spec, have_eye, have_target, W, H);
    if (!cam) {
        std::fprintf(stderr, "peers_bench: %s\n", cam.error().what().c_str());
        return 2;
    }
    std::vector<Row> rows;

    // avis: the exact coverage through the BSP (the tree once), then the z-buffer at 1 spp and ssaa:n.
    Frame exact, zb1, tiles_frame;
    if (!no_exact) {
        const auto tb = std::chrono::steady_clock::now();
        auto tree = build_bsp(*scene);
        const double build = since(tb);
        if (!tree) {
            std::fprintf(stderr, "peers_bench: %s\n", tree.error().what().c_str());
            return 1;
        }
        Row r{"avis", "exact (bsp)"};
        r.build_seconds = build;
        r.seconds = 1e300;
        for (int k = 0; k < repeat; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            const double c0 = peers::cpu_now();
            RenderContext ctx(*scene, *cam, ShadingMode::flat);
            Stats st;
            VisibleMap map = bsp_exact_map(*tree, ctx, st);
            Frame fr = render_exact(map, ctx, threads);
            const double wall = since(t0), cpu = peers::cpu_now() - c0;
            if (wall < r.seconds) r.seconds = wall, r.cpu_seconds = cpu;
            if (k == 0) exact = std::move(fr), r.extra["regions"] = map.regions.size();
        }
        rows.push_back(r);
    }
    if (!no_exact) {
        Row r{"avis", "exact (tiles)"};
        r.seconds = 1e300;
        for (int k = 0; k < repeat; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            const double c0 = peers::cpu_now();
            RenderContext ctx(*scene, *cam, ShadingMode::flat);
            Stats st;
            TilesOptions to;
            to.threads = threads;
            VisibleMap map = tiles_exact_map(ctx, st, to);
            Frame fr = render_exact(map, ctx, threads);
            const double wall = since(t0), cpu = peers::cpu_now() - c0;
            if (wall < r.seconds) r.seconds = wall, r.cpu_seconds = cpu;
            if (k == 0) r.extra["regions"] = map.regions.size(), tiles_frame = std::move(fr);
        }
        rows.push_back(r);
    }
    std::vector<int> all_n = {1};
    for (int n : ns)
        if (std::find(all_n.begin(), all_n.end(), n) == all_n.end()) all_n.push_back(n);
    for (int n : all_n) {
        RenderOptions opt;
        opt.shading = ShadingMode::flat;
        opt.threads = threads;
        opt.aa = n == 1 ? AntiAlias{} : AntiAlias{AAMode::ssaa, n};
        Row r{"avis", "zbuffer " + opt.aa.str()};
        r.seconds = 1e300;
        Frame fr;
        for (int k = 0; k < repeat; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            const double c0 = peers::cpu_now();
            fr = render_samples(*scene, *cam, opt, [&](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, threads); });
            const double wall = since(t0), cpu = peers::cpu_now() - c0;
            if (wall < r.seconds) r.seconds = wall, r.cpu_seconds = cpu;
        }
        if (n == 1) zb1 = fr;
        if (n == 1 && no_exact) exact = fr;  // the alpha reference without the exact coverage
        r.ids = peers::ids_agreement(fr.ids, zb1.ids);
        r.alpha = peers::alpha_mean_abs_diff(fr.alpha, exact.alpha);
        rows.push_back(r);
    }
    if (!no_exact) {
        rows[0].ids = peers::ids_agreement(exact.ids, zb1.ids);
        rows[0].alpha = 0;
        rows[1].ids = peers::ids_agreement(tiles_frame.ids, zb1.ids);  // the tiles row
        rows[1].alpha = peers::alpha_mean_abs_diff(tiles_frame.alpha, exact.alpha);
    }

    nlohmann::ordered_json peer_info;
    std::vector<std::string> notes;
    const peers::TriangleSoup soup = peers::triangulate_scene(*scene);
    peer_info["triangles"] = soup.triangles();
    // Embree: the BVH once, then per n the coverage rays and the centre rays.
    if (auto emb = peers::EmbreePeer::build(soup, threads)) {
        peer_info["embree"] = peers::EmbreePeer::version();
        for (int n : all_n) {
            Row r{"embree", std::to_string(n) + "x" + std::to_string(n)};
            r.build_seconds = (*emb)->build_seconds();
            r.seconds = 1e300;
            peers::EmbreePeer::Trace best;
            for (int k = 0; k < repeat; ++k) {
                const double c0 = peers::cpu_now();
                peers::EmbreePeer::Trace t = (*emb)->trace(*cam, n);
                const double cpu = peers::cpu_now() - c0;
                if (t.seconds() < r.seconds) r.seconds = t.seconds(), r.cpu_seconds = cpu, best = std::move(t);
            }
            r.extra["coverage_seconds"] = best.coverage_seconds;
            r.extra["ids_seconds"] = best.ids_seconds;
            r.ids = peers::ids_agreement(best.image, zb1.ids);
            r.alpha = peers::alpha_mean_abs_diff(best.image, exact.alpha);
            rows.push_back(r);
        }
    } else {
        notes.push_back(emb.error().what());
    }
    // llvmpipe: the VBO once, the 1-spp frame, then MSAA at the most samples offered (at most 16).
    if (auto gl = peers::GlPeer::create(W, H, threads)) {
        peers::GlPeer& g = **gl;
        peer_info["llvmpipe"] = g.renderer();
        peer_info["llvmpipe_max_samples"] = g.max_samples();
        g.upload(soup);
        std::vector<int> counts = {1};
        const int ms = std::min(16, g.max_samples());
        if (ms > 1) counts.push_back(ms);
        for (int s : counts) {
            peers::GlPeer::Frames f = g.render(*cam, s, frames);
            Row r{"llvmpipe", s == 1 ? "1 spp" : "msaa " + std::to_string(f.samples)};
            r.build_seconds = g.upload_seconds();
            r.seconds = f.best_seconds;
            r.cpu_seconds = f.cpu_seconds;
            r.extra["median_seconds"] = f.median_seconds;
            r.extra["readback_seconds"] = f.readback_seconds;
            r.extra["frames"] = frames;
            if (s == 1) r.ids = peers::ids_agreement(f.image, zb1.ids);
            r.alpha = peers::alpha_mean_abs_diff(f.image, exact.alpha);
            rows.push_back(r);
        }
    } else {
        notes.push_back(gl.error().what());
    }

    auto find = [&](const std::string& renderer, const std::string& mode) -> const Row* {
        for (const Row& r : rows)
            if (r.renderer == renderer && r.mode == mode) return &r;
        return nullptr;
    };
    nlohmann::ordered_json comparisons = nlohmann::ordered_json::array();
    auto compare = [&](const std::string& mode, const std::string& renderer, const std::string& peer_mode) {
        const Row *a = find("avis", mode), *p = find(renderer, peer_mode);
        if (!a || !p) return;
        comparisons.push_back({{"avis", mode},
                               {"avis_seconds", a->seconds},
                               {"peer", renderer + " " + peer_mode},
                               {"peer_seconds", p->seconds},
                               {"cpu_ratio", a->cpu_seconds / p->cpu_seconds},
                               {renderer == "embree" ? "ratio_to_embree" : "ratio_to_llvmpipe", a->seconds / p->seconds}});
    };
    for (const char* exact_mode : {"exact (tiles)", "exact (bsp)"})
        for (int n : ns) compare(exact_mode, "embree", std::to_string(n) + "x" + std::to_string(n));
    compare("zbuffer none", "llvmpipe", "1 spp");
    for (int n : ns) compare("zbuffer ssaa:" + std::to_string(n), "embree", std::to_string(n) + "x" + std::to_string(n));
    for (const Row& r : rows)
        if (r.renderer == "llvmpipe" && r.mode != "1 spp") compare("exact (tiles)", "llvmpipe", r.mode);

    nlohmann::ordered_json out = bench::run_header("peers");
    out["peers"] = peer_info;
    out["mesh"] = path;
    out["facets"] = scene->facets.size();
    out["size"] = {W, H};
    out["camera"] = spec.flags();
    out["shading"] = "flat";
    out["threads"] = threads;
    out["repeat"] = repeat;
    out["ids_reference"] = "avis zbuffer at 1 spp (fraction of pixel centres with the same facet id, background included)";
    out["alpha_reference"] = no_exact ? "avis zbuffer at 1 spp (--no-exact; mean |alpha difference| per pixel)"
                                      : "avis exact coverage (mean |alpha difference| per pixel)";
    out["rows"] = nlohmann::ordered_json::array();
    for (const Row& r : rows) {
        nlohmann::ordered_json j{{"renderer", r.renderer}, {"mode", r.mode}, {"seconds", r.seconds}};
        j["cpu_seconds"] = num(r.cpu_seconds);
        j["build_seconds"] = num(r.build_seconds);
        j["ids_agreement"] = num(r.ids);
        j["alpha_mean_abs_diff"] = num(r.alpha);
        for (auto& [k, v] : r.extra.items()) j[k] = v;
        out["rows"].push_back(j);
    }
    out["comparisons"] = comparisons;
    if (!notes.empty()) out["notes"] = notes;
    for (const std::string& n : notes) std::fprintf(stderr, "peers_bench: %s\n", n.c_str());
    std::cout << out.dump(2) << "\n";
    return 0;
}
