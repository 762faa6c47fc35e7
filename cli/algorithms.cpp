#include "cli/algorithms.hpp"

#include "core/zbuffer.hpp"

namespace avis::cli {

std::vector<std::string> algorithm_names() {
    std::vector<std::string> names{"zbuffer"};
    return names;
}

Result<PreparedAlgorithm> prepare_algorithm(const std::string& name, const Scene& scene, const AlgoOptions& opt,
                                            int threads, Stats& stats) {
    (void)scene;
    (void)opt;
    (void)stats;
    if (name == "zbuffer")
        return PreparedAlgorithm{name, [threads](const Shader& s, Stats& st) { return render_zbuffer(s, st, threads); }, nullptr};
    std::string known;
    for (const std::string& n : algorithm_names()) known += (known.empty() ? "" : ", ") + n;
    return Error{"", 0, "--algo '" + name + "': unknown algorithm (known: " + known + ")"};
}

}  // namespace avis::cli
