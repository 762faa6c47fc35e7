#include "api/algorithms.hpp"
#include "api/parse.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/backface.hpp"
#include "core/raycast.hpp"
#include "core/zbuffer.hpp"
#include "scanline/scanline.hpp"
#include "bsp/bsp.hpp"
#include "bsp/depthsort.hpp"
#include "bsp/shadow_fragments.hpp"
#include "bsp/tiles.hpp"
#include "shadowvol/shadowvol.hpp"
#include "warnock/warnock.hpp"

namespace avis::api {

std::vector<std::string> algorithm_names() {
    std::vector<std::string> names{"zbuffer", "raycast"};
    names.insert(names.end(), {"scanline", "scanline-zbuf"});
    names.push_back("bsp");
    names.push_back("warnock");
    names.push_back("depthsort");
    names.push_back("tiles");
    return names;
}

// Exact coverage by tiles is the fastest exact producer and needs no view-independent work:
// bunny00 at 200x150, `avis check --algos bsp,tiles`: BSP build and view 1.43 s, tiles 0.52 s
// (one run on a loaded 2-core machine).
std::string default_algorithm(bool exact) { return exact ? "tiles" : "zbuffer"; }

namespace {

Status check_known(const std::string& name) {
    const std::vector<std::string> names = algorithm_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
        std::string known;
        for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
        return Error{"", 0, "--algo '" + name + "': unknown algorithm (known: " + known + ")"};
    }
    return Ok{};
}

// The closed objects whose back faces an exact producer may cull (view-independent), with
// --cull-back-faces; else null.
std::shared_ptr<ClosedObjects> closed_objects(const Scene& scene, const AlgoOptions& opt, Stats& stats) {
    if (!opt.cull_back_faces) return nullptr;
    PhaseTimer pt(stats, "closed_objects");
    auto closed = std::make_shared<ClosedObjects>(find_closed_objects(scene));
    stats["closed_objects"] = {{"objects", closed->objects}, {"closed", closed->items.size()},
                               {"open", closed->open}, {"inward", closed->inward},
                               {"transparent", closed->transparent}};
    return closed;
}

}  // namespace

Status check_algorithm(const std::string& name, const AlgoOptions& opt, bool exact) {
    if (Status s = check_known(name); !s) return s;
    if (!opt.bsp_heuristic.empty()) {
        auto o = BspOptions::parse(opt.bsp_heuristic);
        if (!o) return Error{"", 0, "--bsp-heuristic: " + o.error().what()};
    }
    if (exact && name != "bsp" && name != "scanline" && name != "tiles" && name != "warnock")
        return Error{"", 0, "--aa exact: --algo " + name + " has no exact producer (use --algo tiles, bsp, scanline or warnock)"};
    if (!exact && name == "tiles")
        return Error{"", 0, "--algo tiles: exact coverage by tiles is an exact producer only (use it with --aa exact)"};
    if (opt.cull_back_faces && !(exact && (name == "bsp" || name == "tiles")))
        return Error{"", 0, "--cull-back-faces: only the exact BSP and tiles producers cull (--aa exact --algo bsp|tiles)"};
    return Ok{};
}

Result<std::vector<std::string>> parse_algorithm_list(const std::string& list) {
    if (list.empty()) return algorithm_names();
    std::vector<std::string> algos = split_list(list);
    for (const std::string& n : algos) {
        const Status s = check_known(n);
        if (!s) return s.error();
    }
    return algos;
}

Result<PreparedAlgorithm> prepare_algorithm(const std::string& name, const Scene& scene, const AlgoOptions& opt,
                                            int threads, Stats& stats) {
    (void)scene;
    (void)opt;
    (void)stats;
    if (name == "zbuffer")
        return PreparedAlgorithm{name, [threads](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, threads); }, nullptr, {}};
    if (name == "raycast")
        return PreparedAlgorithm{name, [threads](const RenderContext& s, Stats& st) { return render_raycast(s, st, threads); }, nullptr, {}};
    if (name == "scanline" || name == "scanline-zbuf") {
        const ScanlineMode mode = name == "scanline" ? ScanlineMode::span : ScanlineMode::zbuf;
        PreparedAlgorithm p{
            name, [threads, mode](const RenderContext& s, Stats& st) { return render_scanline(s, st, mode, threads); }, nullptr, {}};
        if (mode == ScanlineMode::span) p.exact = [](const RenderContext& s, Stats& st) { return scanline_exact_map(s, st); };
        return p;
    }
    if (name == "bsp") {
        auto o = opt.bsp_heuristic.empty() ? Result<BspOptions>(BspOptions{}) : BspOptions::parse(opt.bsp_heuristic);
        if (!o) return Error{"", 0, "--bsp-heuristic: " + o.error().what()};
        o->seed = opt.seed;
        std::shared_ptr<const BspTree> t = opt.tree;
        if (!t) {
            auto tree = build_bsp(scene, *o);
            if (!tree) return tree.error();
            t = std::make_shared<const BspTree>(std::move(*tree));
        }
        add_bsp_stats(*t, stats);
        const std::shared_ptr<ClosedObjects> closed = closed_objects(scene, opt, stats);
        return PreparedAlgorithm{name, [t, threads](const RenderContext& s, Stats& st) { return render_bsp(*t, s, st, threads); },
                                 std::const_pointer_cast<BspTree>(t),
                                 [t, closed](const RenderContext& s, Stats& st) { return bsp_exact_map(*t, s, st, closed.get()); }};
    }
    if (name == "depthsort") {
        auto in = prepare_depthsort(scene);
        if (!in) return in.error();
        auto d = std::make_shared<DepthSortInput>(std::move(*in));
        return PreparedAlgorithm{name, [d, threads](const RenderContext& s, Stats& st) { return render_depthsort(*d, s, st, threads); }, d, {}};
    }
    if (name == "warnock")
        return PreparedAlgorithm{name, [threads](const RenderContext& s, Stats& st) { return render_warnock(s, st, threads); }, nullptr,
                                 [threads](const RenderContext& s, Stats& st) { return warnock_exact_map(s, st, threads); }};
    if (name == "tiles") {
        TilesOptions to;
        if (!opt.bsp_heuristic.empty()) {
            auto o = BspOptions::parse(opt.bsp_heuristic);
            if (!o) return Error{"", 0, "--bsp-heuristic: " + o.error().what()};
            to.bsp = *o;
        }
        to.bsp.seed = opt.seed;
        to.threads = threads;
        const std::shared_ptr<ClosedObjects> closed = closed_objects(scene, opt, stats);
        return PreparedAlgorithm{name, nullptr, nullptr,
                                 [to, closed](const RenderContext& s, Stats& st) { return tiles_exact_map(s, st, to, closed.get()); }};
    }
    if (Status s = check_known(name); !s) return s.error();
    return Error{"", 0, "--algo '" + name + "': no such algorithm"};
}

Result<ShadowOptions> parse_shadow_options(const std::string& method, double bias, int map_size) {
    ShadowOptions opt;
    auto m = ShadowOptions::parse(method);
    if (!m) return m.error();
    opt.method = *m;
    if (!std::isfinite(bias) || bias < 0 || bias >= 1) return Error{"", 0, "--shadow-bias must be a finite number in [0, 1)"};
    if (map_size < 1 || map_size > 16384) return Error{"", 0, "--shadow-map-size must be in 1..16384"};
    opt.bias = bias;
    opt.map_size = map_size;
    return opt;
}

Result<ShadowFactory> shadow_factory(const ShadowOptions& opt, std::shared_ptr<std::optional<Error>> error) {
    if (opt.method == ShadowMethod::none) return ShadowFactory{};
    if (opt.method == ShadowMethod::object) {
        // The fragments depend on the scene and the lights only: computed for the first view and
        // reused by every later view of the same scene and lights.
        struct Cache {
            std::mutex m;
            const Scene* scene = nullptr;
            std::shared_ptr<const ShadowFragments> frag;
        };
        auto cache = std::make_shared<Cache>();
        return ShadowFactory{[cache, error](const RenderContext& ctx, Stats& stats) -> ShadowsPtr {
            std::shared_ptr<const ShadowFragments> frag;
            {
                std::lock_guard<std::mutex> lock(cache->m);
                if (cache->scene != &ctx.scene() || !cache->frag || !same_lights(*cache->frag, ctx.lights())) {
                    if (ctx.lights().size() > size_t(kMaxShadowLights)) {
                        if (!*error)
                            *error = Error{"", 0, "shadows: " + std::to_string(ctx.lights().size()) + " lights, at most " +
                                                      std::to_string(kMaxShadowLights) + " can cast shadows"};
                        return nullptr;
                    }
                    auto f = shadow_fragments(ctx.scene(), ctx.lights());
                    if (!f) {
                        if (!*error) *error = f.error();
                        return nullptr;
                    }
                    cache->scene = &ctx.scene();
                    cache->frag = *f;
                }
                frag = cache->frag;
            }
            return make_fragment_shadows(ctx, frag, stats);
        }};
    }
    return ShadowFactory{[opt, error](const RenderContext& ctx, Stats& stats) -> ShadowsPtr {
        auto s = make_shadows(ctx, opt, stats);
        if (s) return *s;
        if (!*error) *error = s.error();
        return nullptr;
    }};
}

}  // namespace avis::api
