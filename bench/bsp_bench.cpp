// BSP benchmark: build time and fragment growth (fragments / facets) per partition
// heuristic on the libcgal demo meshes and on random triangle soups, with the fitted scaling
// exponent of build time and fragments against the facet count. With --corpus: the default
// heuristic on every .off mesh of DIR instead, and the distribution of fragments per facet over
// them (quantiles, a histogram, how many are at most 1.6). Then the build's wall time on 1 and 2
// threads (bunny00 and a closed bumpy sphere of 1M facets). Prints JSON.
//
//   bsp_bench [--meshes DIR] [--max-soup N] [--heuristics h1,h2,...] [--sample N] [--sample-fraction F] [--axis-above N] [--only MESH] [--quick]
//   bsp_bench --corpus [--meshes DIR] [--sample N] [--sample-fraction F] [--axis-above N]
#include "bench/machine.hpp"
#include "bsp/bsp.hpp"
#include "core/generators.hpp"
#include "core/io/io.hpp"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

using namespace avis;

namespace {

// n random triangles in the unit cube, each of size ~ s: a soup with piercing triangles.
Scene soup(size_t n, uint64_t seed) {
    Scene s;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1), d(-1, 1);
    const double size = 2.0 / std::cbrt(double(n));  // a constant expected number of neighbours
    for (size_t i = 0; i < n; ++i) {
        Facet f;
        f.id = int(i);
        const Vec3 c(u(rng), u(rng), u(rng));
        Ring3 r;
        for (int k = 0; k < 3; ++k) r.push_back(c + size * Vec3(d(rng), d(rng), d(rng)));
        f.rings.push_back(r);
        s.facets.push_back(f);
    }
    return s;
}

nlohmann::ordered_json run(const Scene& scene, const BspOptions& o, int repeats) {
    nlohmann::ordered_json j;
    double best = 1e300;
    for (int i = 0; i < repeats; ++i) {
        const std::clock_t c0 = std::clock();
        auto t = build_bsp(scene, o);
        const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
        if (!t) {
            j["error"] = t.error().what();
            return j;
        }
        const double time = t->stats.time_prepare + t->stats.time_build + t->stats.time_round;
        if (time < best) {
            best = time;
            j = bsp_tree_stats(*t);
            j["time_total"] = time;
            j["cpu_seconds"] = cpu;  // process CPU time: less sensitive to a loaded machine
        }
    }
    return j;
}

// Least squares slope of log(y) against log(x).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
    const size_t n = x.size();
    if (n < 2) return 0;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; ++i) {
        const double lx = std::log(x[i]), ly = std::log(y[i]);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The default heuristic on every .off mesh of `dir` (name order): per mesh its facets, fragments
// per facet, depth and build time; then the distribution of fragments per facet over the meshes.
nlohmann::ordered_json corpus(const std::string& dir, const BspOptions& o) {
    nlohmann::ordered_json out;
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
        if (e.path().extension() == ".off") files.push_back(e.path());
    if (ec) {
        out["error"] = dir + ": " + ec.message();
        return out;
    }
    std::sort(files.begin(), files.end());
    std::vector<double> ratio;
    double total = 0;
    for (const auto& f : files) {
        const std::string name = f.stem().string();
        auto scene = load_mesh(f.string());
        if (!scene) {
            out["meshes"][name]["error"] = scene.error().what();
            continue;
        }
        if (scene->facets.empty()) continue;
        const nlohmann::ordered_json j = run(*scene, o, 1);
        if (j.contains("error")) {
            out["meshes"][name]["error"] = j["error"];
            continue;
        }
        const double r = j["fragments_per_facet"].get<double>();
        out["meshes"][name] = {{"facets", scene->facets.size()}, {"fragments_per_facet", r},
                               {"depth_max", j["depth_max"]}, {"seconds", j["time_total"]}};
        std::fprintf(stderr, "%-28s facets %7zu fragments/facet %.3f  %.3f s\n", name.c_str(), scene->facets.size(), r,
                     j["time_total"].get<double>());
        ratio.push_back(r);
        total += j["time_total"].get<double>();
    }
    std::sort(ratio.begin(), ratio.end());
    if (ratio.empty()) return out;
    auto q = [&](double p) { return ratio[size_t(std::lround(p * double(ratio.size() - 1)))]; };
    nlohmann::ordered_json d;
    d["heuristic"] = o.str();
    d["meshes"] = ratio.size();
    d["seconds"] = total;
    for (auto [name, p] : {std::pair{"min", 0.0}, {"p10", 0.1}, {"p25", 0.25}, {"median", 0.5}, {"p75", 0.75},
                           {"p90", 0.9}, {"max", 1.0}})
        d[name] = q(p);
    d["at_most_1_6"] = std::upper_bound(ratio.begin(), ratio.end(), 1.6) - ratio.begin();
    // Histogram: below 1.2, [1.2, 1.4), ..., [2.2, 2.4), from 2.4 on (counts[i] below edges[i]).
    std::vector<size_t> bins(8, 0);
    for (double r : ratio) ++bins[std::min<size_t>(size_t(std::max(0.0, (r - 1.0) / 0.2)), bins.size() - 1)];
    d["histogram"] = {{"edges", {1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4}}, {"counts", bins}};
    out["distribution"] = d;
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::string dir = "/tmp/cgaldata/data/meshes";
    size_t max_soup = 1000000;
    bool quick = false, all = false;
    size_t sample = BspOptions{}.sample;
    double fraction = BspOptions{}.sample_fraction;
    size_t axis_above = BspOptions{}.axis_above;
    std::string only;  // one mesh
    std::vector<std::string> heuristics{"first",          "random",         "minsplit:3",     "minsplit:5", "minsplit:10",
                                        "balanced:5:0.1", "balanced:10:0.1", "balanced:5:0.5", "balanced:5:2"};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
        else if (a == "--max-soup" && i + 1 < argc) max_soup = std::stoull(argv[++i]);
        else if (a == "--quick") quick = true;
        else if (a == "--corpus") all = true;
        else if (a == "--sample" && i + 1 < argc) sample = std::stoull(argv[++i]);
        else if (a == "--sample-fraction" && i + 1 < argc) fraction = std::stod(argv[++i]);
        else if (a == "--axis-above" && i + 1 < argc) axis_above = size_t(std::stoul(argv[++i]));
        else if (a == "--only" && i + 1 < argc) only = argv[++i];
        else if (a == "--heuristics" && i + 1 < argc) {
            heuristics.clear();
            std::stringstream ss(argv[++i]);
            for (std::string h; std::getline(ss, h, ',');) heuristics.push_back(h);
        } else {
            std::fprintf(stderr, "usage: bsp_bench [--meshes DIR] [--max-soup N] [--heuristics h,...] [--sample N] [--sample-fraction F] [--axis-above N] [--only MESH] [--quick]\n"
                                 "       bsp_bench --corpus [--meshes DIR] [--sample N] [--sample-fraction F] [--axis-above N]\n");
            return 2;
        }
    }
    // The heuristics, the corpus and the soups on one core; the thread section on 1 and 2.
    auto one_core = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);

    nlohmann::ordered_json out;
    out["machine"] = machine_info();
    out["machine"]["threads_used"] = 1;
    if (all) {
        BspOptions o;
        o.sample = sample;
        o.sample_fraction = fraction;
        o.axis_above = axis_above;
        out["corpus"] = corpus(dir, o);
        std::cout << out.dump(2) << "\n";
        return out["corpus"].contains("error") ? 1 : 0;
    }
    for (const char* m : {"bunny00", "armadillo", "ChineseDragon-10kv", "elephant", "fandisk"}) {
        if (!only.empty() && only != m) continue;
        auto scene = load_mesh(dir + "/" + m + ".off");
        if (!scene) {
            out["meshes"][m]["error"] = scene.error().what();
            continue;
        }
        for (const std::string& h : heuristics) {
            auto o = BspOptions::parse(h);
            if (!o) return std::fprintf(stderr, "%s\n", o.error().what().c_str()), 2;
            o->sample = sample;
            o->sample_fraction = fraction;
            o->axis_above = axis_above;
            auto j = run(*scene, *o, quick ? 1 : 3);
            std::fprintf(stderr, "%-20s %-16s facets %7zu fragments/facet %.3f  %.3f s (cpu %.3f s)\n", m, h.c_str(),
                         scene->facets.size(), j.value("fragments_per_facet", 0.0), j.value("time_total", 0.0),
                         j.value("cpu_seconds", 0.0));
            out["meshes"][m][h] = j;
        }
    }
    BspOptions def;
    def.sample = sample;
    def.sample_fraction = fraction;
    def.axis_above = axis_above;
    std::vector<double> ns, times, frags;
    for (size_t n = 1000; n <= max_soup; n *= 10) {
        const Scene s = soup(n, 7);
        auto j = run(s, def, 1);
        std::fprintf(stderr, "soup %-9zu %-12s fragments/facet %.3f  %.3f s\n", n, def.str().c_str(),
                     j.value("fragments_per_facet", 0.0), j.value("time_total", 0.0));
        out["soups"][std::to_string(n)] = j;
        if (!j.contains("error")) {
            ns.push_back(double(n));
            times.push_back(j["time_total"].get<double>());
            frags.push_back(double(j["fragments"].get<size_t>()));
        }
        if (quick && n >= 100000) break;
    }
    out["soup_scaling"] = {{"heuristic", def.str()}, {"time_exponent", slope(ns, times)},
                           {"fragments_exponent", slope(ns, frags)}};

    // The default heuristic's wall time on 1 and 2 threads (the same tree: the build does not depend
    // on the thread count), on bunny00 and on a closed bumpy sphere of 1M facets (100k with --quick).
    one_core.reset();
    std::vector<std::pair<std::string, Scene>> scenes;
    if (only.empty() || only == "bunny00")
        if (auto b = load_mesh(dir + "/bunny00.off")) scenes.emplace_back("bunny00", std::move(*b));
    const int bumpy = quick ? 100000 : 1000000;
    scenes.emplace_back("bumpy:" + std::to_string(bumpy), gen::bumpy_sphere(bumpy));
    for (const auto& [name, scene] : scenes) {
        nlohmann::ordered_json row;
        row["facets"] = scene.facets.size();
        double t1 = 0;
        for (int threads : {1, 2}) {
            tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
            const nlohmann::ordered_json j = run(scene, def, quick ? 1 : 3);
            if (j.contains("error")) {
                row["error"] = j["error"];
                break;
            }
            const double t = j["time_total"].get<double>();
            if (threads == 1) t1 = t;
            row["threads_" + std::to_string(threads)] = {{"seconds", t}, {"phases", j["time"]},
                                                         {"fragments_per_facet", j["fragments_per_facet"]}};
            std::fprintf(stderr, "threads %d %-16s %-12s fragments/facet %.3f  %.3f s\n", threads, name.c_str(),
                         def.str().c_str(), j["fragments_per_facet"].get<double>(), t);
            if (threads == 2) row["speedup"] = t1 / t;
        }
        out["threads"][name] = row;
    }
    std::cout << out.dump(2) << "\n";
    return 0;
}
