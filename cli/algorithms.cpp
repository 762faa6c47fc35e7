#include "cli/algorithms.hpp"

#include "core/raycast.hpp"
#include "core/zbuffer.hpp"
#ifdef AVIS_HAVE_SCANLINE
#include "scanline/scanline.hpp"
#endif
#ifdef AVIS_HAVE_BSP
#include "bsp/bsp.hpp"
#endif

namespace avis::cli {

std::vector<std::string> algorithm_names() {
    std::vector<std::string> names{"zbuffer", "raycast"};
#ifdef AVIS_HAVE_SCANLINE
    names.insert(names.end(), {"scanline", "scanline-zbuf"});
#endif
#ifdef AVIS_HAVE_BSP
    names.push_back("bsp");
#endif
    return names;
}

Result<PreparedAlgorithm> prepare_algorithm(const std::string& name, const Scene& scene, const AlgoOptions& opt,
                                            int threads, Stats& stats) {
    (void)scene;
    (void)opt;
    (void)stats;
    if (name == "zbuffer")
        return PreparedAlgorithm{name, [threads](const Shader& s, Stats& st) { return render_zbuffer(s, st, threads); }, nullptr};
    if (name == "raycast")
        return PreparedAlgorithm{name, [threads](const Shader& s, Stats& st) { return render_raycast(s, st, threads); }, nullptr};
#ifdef AVIS_HAVE_SCANLINE
    if (name == "scanline" || name == "scanline-zbuf") {
        const ScanlineMode mode = name == "scanline" ? ScanlineMode::span : ScanlineMode::zbuf;
        return PreparedAlgorithm{
            name, [threads, mode](const Shader& s, Stats& st) { return render_scanline(s, st, mode, threads); }, nullptr};
    }
#endif
#ifdef AVIS_HAVE_BSP
    if (name == "bsp") {
        auto o = opt.bsp_heuristic.empty() ? Result<BspOptions>(BspOptions{}) : BspOptions::parse(opt.bsp_heuristic);
        if (!o) return Error{"", 0, "--bsp-heuristic: " + o.error().what()};
        o->seed = opt.seed;
        auto tree = build_bsp(scene, *o);
        if (!tree) return tree.error();
        auto t = std::make_shared<BspTree>(std::move(*tree));
        add_bsp_stats(*t, stats);
        return PreparedAlgorithm{name, [t, threads](const Shader& s, Stats& st) { return render_bsp(*t, s, st, threads); }, t};
    }
#endif
    std::string known;
    for (const std::string& n : algorithm_names()) known += (known.empty() ? "" : ", ") + n;
    return Error{"", 0, "--algo '" + name + "': unknown algorithm (known: " + known + ")"};
}

}  // namespace avis::cli
