#include "cli/algorithms.hpp"

#include "core/raycast.hpp"
#include "core/zbuffer.hpp"
#ifdef AVIS_HAVE_SCANLINE
#include "scanline/scanline.hpp"
#endif

namespace avis::cli {

std::vector<std::string> algorithm_names() {
    std::vector<std::string> names{"zbuffer", "raycast"};
#ifdef AVIS_HAVE_SCANLINE
    names.insert(names.end(), {"scanline", "scanline-zbuf"});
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
    std::string known;
    for (const std::string& n : algorithm_names()) known += (known.empty() ? "" : ", ") + n;
    return Error{"", 0, "--algo '" + name + "': unknown algorithm (known: " + known + ")"};
}

}  // namespace avis::cli
