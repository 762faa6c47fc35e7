// `avis check INPUT`: renders the input at the pinned camera with every sample
// algorithm at one sample per pixel (an exact producer without a sample renderer, tiles: its
// VisibleMap at the pixel centres), compares the ids with the z-buffer's (the reference) sample
// by sample, and sorts each disagreement into an exact depth tie or a real disagreement by the
// exact rule of core/depth_tie.hpp. Then compares the exact producers' VisibleMaps (--aa exact):
// per pixel, the visible area of every facet (and of every transparent layer) must agree within
// 1e-9 px^2 with the first producer's. With shadows (--shadows, volume by default when shadowvol/
// is built), every algorithm's per-sample shadow mask of the first light must equal the
// z-buffer's wherever both see the same facet, and the exact producers' shadowed area per pixel
// and facet must agree within 1e-9 px^2. Exit code: 0 when every id disagreement is a tie, the
// shadow masks agree and the exact coverage agrees, 1 otherwise, 2 for bad flags.
#include "cli/commands.hpp"
#include "cli/parse.hpp"

#include "core/depth_tie.hpp"
#include "core/exact/pipeline.hpp"
#include "core/io/image.hpp"
#include "core/io/io.hpp"
#include "core/samples.hpp"
#include "core/shading.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace avis::cli {

namespace {

struct Disagreement {
    int x, y, ref_id, id;
    SampleTruth truth;
};

struct ShadowDisagreement {
    int x, y, id;
    bool ref_shadowed;  // the z-buffer's mask; the algorithm's is the opposite
};

struct AlgoResult {
    std::string name;
    double seconds = 0;
    std::string error;  // the algorithm could not run (prepare failed)
    bool exact_only = false;  // no sample renderer: its samples are its exact map's pixel centres
    size_t ties = 0, real = 0;
    std::vector<Disagreement> list;  // the first kListed
    size_t shadow_differing = 0;     // samples with the z-buffer's id whose shadow mask differs
    std::vector<ShadowDisagreement> shadow_list;
};

constexpr size_t kListed = 1000;
// Shadows compared by default (when shadowvol/ is built).
constexpr const char* kDefaultShadows = "volume";
constexpr double kCoverageTolerance = 1e-9;  // per pixel and facet, in pixels (px^2)

// Per pixel: visible area per facet id (opaque regions), per transparent layer (key -2 - id) and
// the area in the shadow of the first light per facet id (key kShadowKey + id).
using PixelAreas = std::vector<std::vector<std::pair<int, double>>>;
constexpr int kShadowKey = -1'000'000'000;
PixelAreas pixel_areas(const VisibleMap& m) {
    PixelAreas out(m.pixel_count());
    for (size_t p = 0; p < m.pixel_count(); ++p) {
        auto& v = out[p];
        auto add = [&v](int key, double a) {
            for (auto& [k, x] : v)
                if (k == key) return void(x += a);
            v.push_back({key, a});
        };
        for (uint32_t r = m.begin(p); r < m.end(p); ++r) {
            const VisibleRegion& reg = m.regions[r];
            const double a = m.area(p, reg);
            if (reg.id >= 0) add(reg.id, a);
            if (reg.id >= 0 && (reg.shadow & 1u)) add(kShadowKey + reg.id, a);
            for (uint32_t l = reg.layer_first; l < reg.layer_first + reg.layer_count; ++l) add(-2 - m.layers[l].id, a);
        }
        std::sort(v.begin(), v.end());
    }
    return out;
}

// The ids (and light-0 shadow) of a VisibleMap at the pixel centres, as a sample renderer gives
// them: the nearest facet, transparent or not (render_exact's --ids rule).
SampleImage center_samples(const VisibleMap& m, bool shadows) {
    SampleImage img(m.width, m.height, Vec3(0));
    if (shadows) img.shadow.assign(m.pixel_count(), 0.f);
    for (size_t p = 0; p < m.pixel_count(); ++p)
        if (const VisibleRegion* r = m.at_center(p)) {
            img.id[p] = r->layer_count ? m.layers[r->layer_first].id : r->id;
            img.cover[p] = 1.f;
            if (shadows && r->facet >= 0 && (r->shadow & 1u)) img.shadow[p] = 1.f;
        }
    return img;
}

struct CoverageDiff {
    int x, y, id;
    bool layer, shadow;
    double a, b;
};

struct CoverageResult {
    std::string name;  // the producer compared with the first one
    double seconds = 0;
    size_t differing = 0;  // (pixel, facet) pairs beyond the tolerance
    double max_diff = 0;
    std::vector<CoverageDiff> list;
};

}  // namespace

int cmd_check(const CheckArgs& a) {
    auto view = parse_camera_flags(a);
    if (!view) return fail(view.error().what(), 2);
    {
        const std::string e = check_output("--json", a.json, {"json"});
        if (!e.empty()) return fail(e, 2);
    }
    if (a.max_print < 0) return fail("--max-print must be >= 0", 2);
    auto algo_list = parse_algorithm_list(a.algos);
    if (!algo_list) return fail(algo_list.error().what(), 2);
    std::vector<std::string> algos = std::move(*algo_list);
    algos.erase(std::remove(algos.begin(), algos.end(), "zbuffer"), algos.end());
    const ShadowOptions defaults;
    auto shadow_opt = parse_shadow_options(a.shadows.empty() ? kDefaultShadows : a.shadows, defaults.bias, defaults.map_size);
    if (!shadow_opt) return fail(shadow_opt.error().what(), 2);
    auto shadow_error = std::make_shared<std::optional<Error>>();
    auto shadow_factory_r = shadow_factory(*shadow_opt, shadow_error);
    if (!shadow_factory_r) {
        if (!a.shadows.empty()) return fail(shadow_factory_r.error().what(), 2);
        shadow_factory_r = ShadowFactory{};  // the default, when this build has no shadows
    }

    auto lights = parse_lights(a.lights);
    if (!lights) return fail(lights.error().what(), 2);
    auto loaded = load_scene(a.input, *lights, false);
    if (!loaded) return fail(loaded.error().what());
    Scene scene = std::move(*loaded);
    const Bounds bounds = scene.bounds();
    bool fitted = false;
    const CameraSpec spec = choose_camera(*view, scene, bounds, fitted);
    auto cam = make_camera(spec, bounds);
    if (!cam) return fail(cam.error().what(), 2);
    if (!a.quiet) std::printf("camera: %s\n", spec.flags().c_str());

    RenderContext ctx(scene, *cam, ShadingMode::flat);
    Stats shadow_stats;
    if (*shadow_factory_r) {
        ctx.set_shadows((*shadow_factory_r)(ctx, shadow_stats));
        if (*shadow_error) return fail(a.input.empty() ? (*shadow_error)->what() : a.input + ": " + (*shadow_error)->what());
    }
    const bool shadows = ctx.shadows() != nullptr;
    // Exact producers (--aa exact): their VisibleMaps, compared with the first one's afterwards.
    struct ExactMap {
        std::string name;
        double seconds;
        PixelAreas areas;
    };
    std::vector<ExactMap> exact_maps;
    auto run = [&](const std::string& name, AlgoResult& res) -> std::optional<SampleImage> {
        const auto t0 = std::chrono::steady_clock::now();
        Stats st;
        auto prepared = prepare_algorithm(name, scene, a.algo_options, a.threads, st);
        if (!prepared) {
            res.error = prepared.error().what();
            return std::nullopt;
        }
        std::optional<SampleImage> img;
        if (prepared->render) img = prepared->render(ctx, st);
        res.exact_only = !prepared->render;
        res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (prepared->exact && (!a.no_exact || !prepared->render)) {
            const auto e0 = std::chrono::steady_clock::now();
            const VisibleMap map = exact_view(prepared->exact, ctx, {false, a.threads}, st).map;
            const double es = std::chrono::duration<double>(std::chrono::steady_clock::now() - e0).count();
            if (!a.no_exact) exact_maps.push_back({name, es, pixel_areas(map)});
            // An exact producer only: its samples are the map's pixel centres.
            if (!prepared->render) {
                res.seconds = es;
                img = center_samples(map, ctx.shadows() != nullptr);
            }
        }
        return img;
    };

    AlgoResult ref;
    ref.name = "zbuffer";
    const std::optional<SampleImage> zb = run("zbuffer", ref);
    if (!zb) return fail("zbuffer: " + ref.error);
    const ProjectedScene proj = project_scene(ctx);
    const DepthTieRule rule(scene, proj);

    std::vector<AlgoResult> results;
    for (const std::string& name : algos) {
        AlgoResult res;
        res.name = name;
        const std::optional<SampleImage> img = run(name, res);
        if (img) {
            for (int y = 0; y < zb->height; ++y)
                for (int x = 0; x < zb->width; ++x) {
                    const size_t k = size_t(y) * zb->width + x;
                    if (img->id[k] == zb->id[k]) {
                        const bool rs = !zb->shadow.empty() && zb->shadow[k] > 0, as = !img->shadow.empty() && img->shadow[k] > 0;
                        if (shadows && img->id[k] >= 0 && rs != as) {
                            ++res.shadow_differing;
                            if (res.shadow_list.size() < kListed) res.shadow_list.push_back({x, y, img->id[k], rs});
                        }
                        continue;
                    }
                    const Disagreement d{x, y, zb->id[k], img->id[k], rule.classify(x, y, zb->id[k], img->id[k])};
                    ++(d.truth.tie() ? res.ties : res.real);
                    if (res.list.size() < kListed) res.list.push_back(d);
                }
        }
        results.push_back(std::move(res));
    }

    std::vector<CoverageResult> coverage;
    for (size_t e = 1; e < exact_maps.size(); ++e) {
        CoverageResult c;
        c.name = exact_maps[e].name;
        c.seconds = exact_maps[e].seconds;
        const PixelAreas &pa = exact_maps[0].areas, &pb = exact_maps[e].areas;
        for (size_t p = 0; p < pa.size() && p < pb.size(); ++p) {
            std::vector<std::pair<int, double>> all = pa[p];
            for (const auto& kv : pb[p]) all.push_back({kv.first, 0.0});
            std::sort(all.begin(), all.end());
            for (size_t i = 0; i < all.size(); ++i) {
                if (i > 0 && all[i].first == all[i - 1].first) continue;
                const int key = all[i].first;
                double va = 0, vb = 0;
                for (const auto& kv : pa[p]) va += kv.first == key ? kv.second : 0;
                for (const auto& kv : pb[p]) vb += kv.first == key ? kv.second : 0;
                const double d = std::abs(va - vb);
                c.max_diff = std::max(c.max_diff, d);
                if (!(d <= kCoverageTolerance)) {
                    ++c.differing;
                    if (c.list.size() < kListed) {
                        const bool sh = key < kShadowKey / 2;
                        c.list.push_back({int(p % zb->width), int(p / zb->width), sh ? key - kShadowKey : key >= 0 ? key : -2 - key,
                                          !sh && key < 0, sh, va, vb});
                    }
                }
            }
        }
        coverage.push_back(std::move(c));
    }

    // Report: the real disagreements first (up to --max-print per algorithm), then the summary.
    bool failed = false;
    for (const AlgoResult& r : results) {
        if (!r.error.empty()) {
            std::printf("%s: could not run: %s\n", r.name.c_str(), r.error.c_str());
            failed = true;
            continue;
        }
        failed = failed || r.real > 0 || r.shadow_differing > 0;
        int printed = 0;
        for (const ShadowDisagreement& d : r.shadow_list) {
            if (printed >= a.max_print) break;
            std::printf("%s: pixel (%d, %d): facet id %d: zbuffer %s, %s %s: SHADOW DISAGREE\n", r.name.c_str(), d.x, d.y,
                        d.id, d.ref_shadowed ? "shadowed" : "lit", r.name.c_str(), d.ref_shadowed ? "lit" : "shadowed");
            ++printed;
        }
        for (const Disagreement& d : r.list) {
            if (printed >= a.max_print) break;
            if (d.truth.tie() && !a.print_ties) continue;
            std::string exact = d.truth.str();  // "a nearer", "b only", ...: name a and b
            if (exact[0] == 'a' || exact[0] == 'b') exact = (exact[0] == 'a' ? "zbuffer's" : r.name + "'s") + exact.substr(1);
            std::printf("%s: pixel (%d, %d): zbuffer id %d, %s id %d: %s\n", r.name.c_str(), d.x, d.y, d.ref_id,
                        r.name.c_str(), d.id, d.truth.tie() ? "exact depth tie" : ("DISAGREE (exact rule: " + exact + ")").c_str());
            ++printed;
        }
    }
    for (const CoverageResult& c : coverage) {
        failed = failed || c.differing > 0;
        int printed = 0;
        for (const CoverageDiff& d : c.list) {
            if (printed++ >= a.max_print) break;
            std::printf("exact coverage: pixel (%d, %d): %sfacet id %d: %s %.17g px^2, %s %.17g px^2\n", d.x, d.y,
                        d.layer ? "transparent " : d.shadow ? "shadowed part of " : "", d.id, exact_maps[0].name.c_str(), d.a, c.name.c_str(), d.b);
        }
    }
    const size_t samples = size_t(zb->width) * zb->height;
    std::printf("%-14s %10s %12s %10s %10s %10s\n", "algorithm", "seconds", "differing", "ties", "real",
                shadows ? "shadow" : "");
    std::printf("%-14s %10.3f %12s %10s %10s\n", "zbuffer", ref.seconds, "(reference)", "", "");
    for (const AlgoResult& r : results) {
        if (!r.error.empty()) std::printf("%-14s %10s %12s\n", r.name.c_str(), "-", "(failed)");
        else if (shadows)
            std::printf("%-14s %10.3f %12zu %10zu %10zu %10zu\n", r.name.c_str(), r.seconds, r.ties + r.real, r.ties, r.real,
                        r.shadow_differing);
        else std::printf("%-14s %10.3f %12zu %10zu %10zu\n", r.name.c_str(), r.seconds, r.ties + r.real, r.ties, r.real);
    }
    if (!exact_maps.empty()) {
        std::printf("exact coverage (per pixel and facet, tolerance %g px^2):\n", kCoverageTolerance);
        std::printf("  %-12s %10.3f %s\n", exact_maps[0].name.c_str(), exact_maps[0].seconds, "(reference)");
        for (const CoverageResult& c : coverage)
            std::printf("  %-12s %10.3f %zu differing, max difference %.3g px^2\n", c.name.c_str(), c.seconds, c.differing,
                        c.max_diff);
    }
    std::printf("check: %s (%zu facets, %dx%d samples)\n", failed ? "FAIL" : "pass", scene.facets.size(), zb->width,
                zb->height);

    if (!a.json.empty()) {
        Stats j;
        j["avis_version"] = AVIS_VERSION;
        j["input"] = a.input.empty() ? "(demo scene)" : a.input;
        j["camera"] = spec.flags();
        j["size"] = {zb->width, zb->height};
        j["samples"] = samples;
        j["facets"] = scene.facets.size();
        j["reference"] = {{"name", "zbuffer"}, {"seconds", ref.seconds}};
        j["tie_rule"] = "core/depth_tie.hpp: exact ndc depth on the projected facets' planes, rational arithmetic";
        j["shadows"] = shadows ? (shadow_opt->method == ShadowMethod::map ? "map" : "volume") : "none";
        if (shadows) j["shadow_stats"] = shadow_stats;
        j["algorithms"] = Stats::array();
        for (const AlgoResult& r : results) {
            Stats e{{"name", r.name}};
            if (!r.error.empty()) {
                e["error"] = r.error;
            } else {
                if (r.exact_only) e["samples"] = "exact map at pixel centres";
                e["seconds"] = r.seconds;
                e["differing"] = r.ties + r.real;
                e["ties"] = r.ties;
                e["real"] = r.real;
                if (shadows) {
                    e["shadow_differing"] = r.shadow_differing;
                    e["shadow_listed"] = Stats::array();
                    for (const ShadowDisagreement& d : r.shadow_list)
                        e["shadow_listed"].push_back({{"x", d.x}, {"y", d.y}, {"id", d.id}, {"zbuffer_shadowed", d.ref_shadowed}});
                }
                e["listed"] = Stats::array();
                for (const Disagreement& d : r.list)
                    e["listed"].push_back({{"x", d.x}, {"y", d.y}, {"zbuffer_id", d.ref_id}, {"id", d.id},
                                           {"class", d.truth.tie() ? "tie" : "real"}, {"exact", d.truth.str()}});
            }
            j["algorithms"].push_back(e);
        }
        if (!exact_maps.empty()) {
            Stats ex{{"tolerance_px2", kCoverageTolerance}, {"reference", exact_maps[0].name},
                     {"reference_seconds", exact_maps[0].seconds}, {"compared", Stats::array()}};
            for (const CoverageResult& c : coverage) {
                Stats e{{"name", c.name}, {"seconds", c.seconds}, {"differing", c.differing}, {"max_diff_px2", c.max_diff},
                        {"listed", Stats::array()}};
                for (const CoverageDiff& d : c.list)
                    e["listed"].push_back({{"x", d.x}, {"y", d.y}, {"id", d.id}, {"transparent", d.layer},
                                           {"shadowed", d.shadow}, {"reference_area", d.a}, {"area", d.b}});
                ex["compared"].push_back(e);
            }
            j["exact_coverage"] = ex;
        }
        j["pass"] = !failed;
        const Status s = write_file_atomic(a.json, j.dump(2) + "\n");
        if (!s) return fail(s.error().what());
    }
    return failed ? 1 : 0;
}

}  // namespace avis::cli
