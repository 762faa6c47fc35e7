// `avis check INPUT`: the check of api/check.hpp (every sample algorithm against the z-buffer at one
// sample per pixel, exact depth ties told apart; the exact producers against each other; the shadow
// masks), printed: the real disagreements first (up to --max-print per algorithm), then a summary
// table; --json writes the whole report. Exit code: 0 when every id disagreement is a tie, the
// shadow masks agree and the exact coverage agrees, 1 otherwise, 2 for bad flags.
#include "cli/commands.hpp"
#include "api/check.hpp"
#include "api/parse.hpp"

#include "core/io/image.hpp"

#include <cstdio>

namespace avis::cli {

int cmd_check(const CheckArgs& a) {
    auto plan = plan_check(a);
    if (!plan) return fail(plan.error().what(), 2);
    {
        const std::string e = check_output("--json", a.json, {"json"});
        if (!e.empty()) return fail(e, 2);
    }
    if (a.max_print < 0) return fail("--max-print must be >= 0", 2);
    auto loaded = load_scene(a.input, plan->lights, false);
    if (!loaded) return fail(loaded.error().what());
    const Scene scene = std::move(*loaded);
    {  // a camera error is a flag error
        bool fitted = false;
        const Bounds bounds = scene.bounds();
        if (auto cam = make_camera(choose_camera(plan->camera, scene, bounds, fitted), bounds); !cam)
            return fail(cam.error().what(), 2);
    }
    auto report = run_check(*plan, scene, a.input);
    if (!report) return fail(report.error().what());
    const CheckReport& rep = *report;
    if (!a.quiet) std::printf("camera: %s\n", rep.spec.flags().c_str());

    // Report: the real disagreements first (up to --max-print per algorithm), then the summary.
    bool failed = false;
    for (const AlgoResult& r : rep.results) {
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
    for (const CoverageResult& c : rep.coverage) {
        failed = failed || c.differing > 0;
        int printed = 0;
        for (const CoverageDiff& d : c.list) {
            if (printed++ >= a.max_print) break;
            std::printf("exact coverage: pixel (%d, %d): %sfacet id %d: %s %.17g px^2, %s %.17g px^2\n", d.x, d.y,
                        d.layer ? "transparent " : d.shadow ? "shadowed part of " : "", d.id, rep.exact_reference.c_str(), d.a, c.name.c_str(), d.b);
        }
    }
        std::printf("%-14s %10s %12s %10s %10s %10s\n", "algorithm", "seconds", "differing", "ties", "real",
                rep.shadows ? "shadow" : "");
    std::printf("%-14s %10.3f %12s %10s %10s\n", "zbuffer", rep.reference.seconds, "(reference)", "", "");
    for (const AlgoResult& r : rep.results) {
        if (!r.error.empty()) std::printf("%-14s %10s %12s\n", r.name.c_str(), "-", "(failed)");
        else if (rep.shadows)
            std::printf("%-14s %10.3f %12zu %10zu %10zu %10zu\n", r.name.c_str(), r.seconds, r.ties + r.real, r.ties, r.real,
                        r.shadow_differing);
        else std::printf("%-14s %10.3f %12zu %10zu %10zu\n", r.name.c_str(), r.seconds, r.ties + r.real, r.ties, r.real);
    }
    if (rep.has_exact) {
        std::printf("exact coverage (per pixel and facet, tolerance %g px^2):\n", kCoverageTolerance);
        std::printf("  %-12s %10.3f %s\n", rep.exact_reference.c_str(), rep.exact_reference_seconds, "(reference)");
        for (const CoverageResult& c : rep.coverage)
            std::printf("  %-12s %10.3f %zu differing, max difference %.3g px^2\n", c.name.c_str(), c.seconds, c.differing,
                        c.max_diff);
    }
    if (rep.shadow_methods.ran) {
        const ShadowMethodsResult& m = rep.shadow_methods;
        failed = failed || m.area_differing > 0;
        int printed = 0;
        for (const CoverageDiff& d : m.list) {
            if (printed++ >= a.max_print) break;
            std::printf("shadow methods: pixel (%d, %d): facet id %d: shadowed %.17g px^2 by the volumes, %.17g px^2 by the fragments\n",
                        d.x, d.y, d.id, d.a, d.b);
        }
        std::printf("shadow methods (%.3f s): exact shadowed area volume vs object: %zu differing, max difference %.3g px^2; "
                    "z-buffer samples differing from object: volume %zu, map %zu\n",
                    m.seconds, m.area_differing, m.area_max_diff, m.samples_volume_vs_object, m.samples_map_vs_object);
    }
    failed = failed || rep.texture_id_differences > 0;
    if (rep.texture_id_differences >= 0)
        std::printf("textures: %lld samples whose id differs without them\n", rep.texture_id_differences);
    std::printf("check: %s (%zu facets, %dx%d samples)\n", failed ? "FAIL" : "pass", rep.facets, rep.width, rep.height);
    if (!a.json.empty()) {
        const Status s = write_file_atomic(a.json, check_json(rep, a.input).dump(2) + "\n");
        if (!s) return fail(s.error().what());
    }
    return failed ? 1 : 0;
}

}  // namespace avis::cli
