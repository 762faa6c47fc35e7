// draw_bench [MESH ...] [--gen KIND:N ...] [--size WxH] [--repeat N] [--threads N] [--hidden]:
// times `avis draw`'s exact hidden-line drawing (core/exact/hidden_lines.hpp) on each mesh file or
// generated scene (core/generators.hpp, e.g. bumpy:1000000) at the fitted camera, after loading, and
// prints JSON: the best wall time of N runs and its CPU time, the phases of the best run, the
// counts (lines by kind, occluders, pair tests, exact comparisons, pieces), the visible strokes and
// their total length, the pen travel between them, and the peak memory.
#include "machine.hpp"

#include "core/camera.hpp"
#include "core/exact/hidden_lines.hpp"
#include "core/generators.hpp"
#include "core/io/io.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

using namespace avis;

namespace {
double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
double cpu_now() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> files, gens;
    int W = 800, H = 600, repeat = 3, threads = 0;
    bool hidden = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--gen" && i + 1 < argc) gens.push_back(argv[++i]);
        else if (a == "--size" && i + 1 < argc && std::sscanf(argv[i + 1], "%dx%d", &W, &H) == 2) ++i;
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (a == "--hidden") hidden = true;
        else if (a.rfind("--", 0) != 0) files.push_back(a);
        else {
            std::fprintf(stderr, "draw_bench: unknown argument '%s'\n", a.c_str());
            return 2;
        }
    }
    if (files.empty() && gens.empty()) {
        std::fprintf(stderr, "usage: draw_bench [MESH ...] [--gen KIND:N ...] [--size WxH] [--repeat N] [--threads N] [--hidden]\n");
        return 2;
    }
    nlohmann::ordered_json out = bench::run_header("draw_bench");
    out["size"] = std::to_string(W) + "x" + std::to_string(H);
    out["threads"] = threads;
    out["hidden"] = hidden;
    out["runs"] = nlohmann::ordered_json::array();
    std::vector<std::pair<std::string, bool>> inputs;
    for (const auto& f : files) inputs.push_back({f, false});
    for (const auto& g : gens) inputs.push_back({g, true});
    for (const auto& [name, gen] : inputs) {
        Scene scene;
        const auto tl = std::chrono::steady_clock::now();
        if (gen) {
            const size_t colon = name.find(':');
            if (colon == std::string::npos) {
                std::fprintf(stderr, "draw_bench: --gen %s: expected KIND:N\n", name.c_str());
                return 2;
            }
            scene = gen::generate(name.substr(0, colon), std::atoi(name.c_str() + colon + 1)).scene;
        } else {
            auto s = load_input(name);
            if (!s) {
                std::fprintf(stderr, "draw_bench: %s\n", s.error().what().c_str());
                return 1;
            }
            scene = std::move(*s);
        }
        const double load = since(tl);
        const Bounds b = scene.bounds();
        auto cam = make_camera(fit_camera(b, W, H, 40, false), b);
        if (!cam) {
            std::fprintf(stderr, "draw_bench: %s: %s\n", name.c_str(), cam.error().what().c_str());
            return 1;
        }
        LineOptions opt;
        opt.hidden = hidden;
        opt.threads = threads;
        double best = 1e300, best_cpu = 0;
        Stats best_stats;
        LineDrawing d;
        for (int r = 0; r < repeat; ++r) {
            Stats st;
            const auto t0 = std::chrono::steady_clock::now();
            const double c0 = cpu_now();
            LineDrawing dr = draw_lines(scene, *cam, opt, &st);
            const double t = since(t0), c = cpu_now() - c0;
            if (t < best) best = t, best_cpu = c, best_stats = st, d = std::move(dr);
        }
        size_t nv = 0, nh = 0;
        for (const Stroke& k : d.strokes) (k.visible ? nv : nh) += 1;
        nlohmann::ordered_json j;
        j["input"] = name;
        j["facets"] = scene.facets.size();
        j["load_seconds"] = load;
        j["best_seconds"] = best;
        j["best_cpu_seconds"] = best_cpu;
        j["time"] = best_stats["time"];
        j["draw"] = best_stats["draw"];
        j["visible_strokes"] = nv;
        j["hidden_strokes"] = nh;
        j["visible_length_px"] = d.visible_length;
        j["pen_travel_px"] = d.travel;
        j["peak_rss_mib"] = bench::peak_rss_mib();
        out["runs"].push_back(j);
    }
    std::cout << out.dump(2) << "\n";
    return 0;
}
