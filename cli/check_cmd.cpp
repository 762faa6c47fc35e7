// `avis check INPUT` (issue 7): renders the input at the pinned camera with every sample
// algorithm at one sample per pixel, compares the ids with the z-buffer's (the reference) sample
// by sample, and sorts each disagreement into an exact depth tie or a real disagreement by the
// exact rule of core/depth_tie.hpp. Exit code: 0 when every disagreement is a tie, 1 otherwise,
// 2 for bad flags.
#include "cli/commands.hpp"
#include "cli/parse.hpp"

#include "core/depth_tie.hpp"
#include "core/image.hpp"
#include "core/io.hpp"
#include "core/samples.hpp"
#include "core/shading.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

namespace avis::cli {

namespace {

struct Disagreement {
    int x, y, ref_id, id;
    SampleTruth truth;
};

struct AlgoResult {
    std::string name;
    double seconds = 0;
    std::string error;  // the algorithm could not run (prepare failed)
    size_t ties = 0, real = 0;
    std::vector<Disagreement> list;  // the first kListed
};

constexpr size_t kListed = 1000;

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= s.size()) {
        const size_t comma = s.find(',', start);
        const std::string part = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!part.empty()) out.push_back(part);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

}  // namespace

int cmd_check(const CheckArgs& a) {
    auto view = parse_camera_flags(a);
    if (!view) return fail(view.error().what(), 2);
    if (!a.json.empty()) {
        if (extension(a.json) != "json") return fail("--json '" + a.json + "': unsupported extension (use .json)", 2);
        const std::filesystem::path dir = std::filesystem::path(a.json).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir)) return fail("--json '" + a.json + "': no such directory", 2);
    }
    if (a.max_print < 0) return fail("--max-print must be >= 0", 2);
    const std::vector<std::string> known = algorithm_names();
    std::vector<std::string> algos = a.algos.empty() ? known : split_list(a.algos);
    for (const std::string& n : algos)
        if (std::find(known.begin(), known.end(), n) == known.end()) {
            Stats ignored;
            Scene empty;
            return fail(prepare_algorithm(n, empty, a.algo_options, a.threads, ignored).error().what(), 2);
        }
    algos.erase(std::remove(algos.begin(), algos.end(), "zbuffer"), algos.end());

    Scene scene;
    if (a.input.empty()) {
        scene = demo_scene();
    } else {
        auto s = load_input(a.input);
        if (!s) return fail(s.error().what());
        scene = std::move(*s);
    }
    const Bounds bounds = scene.bounds();
    bool fitted = false;
    const CameraSpec spec = choose_camera(*view, scene, bounds, fitted);
    auto cam = make_camera(spec, bounds);
    if (!cam) return fail(cam.error().what(), 2);
    if (!a.quiet) std::printf("camera: %s\n", spec.flags().c_str());

    const Shader shader(scene, *cam, ShadingMode::flat);
    auto run = [&](const std::string& name, AlgoResult& res) -> std::optional<SampleImage> {
        const auto t0 = std::chrono::steady_clock::now();
        Stats st;
        auto prepared = prepare_algorithm(name, scene, a.algo_options, a.threads, st);
        if (!prepared) {
            res.error = prepared.error().what();
            return std::nullopt;
        }
        SampleImage img = prepared->render(shader, st);
        res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return img;
    };

    AlgoResult ref;
    ref.name = "zbuffer";
    const std::optional<SampleImage> zb = run("zbuffer", ref);
    if (!zb) return fail("zbuffer: " + ref.error);
    const ProjectedScene proj = project_scene(shader);
    const DepthTieRule rule(proj);

    std::vector<AlgoResult> results;
    for (const std::string& name : algos) {
        AlgoResult res;
        res.name = name;
        const std::optional<SampleImage> img = run(name, res);
        if (img) {
            for (int y = 0; y < zb->height; ++y)
                for (int x = 0; x < zb->width; ++x) {
                    const size_t k = size_t(y) * zb->width + x;
                    if (img->id[k] == zb->id[k]) continue;
                    const Disagreement d{x, y, zb->id[k], img->id[k], rule.classify(x, y, zb->id[k], img->id[k])};
                    ++(d.truth.tie() ? res.ties : res.real);
                    if (res.list.size() < kListed) res.list.push_back(d);
                }
        }
        results.push_back(std::move(res));
    }

    // Report: the real disagreements first (up to --max-print per algorithm), then the summary.
    bool failed = false;
    for (const AlgoResult& r : results) {
        if (!r.error.empty()) {
            std::printf("%s: could not run: %s\n", r.name.c_str(), r.error.c_str());
            failed = true;
            continue;
        }
        failed = failed || r.real > 0;
        int printed = 0;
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
    const size_t samples = size_t(zb->width) * zb->height;
    std::printf("%-14s %10s %12s %10s %10s\n", "algorithm", "seconds", "differing", "ties", "real");
    std::printf("%-14s %10.3f %12s %10s %10s\n", "zbuffer", ref.seconds, "(reference)", "", "");
    for (const AlgoResult& r : results) {
        if (!r.error.empty()) std::printf("%-14s %10s %12s\n", r.name.c_str(), "-", "(failed)");
        else std::printf("%-14s %10.3f %12zu %10zu %10zu\n", r.name.c_str(), r.seconds, r.ties + r.real, r.ties, r.real);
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
        j["algorithms"] = Stats::array();
        for (const AlgoResult& r : results) {
            Stats e{{"name", r.name}};
            if (!r.error.empty()) {
                e["error"] = r.error;
            } else {
                e["seconds"] = r.seconds;
                e["differing"] = r.ties + r.real;
                e["ties"] = r.ties;
                e["real"] = r.real;
                e["listed"] = Stats::array();
                for (const Disagreement& d : r.list)
                    e["listed"].push_back({{"x", d.x}, {"y", d.y}, {"zbuffer_id", d.ref_id}, {"id", d.id},
                                           {"class", d.truth.tie() ? "tie" : "real"}, {"exact", d.truth.str()}});
            }
            j["algorithms"].push_back(e);
        }
        j["pass"] = !failed;
        const Status s = write_file_atomic(a.json, j.dump(2) + "\n");
        if (!s) return fail(s.error().what());
    }
    return failed ? 1 : 0;
}

}  // namespace avis::cli
