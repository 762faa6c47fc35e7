// What the benchmark programs share: timing, the flags they all take, the JSON header of a run,
// the meshes they load and the BSP painter.
#pragma once

#include "machine.hpp"

#include "core/io/io.hpp"
#include "core/render.hpp"
#include "bsp/bsp.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace avis::bench {

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
// CPU seconds of the whole process (all threads): unlike wall time, barely disturbed by other
// processes on a shared machine.
inline double cpu_now() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Algo {
    std::string name;
    std::function<SampleImage(const RenderContext&, Stats&)> render;
};

// "256,512,1024" -> {256, 512, 1024}.
inline std::vector<int> parse_list(const std::string& s) {
    std::vector<int> v;
    std::stringstream ss(s);
    for (std::string t; std::getline(ss, t, ',');) v.push_back(std::atoi(t.c_str()));
    return v;
}

// The flags every benchmark takes: --meshes DIR, --repeat N, --threads N, --csv FILE, --quick,
// --only SUBSTRING, --no-bsp.
struct CommonArgs {
    std::string dir = "/tmp/cgaldata/data/meshes", csv, only;
    int repeat = 3, threads = 0;
    bool quick = false, use_bsp = true;
    // Takes flag `a` if it is one of them (its value from next()); false otherwise.
    bool take(const std::string& a, const std::function<std::string()>& next) {
        if (a == "--meshes") dir = next();
        else if (a == "--repeat") repeat = std::max(1, std::atoi(next().c_str()));
        else if (a == "--threads") threads = std::max(0, std::atoi(next().c_str()));
        else if (a == "--csv") csv = next();
        else if (a == "--quick") quick = true;
        else if (a == "--no-bsp") use_bsp = false;
        else if (a == "--only") only = next();
        else return false;
        return true;
    }
};

// The JSON every benchmark opens with: its name, the machine and build, threads, repeat, command.
inline nlohmann::ordered_json header(const char* benchmark, const CommonArgs& args, int argc, char** argv) {
    nlohmann::ordered_json out = run_header(benchmark);
    out["threads"] = args.threads;
    out["repeat"] = args.repeat;
    std::string c;
    for (int i = 0; i < argc; ++i) c += (i ? " " : "") + std::string(argv[i]);
    out["command"] = c;
    return out;
}

// Mesh `name` of args.dir, or nothing (with a line on stderr naming `program`) when it does not load.
inline std::optional<Scene> load_mesh(const char* program, const CommonArgs& args, const std::string& name) {
    auto s = load_input(args.dir + "/" + name);
    if (!s) {
        std::fprintf(stderr, "%s: skipping %s: %s\n", program, name.c_str(), s.error().what().c_str());
        return std::nullopt;
    }
    return std::move(*s);
}

// With avis_bsp and args.use_bsp: builds the view-independent BSP tree of `scene` once (its build
// time and fragment count, or its error, go to j) and adds the BSP painter to `algos`.
inline void add_bsp(const Scene& scene, const CommonArgs& args, nlohmann::ordered_json& j, std::vector<Algo>& algos) {
    if (!args.use_bsp) return;
    const auto t = Clock::now();
    auto b = build_bsp(scene);
    j["bsp_build_seconds"] = since(t);
    if (!b) {
        j["bsp_error"] = b.error().what();
        return;
    }
    auto tree = std::make_shared<BspTree>(std::move(*b));
    j["bsp_fragments"] = tree->fragments.size();
    const int threads = args.threads;
    algos.push_back({"bsp", [tree, threads](const RenderContext& s, Stats& st) { return render_bsp(*tree, s, st, threads); }});
}

}  // namespace avis::bench
