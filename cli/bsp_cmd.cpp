// `avis bsp INPUT`: the BSP tree's statistics.
#include "cli/commands.hpp"

#include "core/io/image.hpp"
#include "core/io/io.hpp"
#include "api/parse.hpp"
#include "bsp/bsp.hpp"

#include <cstdio>

namespace avis::cli {

int cmd_bsp(const std::string& input, const std::string& heuristic, unsigned seed, const std::string& stats,
            const std::string& save) {
    auto o = heuristic.empty() ? Result<BspOptions>(BspOptions{}) : BspOptions::parse(heuristic);
    if (!o) return fail("--bsp-heuristic: " + o.error().what(), 2);
    o->seed = seed;
    for (const std::string& e : {check_output("--save", save, {"bsp"}), check_output("--stats", stats, {"json"})})
        if (!e.empty()) return fail(e, 2);
    auto scene = load_input(input);
    if (!scene) return fail(scene.error().what());
    auto tree = build_bsp(*scene, *o);
    if (!tree) return fail(tree.error().what());
    std::printf("file             %s\n%s", input.c_str(), bsp_summary(*tree).c_str());
    if (!save.empty()) {
        const Status s = save_bsp(save, *tree, *scene);
        if (!s) return fail(s.error().what());
    }
    if (!stats.empty()) {
        const Status s = write_file_atomic(stats, bsp_tree_stats(*tree).dump(2) + "\n");
        if (!s) return fail(s.error().what());
    }
    return 0;
}

}  // namespace avis::cli
