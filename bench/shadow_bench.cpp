// Shadow benchmark: the cost of cast shadows against no shadows per visibility algorithm
// (z-buffer, scanline, BSP painter) and per mesh, for the shadow volumes (the counter) and the
// shadow map; and the shadow map's error against the volumes (samples whose light-0 shadow state
// differs) as the map's resolution grows. Each mesh stands on a floor quad, lit by one point light
// above and beside the fitted camera. One sample per pixel; times are the best of --repeat runs;
// ratios (time / time without shadows, same algorithm) are within this one run. Prints JSON with
// the machine and build; --csv FILE adds a table.
// The exact section (--exact-sizes): per mesh and size, the exact render (tiles producer ->
// render_exact) without shadows, and with the object-space fragments of one light
// (bsp/shadow_fragments.hpp): the light pass once (independent of the view), then per view the
// fragments' split; ratios to the render without shadows, with and without the light pass; with
// --exact-volume also the counter's exact split (slow on open meshes) and the largest difference of
// shadowed area per pixel between the two. The light-pass section (--light-pass-facets): the light
// pass of a bumpy sphere of N facets on a floor, time and fragments per piece, next to the BSP build
// of the same scene (wall and CPU seconds). --lights 1,2,4: per mesh, the light pass and the exact
// render per view at the first exact size with that many lights (the staged light turned about the
// vertical through the scene's centre), against no shadows. --methods none,object: the sample
// section's shadow methods (default none,volume,map; object: the fragments computed once per mesh,
// their time in "light_pass_seconds"); --all-algos adds raycast, scanline-zbuf, warnock and depthsort.
//
//   shadow_bench [--meshes DIR] [--size 512] [--map-sizes 256,512,1024,2048,4096] [--repeat N]
//                [--threads N] [--csv FILE] [--quick] [--only MESH_SUBSTRING] [--no-bsp] [--no-floor]
//                [--exact-sizes 512,2048] [--exact-volume] [--light-pass-facets 1000,10000,100000]
//                [--no-samples] [--lights 1,2,4] [--methods none,object] [--all-algos]
#include "core/memory.hpp"
#include "bench_common.hpp"

#include "bsp/shadow_fragments.hpp"
#include "bsp/tiles.hpp"
#include "core/generators.hpp"
#include "core/zbuffer.hpp"
#include "core/exact/exact_render.hpp"
#include "shadowvol/shadowvol.hpp"
#include "scanline/scanline.hpp"
#include "bsp/depthsort.hpp"
#include "core/raycast.hpp"
#include "warnock/warnock.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace avis;
using namespace avis::bench;

namespace {

// A floor quad under the scene (3 times its footprint), as its own object, and a light.
void stage(Scene& s, bool floor) {
    const Bounds b = s.bounds();
    const double d = b.diagonal();
    if (floor) {
        Object o;
        o.name = "floor";
        o.first_facet = s.facets.size();
        o.facet_count = 1;
        const Vec3 c = b.center();
        const double y = b.lo.y - 0.02 * d, r = 1.5 * d;
        Facet f;
        f.id = s.max_id() + 1;
        f.rings = {{{c.x - r, y, c.z - r}, {c.x - r, y, c.z + r}, {c.x + r, y, c.z + r}, {c.x + r, y, c.z - r}}};
        s.facets.push_back(std::move(f));
        s.objects.push_back(o);
    }
    Light l;
    l.position = b.center() + Vec3(0.5, 1.4, 0.9) * d;
    s.lights = {l};
}

size_t differ(const SampleImage& a, const SampleImage& b) {
    size_t n = 0;
    for (size_t k = 0; k < a.shadow.size() && k < b.shadow.size(); ++k) n += (a.shadow[k] > 0.5f) != (b.shadow[k] > 0.5f);
    return n;
}

// Shadowed area of light 0 per pixel of a split map.
std::vector<double> shadowed_area(const VisibleMap& m) {
    std::vector<double> out(m.pixel_count(), 0.0);
    for (size_t p = 0; p < m.pixel_count(); ++p)
        for (uint32_t r = m.begin(p); r < m.end(p); ++r)
            if (m.regions[r].facet >= 0 && (m.regions[r].shadow & 1u)) out[p] += m.area(p, m.regions[r]);
    return out;
}

// The exact section: per size, the exact render without shadows, with the object-space fragments
// (light pass once, split per view) and optionally with the counter's exact split.
nlohmann::ordered_json exact_runs(const Scene& scene, const std::vector<int>& sizes, bool volume, int repeat, int threads) {
    nlohmann::ordered_json out;
    TilesOptions to;
    to.threads = threads;
    const auto t0 = Clock::now();
    auto frag = shadow_fragments(scene, scene.lights);
    const double light_pass = since(t0);
    if (!frag) {
        std::fprintf(stderr, "shadow_bench: %s\n", frag.error().what().c_str());
        return out;
    }
    out["light_pass_seconds"] = light_pass;
    out["fragments"] = fragment_stats(**frag);
    for (int size : sizes) {
        const Camera cam = *make_camera(fit_camera(scene.bounds(), size, size, 40, false), scene.bounds());
        double none = 1e300, split = 1e300, vol = 1e300, split_only = 1e300;
        VisibleMap obj_map, vol_map;
        for (int k = 0; k < repeat; ++k) {
            {  // no shadows
                Stats st;
                const auto t = Clock::now();
                RenderContext ctx(scene, cam, ShadingMode::phong);
                const VisibleMap m = tiles_exact_map(ctx, st, to);
                (void)render_exact(m, ctx, threads);
                none = std::min(none, since(t));
            }
            {  // object-space fragments (computed above, once for every view)
                Stats st;
                const auto t = Clock::now();
                RenderContext ctx(scene, cam, ShadingMode::phong);
                ctx.set_shadows(make_fragment_shadows(ctx, *frag, st));
                const VisibleMap m = tiles_exact_map(ctx, st, to);
                const auto ts = Clock::now();
                obj_map = ctx.shadows()->split(m, ctx, st, threads);
                split_only = std::min(split_only, since(ts));
                (void)render_exact(obj_map, ctx, threads);
                split = std::min(split, since(t));
            }
            if (volume) {
                Stats st;
                const auto t = Clock::now();
                RenderContext ctx(scene, cam, ShadingMode::phong);
                ShadowOptions opt;
                opt.method = ShadowMethod::volume;
                ctx.set_shadows(*make_shadows(ctx, opt, st));
                const VisibleMap m = tiles_exact_map(ctx, st, to);
                vol_map = ctx.shadows()->split(m, ctx, st, threads);
                (void)render_exact(vol_map, ctx, threads);
                vol = std::min(vol, since(t));
            }
        }
        nlohmann::ordered_json r;
        r["size"] = size;
        r["no_shadows_seconds"] = none;
        r["object_view_seconds"] = split;
        r["object_split_seconds"] = split_only;
        r["ratio_per_view"] = split / none;
        r["ratio_with_light_pass"] = (split + light_pass) / none;
        size_t shadowed_regions = 0;
        for (const VisibleRegion& g : obj_map.regions) shadowed_regions += g.facet >= 0 && g.shadow != 0;
        r["regions"] = obj_map.regions.size();
        r["shadowed_regions"] = shadowed_regions;
        std::fprintf(stderr, "exact %5d: none %8.3f s  object %8.3f s (split %.3f s) x%.2f per view, x%.2f with the light pass %.3f s",
                     size, none, split, split_only, split / none, (split + light_pass) / none, light_pass);
        if (volume) {
            r["volume_seconds"] = vol;
            r["volume_ratio"] = vol / none;
            const std::vector<double> a = shadowed_area(obj_map), b = shadowed_area(vol_map);
            double worst = 0;
            for (size_t p = 0; p < a.size(); ++p) worst = std::max(worst, std::abs(a[p] - b[p]));
            r["max_shadowed_area_difference_px2"] = worst;
            std::fprintf(stderr, "  volume %8.3f s x%.2f  max difference %.3g px^2", vol, vol / none, worst);
        }
        std::fprintf(stderr, "\n");
        out["runs"].push_back(r);
    }
    return out;
}

// The light pass and the exact render per view of `scene` with n lights (the staged light turned
// by 2 pi k / n about the vertical through the centre), for each n of `counts`.
nlohmann::ordered_json light_count_runs(const Scene& staged, const std::vector<int>& counts, int size, int repeat, int threads) {
    nlohmann::ordered_json out;
    TilesOptions to;
    to.threads = threads;
    const Camera cam = *make_camera(fit_camera(staged.bounds(), size, size, 40, false), staged.bounds());
    for (int n : counts) {
        Scene scene = staged;
        const Vec3 c = scene.bounds().center();
        const Light l0 = staged.lights.at(0);
        scene.lights.clear();
        for (int k = 0; k < n; ++k) {
            Light l = l0;
            const double a = 2 * M_PI * k / n;
            const Vec3 d = l0.position - c;
            l.position = c + Vec3(std::cos(a) * d.x + std::sin(a) * d.z, d.y, -std::sin(a) * d.x + std::cos(a) * d.z);
            l.intensity = l0.intensity / double(n);
            scene.lights.push_back(l);
        }
        const auto t0 = Clock::now();
        const double c0 = cpu_now();
        auto frag = shadow_fragments(scene, scene.lights);
        const double pass = since(t0), pass_cpu = cpu_now() - c0;
        if (!frag) {
            std::fprintf(stderr, "shadow_bench: %s\n", frag.error().what().c_str());
            return out;
        }
        double none = 1e300, obj = 1e300;
        for (int k = 0; k < repeat; ++k) {  // interleaved: without, with
            for (int with = 0; with < 2; ++with) {
                Stats st;
                const auto t = Clock::now();
                RenderContext ctx(scene, cam, ShadingMode::phong);
                if (with) ctx.set_shadows(make_fragment_shadows(ctx, *frag, st));
                VisibleMap m = tiles_exact_map(ctx, st, to);
                if (with) m = ctx.shadows()->split(m, ctx, st, threads);
                (void)render_exact(m, ctx, threads);
                (with ? obj : none) = std::min(with ? obj : none, since(t));
            }
        }
        nlohmann::ordered_json r;
        r["lights"] = n;
        r["size"] = size;
        r["light_pass_seconds"] = pass;
        r["light_pass_cpu_seconds"] = pass_cpu;
        r["fragments"] = fragment_stats(**frag);
        r["no_shadows_seconds"] = none;
        r["object_view_seconds"] = obj;
        r["ratio_per_view"] = obj / none;
        std::fprintf(stderr, "lights %d: light pass %.3f s (cpu %.3f s)  exact %d: none %.3f s  object %.3f s  x%.2f per view\n", n, pass,
                     pass_cpu, size, none, obj, obj / none);
        out.push_back(r);
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    avis::reuse_freed_memory();
    CommonArgs args;
    int size = 512;
    std::vector<int> map_sizes{256, 512, 1024, 2048, 4096};
    bool floor = true, exact_volume = false, samples = true;
    std::vector<int> exact_sizes, light_pass_facets, light_counts;
    std::vector<std::string> methods{"none", "volume", "map"};
    bool all_algos = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
        if (args.take(a, next)) continue;
        if (a == "--size") size = std::max(16, std::atoi(next().c_str()));
        else if (a == "--map-sizes") map_sizes = parse_list(next());
        else if (a == "--no-floor") floor = false;
        else if (a == "--exact-sizes") exact_sizes = parse_list(next());
        else if (a == "--exact-volume") exact_volume = true;
        else if (a == "--light-pass-facets") light_pass_facets = parse_list(next());
        else if (a == "--no-samples") samples = false;
        else if (a == "--lights") light_counts = parse_list(next());
        else if (a == "--methods") {
            methods.clear();
            std::stringstream ss(next());
            for (std::string t; std::getline(ss, t, ',');) {
                if (t != "none" && t != "volume" && t != "map" && t != "object")
                    return std::fprintf(stderr, "shadow_bench: --methods: unknown method '%s' (none, volume, map, object)\n", t.c_str()), 2;
                methods.push_back(t);
            }
        }
        else if (a == "--all-algos") all_algos = true;
        else {
            std::fprintf(stderr, "usage: shadow_bench [--meshes DIR] [--size N] [--map-sizes 256,1024] [--repeat N] "
                                 "[--threads N] [--csv FILE] [--quick] [--only MESH] [--no-bsp] [--no-floor] [--exact-sizes 512,2048] "
                                 "[--exact-volume] [--light-pass-facets 1000,10000] [--no-samples] [--lights 1,2,4] "
                                 "[--methods none,volume,map,object] [--all-algos]\n");
            return 2;
        }
    }
    if (args.quick) size = 256, args.repeat = 1, map_sizes = {256, 1024, 4096};
    const int repeat = args.repeat, threads = args.threads;
    std::vector<std::string> meshes{"fandisk.off", "bunny00.off", "elephant.off", "armadillo.off", "ChineseDragon-10kv.off"};
    if (args.quick) meshes = {"fandisk.off", "bunny00.off"};

    nlohmann::ordered_json out = header("shadows", args, argc, argv);
    out["size"] = size;
    out["shading"] = "phong";
    std::ostringstream table;
    table << "mesh,facets,algorithm,shadows,map_size,total_seconds,ratio_to_no_shadows,shadow_polygons,"
             "samples_differing_from_volume,fraction_differing\n";
    for (const std::string& m : meshes) {
        if (!args.only.empty() && m.find(args.only) == std::string::npos) continue;
        auto loaded = load_mesh("shadow_bench", args, m);
        if (!loaded) continue;
        Scene scene = std::move(*loaded);
        stage(scene, floor);
        compute_vertex_normals(scene);
        std::vector<Algo> algos{{"zbuffer", [&](const RenderContext& s, Stats& st) { return render_zbuffer(s, st, threads); }}};
        algos.push_back({"scanline", [&](const RenderContext& s, Stats& st) {
                             return render_scanline(s, st, ScanlineMode::span, threads);
                         }});
        if (all_algos) {
            algos.push_back({"raycast", [&](const RenderContext& s, Stats& st) { return render_raycast(s, st, threads); }});
            algos.push_back({"scanline-zbuf", [&](const RenderContext& s, Stats& st) {
                                 return render_scanline(s, st, ScanlineMode::zbuf, threads);
                             }});
            algos.push_back({"warnock", [&](const RenderContext& s, Stats& st) { return render_warnock(s, st, threads); }});
            auto ds = prepare_depthsort(scene);
            if (ds) {
                auto d = std::make_shared<DepthSortInput>(std::move(*ds));
                algos.push_back({"depthsort", [d, threads](const RenderContext& s, Stats& st) { return render_depthsort(*d, s, st, threads); }});
            }
        }
        nlohmann::ordered_json mj;
        mj["mesh"] = m;
        mj["facets"] = scene.facets.size();
        mj["floor"] = floor;
        if (samples) add_bsp(scene, args, mj, algos);  // the sample section's BSP rows only
        const Camera cam = *make_camera(fit_camera(scene.bounds(), size, size, 40, false), scene.bounds());
        struct Run {
            std::string algo, method;
            int map_size;
        };
        std::vector<Run> runs;
        if (!exact_sizes.empty()) mj["exact"] = exact_runs(scene, exact_sizes, exact_volume, repeat, threads);
        if (!light_counts.empty()) mj["light_counts"] = light_count_runs(scene, light_counts, exact_sizes.empty() ? size : exact_sizes[0], repeat, threads);
        if (!samples) {
            out["meshes"].push_back(mj);
            continue;
        }
        auto has = [&](const char* x) { return std::find(methods.begin(), methods.end(), x) != methods.end(); };
        for (const Algo& a : algos) {
            runs.push_back({a.name, "none", 0});
            if (has("volume")) runs.push_back({a.name, "volume", 0});
            if (has("map")) runs.push_back({a.name, "map", 2048});
            if (has("object")) runs.push_back({a.name, "object", 0});
        }
        if (has("map"))
            for (int ms : map_sizes) runs.push_back({"zbuffer", "map", ms});
        std::shared_ptr<const ShadowFragments> frag;
        if (has("object")) {  // once per mesh, for every algorithm and view
            const auto t = Clock::now();
            auto f = shadow_fragments(scene, scene.lights);
            if (!f) {
                std::fprintf(stderr, "shadow_bench: %s\n", f.error().what().c_str());
                return 1;
            }
            frag = *f;
            mj["light_pass_seconds"] = since(t);
        }
        std::map<std::string, double> none_time;  // per algorithm
        SampleImage reference;  // z-buffer with volumes
        for (const Run& r : runs) {
            const Algo& a = *std::find_if(algos.begin(), algos.end(), [&](const Algo& x) { return x.name == r.algo; });
            double best = 1e300;
            Stats keep;
            SampleImage img;
            for (int k = 0; k < repeat; ++k) {
                Stats st;
                const auto t = Clock::now();
                RenderContext ctx(scene, cam, ShadingMode::phong);
                ShadowOptions opt;
                opt.method = *ShadowOptions::parse(r.method);
                if (r.map_size) opt.map_size = r.map_size;
                if (opt.method == ShadowMethod::object) {
                    ctx.set_shadows(make_fragment_shadows(ctx, frag, st));
                } else {
                    auto sh = make_shadows(ctx, opt, st);
                    if (!sh) {
                        std::fprintf(stderr, "shadow_bench: %s\n", sh.error().what().c_str());
                        return 1;
                    }
                    ctx.set_shadows(*sh);
                }
                img = a.render(ctx, st);
                const double s = since(t);
                if (s < best) best = s, keep = st;
            }
            if (r.method == "none") none_time[r.algo] = best;
            const double ratio = best / none_time[r.algo];
            if (r.algo == "zbuffer" && r.method == "volume") reference = img;
            nlohmann::ordered_json rj;
            rj["algorithm"] = r.algo;
            rj["shadows"] = r.method;
            if (r.map_size) rj["map_size"] = r.map_size;
            rj["total_seconds"] = best;
            rj["ratio_to_no_shadows"] = ratio;
            if (keep.contains("shadows")) rj["shadow_stats"] = keep["shadows"];
            long long polys = keep.contains("shadows") && keep["shadows"].contains("polygons")
                                  ? keep["shadows"]["polygons"].get<long long>()
                                  : 0;
            size_t d = 0;
            double frac = 0;
            if (r.method != "none" && !reference.shadow.empty()) {
                d = differ(img, reference);
                frac = double(d) / img.shadow.size();
                rj["samples_differing_from_volume"] = d;
                rj["fraction_differing"] = frac;
            }
            mj["runs"].push_back(rj);
            table << m << "," << scene.facets.size() << "," << r.algo << "," << r.method << "," << r.map_size << ","
                  << best << "," << ratio << "," << polys << "," << d << "," << frac << "\n";
            std::fprintf(stderr, "%-24s %-9s %-7s %5d  %8.3f s  x%.2f  differ %zu\n", m.c_str(), r.algo.c_str(),
                         r.method.c_str(), r.map_size, best, ratio, d);
        }
        out["meshes"].push_back(mj);
    }
    for (int n : light_pass_facets) {
        Scene sc = gen::bumpy_sphere(n);
        stage(sc, true);
        const auto t = Clock::now();
        const double c0 = cpu_now();
        auto f = shadow_fragments(sc, sc.lights);
        const double sec = since(t), cpu = cpu_now() - c0;
        if (!f) {
            std::fprintf(stderr, "shadow_bench: %s\n", f.error().what().c_str());
            return 1;
        }
        nlohmann::ordered_json lj = fragment_stats(**f);
        lj["facets"] = sc.facets.size();
        lj["seconds"] = sec;
        lj["cpu_seconds"] = cpu;
        double bsp = 0, bsp_cpu = 0;
        if (args.use_bsp) {  // the BSP build of the same scene, for the ratio
            const auto tb = Clock::now();
            const double cb = cpu_now();
            auto b = build_bsp(sc);
            bsp = since(tb), bsp_cpu = cpu_now() - cb;
            lj["bsp_build_seconds"] = bsp;
            lj["bsp_build_cpu_seconds"] = bsp_cpu;
            if (b) lj["bsp_fragments"] = b->fragments.size();
        }
        std::fprintf(stderr, "light pass bumpy:%-8d %8zu facets %8.3f s (cpu %.3f s)  %.3f fragments per piece  bsp build %.3f s (cpu %.3f s)\n",
                     n, sc.facets.size(), sec, cpu, lj["fragments_per_piece"].get<double>(), bsp, bsp_cpu);
        out["light_pass"].push_back(lj);
    }
    std::cout << out.dump(2) << "\n";
    if (!args.csv.empty()) std::ofstream(args.csv) << table.str();
    return 0;
}
