#include "api/check.hpp"

#include "api/parse.hpp"

#include "bsp/tiles.hpp"
#include "core/zbuffer.hpp"
#include "core/exact/pipeline.hpp"
#include "core/samples.hpp"
#include "core/shading.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>

namespace avis::api {

namespace {

constexpr size_t kListed = 1000;
// Shadows compared by default (when shadowvol/ is built).
constexpr const char* kDefaultShadows = "volume";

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

}  // namespace

bool CheckReport::pass() const {
    for (const AlgoResult& r : results)
        if (!r.error.empty() || r.real > 0 || r.shadow_differing > 0) return false;
    for (const CoverageResult& c : coverage)
        if (c.differing > 0) return false;
    return shadow_methods.area_differing == 0 && texture_id_differences <= 0;
}

Result<CheckPlan> plan_check(const CheckSettings& s) {
    CheckPlan p;
    p.settings = s;
    auto view = parse_camera_flags(s);
    if (!view) return view.error();
    p.camera = *view;
    if (s.threads < 0) return Error{"", 0, "--threads must be >= 0"};
    auto algo_list = parse_algorithm_list(s.algos);
    if (!algo_list) return algo_list.error();
    p.algos = std::move(*algo_list);
    p.algos.erase(std::remove(p.algos.begin(), p.algos.end(), "zbuffer"), p.algos.end());
    const ShadowOptions defaults;
    auto shadow_opt = parse_shadow_options(s.shadows.empty() ? kDefaultShadows : s.shadows, defaults.bias, defaults.map_size);
    if (!shadow_opt) return shadow_opt.error();
    p.shadow = *shadow_opt;
    p.shadows_asked = !s.shadows.empty();
    if (auto f = shadow_factory(p.shadow, std::make_shared<std::optional<Error>>()); !f && p.shadows_asked) return f.error();
    auto lights = parse_lights(s.lights);
    if (!lights) return lights.error();
    p.lights = std::move(*lights);
    return p;
}

Result<CheckReport> run_check(const CheckPlan& plan, const Scene& scene, const std::string& input) {
    auto shadow_error = std::make_shared<std::optional<Error>>();
    auto shadow_factory_r = shadow_factory(plan.shadow, shadow_error);
    if (!shadow_factory_r) shadow_factory_r = ShadowFactory{};  // the default, when this build has no shadows
    const Bounds bounds = scene.bounds();
    bool fitted = false;
    const CameraSpec spec = choose_camera(plan.camera, scene, bounds, fitted);
    auto cam = make_camera(spec, bounds);
    if (!cam) return cam.error();
    CheckReport rep;
    rep.spec = spec;
    rep.facets = scene.facets.size();

    RenderContext ctx(scene, *cam, ShadingMode::flat);
    Stats shadow_stats;
    if (*shadow_factory_r) {
        ctx.set_shadows((*shadow_factory_r)(ctx, shadow_stats));
        if (*shadow_error) return Error{"", 0, input.empty() ? (*shadow_error)->what() : input + ": " + (*shadow_error)->what()};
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
        auto prepared = prepare_algorithm(name, scene, plan.settings.algo_options, plan.settings.threads, st);
        if (!prepared) {
            res.error = prepared.error().what();
            return std::nullopt;
        }
        std::optional<SampleImage> img;
        if (prepared->render) img = prepared->render(ctx, st);
        res.exact_only = !prepared->render;
        res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (prepared->exact && (!plan.settings.no_exact || !prepared->render)) {
            const auto e0 = std::chrono::steady_clock::now();
            const VisibleMap map = exact_view(prepared->exact, ctx, {false, plan.settings.threads}, st).map;
            const double es = std::chrono::duration<double>(std::chrono::steady_clock::now() - e0).count();
            if (!plan.settings.no_exact) exact_maps.push_back({name, es, pixel_areas(map)});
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
    if (!zb) return Error{"", 0, "zbuffer: " + ref.error};
    const ProjectedScene proj = project_scene(ctx);
    const DepthTieRule rule(scene, proj);
    if (ctx.textured()) {  // the ids without the textures: the same samples
        Scene plain = scene;
        for (Material& m : plain.materials) m.texture = -1;
        RenderContext pctx(plain, *cam, ShadingMode::flat);
        Stats st;
        const SampleImage p = render_zbuffer(pctx, st, plan.settings.threads);
        rep.texture_id_differences = 0;
        for (size_t k = 0; k < p.id.size() && k < zb->id.size(); ++k) rep.texture_id_differences += p.id[k] != zb->id[k];
    }

    std::vector<AlgoResult> results;
    for (const std::string& name : plan.algos) {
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
    // The shadow methods against each other when object-space shadows are asked for (the
    // default check, with the counter, does not pay the light pass).
    if (shadows && !exact_maps.empty() && plan.shadow.method == ShadowMethod::object) {
        const auto t0 = std::chrono::steady_clock::now();
        ShadowMethodsResult& m = rep.shadow_methods;
        m.ran = true;
        Stats st;
        std::optional<Error> failed;
        auto other = [&](ShadowMethod method) -> ShadowsPtr {
            ShadowOptions o = plan.shadow;
            o.method = method;
            auto err = std::make_shared<std::optional<Error>>();
            auto f = shadow_factory(o, err);
            ShadowsPtr made = f && *f ? (*f)(ctx, st) : nullptr;
            if (!made && !failed) failed = !f ? f.error() : *err ? **err : Error{"", 0, "shadows: no shadow method"};
            return made;
        };
        const ShadowsPtr vol = other(ShadowMethod::volume);
        const ShadowsPtr map = other(ShadowMethod::map);
        if (failed) return Error{"", 0, input.empty() ? failed->what() : input + ": " + failed->what()};
        const Shadows& V = *vol;
        const Shadows& O = *ctx.shadows();  // the plan's: object
        TilesOptions topt;
        topt.threads = plan.settings.threads;
        const VisibleMap exact = tiles_exact_map(ctx, st, topt);
        const VisibleMap a = V.split(exact, ctx, st, plan.settings.threads), b = O.split(exact, ctx, st, plan.settings.threads);
        const int L = int(std::min<size_t>(ctx.lights().size(), kMaxShadowLights));
        // Shadowed area per (pixel, light, facet); both maps come from the same regions.
        auto areas = [&](const VisibleMap& vm) {
            std::vector<std::map<std::pair<int, int>, double>> out(vm.pixel_count());
            for (size_t p = 0; p < vm.pixel_count(); ++p)
                for (uint32_t r = vm.begin(p); r < vm.end(p); ++r) {
                    const VisibleRegion& g = vm.regions[r];
                    if (g.facet < 0) continue;
                    for (int j = 0; j < L; ++j) out[p][{j, g.id}] += (g.shadow >> j & 1u) ? vm.area(p, g) : 0.0;
                }
            return out;
        };
        const auto pa = areas(a), pb = areas(b);
        for (size_t p = 0; p < pa.size(); ++p)
            for (const auto& [key, va] : pa[p]) {
                const auto it = pb[p].find(key);
                const double vb = it == pb[p].end() ? 0.0 : it->second;
                const double d = std::abs(va - vb);
                m.area_max_diff = std::max(m.area_max_diff, d);
                if (!(d <= kCoverageTolerance)) {
                    ++m.area_differing;
                    if (m.list.size() < kListed)
                        m.list.push_back({int(p % exact.width), int(p / exact.width), key.second, false, true, va, vb});
                }
            }
        // Samples: the z-buffer's light-0 mask with each method (the reference run used the plan's).
        auto mask = [&](const ShadowsPtr& s) {
            RenderContext c(scene, *cam, ShadingMode::flat);
            c.set_shadows(s);
            return render_zbuffer(c, st, plan.settings.threads);
        };
        const SampleImage iv = mask(vol), &io = *zb;
        auto differ = [&](const SampleImage& x, const SampleImage& y) {
            size_t n = 0;
            for (size_t k = 0; k < x.shadow.size() && k < y.shadow.size(); ++k)
                n += x.id[k] >= 0 && (x.shadow[k] > 0) != (y.shadow[k] > 0);
            return n;
        };
        m.samples_volume_vs_object = differ(iv, io);
        if (map) m.samples_map_vs_object = differ(mask(map), io);
        m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    rep.width = zb->width;
    rep.height = zb->height;
    rep.shadows = shadows;
    rep.shadow_method = plan.shadow.method;
    rep.shadow_stats = std::move(shadow_stats);
    rep.reference = std::move(ref);
    rep.results = std::move(results);
    rep.has_exact = !exact_maps.empty();
    if (rep.has_exact) {
        rep.exact_reference = exact_maps[0].name;
        rep.exact_reference_seconds = exact_maps[0].seconds;
    }
    rep.coverage = std::move(coverage);
    return rep;
}

Stats check_json(const CheckReport& rep, const std::string& input) {

    Stats j;
    j["avis_version"] = AVIS_VERSION;
    j["input"] = input.empty() ? "(demo scene)" : input;
    j["camera"] = rep.spec.flags();
    j["size"] = {rep.width, rep.height};
    j["samples"] = size_t(rep.width) * rep.height;
    j["facets"] = rep.facets;
    if (rep.texture_id_differences >= 0) j["texture_id_differences"] = rep.texture_id_differences;
    j["reference"] = {{"name", "zbuffer"}, {"seconds", rep.reference.seconds}};
    j["tie_rule"] = "core/depth_tie.hpp: exact ndc depth on the projected facets' planes, rational arithmetic";
    j["shadows"] = !rep.shadows                                  ? "none"
                   : rep.shadow_method == ShadowMethod::map    ? "map"
                   : rep.shadow_method == ShadowMethod::object ? "object"
                                                               : "volume";
    if (rep.shadows) j["shadow_stats"] = rep.shadow_stats;
    if (rep.shadow_methods.ran) {
        const ShadowMethodsResult& m = rep.shadow_methods;
        Stats e;
        e["exact_area_differing"] = m.area_differing;
        e["exact_area_max_difference"] = m.area_max_diff;
        e["samples_volume_vs_object"] = m.samples_volume_vs_object;
        e["samples_map_vs_object"] = m.samples_map_vs_object;
        e["seconds"] = m.seconds;
        for (const CoverageDiff& d : m.list)
            e["listed"].push_back({{"x", d.x}, {"y", d.y}, {"id", d.id}, {"volume_area", d.a}, {"object_area", d.b}});
        j["shadow_methods"] = e;
    }
    j["algorithms"] = Stats::array();
    for (const AlgoResult& r : rep.results) {
        Stats e{{"name", r.name}};
        if (!r.error.empty()) {
            e["error"] = r.error;
        } else {
            if (r.exact_only) e["samples"] = "exact map at pixel centres";
            e["seconds"] = r.seconds;
            e["differing"] = r.ties + r.real;
            e["ties"] = r.ties;
            e["real"] = r.real;
            if (rep.shadows) {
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
    if (rep.has_exact) {
        Stats ex{{"tolerance_px2", kCoverageTolerance}, {"reference", rep.exact_reference},
                 {"reference_seconds", rep.exact_reference_seconds}, {"compared", Stats::array()}};
        for (const CoverageResult& c : rep.coverage) {
            Stats e{{"name", c.name}, {"seconds", c.seconds}, {"differing", c.differing}, {"max_diff_px2", c.max_diff},
                    {"listed", Stats::array()}};
            for (const CoverageDiff& d : c.list)
                e["listed"].push_back({{"x", d.x}, {"y", d.y}, {"id", d.id}, {"transparent", d.layer},
                                       {"shadowed", d.shadow}, {"reference_area", d.a}, {"area", d.b}});
            ex["compared"].push_back(e);
        }
        j["exact_coverage"] = ex;
    }
    j["pass"] = rep.pass();
    return j;
}

}  // namespace avis::api
