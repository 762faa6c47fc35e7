// `avis draw INPUT -o out.svg|out.pdf`: the exact hidden-line drawing of a mesh or scene
// (core/exact/hidden_lines.hpp).
#include "cli/commands.hpp"

#include "api/parse.hpp"
#include "core/camera.hpp"
#include "core/exact/hidden_lines.hpp"
#include "core/io/image.hpp"
#include "core/io/io.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace avis::cli {

namespace {
// Whether two output paths name the same file (also through different spellings of one path).
bool same_file(const std::string& x, const std::string& y) {
    if (x == y) return true;
    std::error_code ex, ey;
    const auto cx = std::filesystem::weakly_canonical(x, ex), cy = std::filesystem::weakly_canonical(y, ey);
    return !ex && !ey && cx == cy;
}
}  // namespace

int cmd_draw(const DrawArgs& a) {
    // Every flag checked before any work.
    if (a.input.empty()) return fail("draw: an INPUT mesh or scene file is needed", 2);
    if (a.output.empty()) return fail("draw: -o out.svg or out.pdf is needed", 2);
    for (const std::string& e : {check_output("-o", a.output, {"svg", "pdf"}), check_output("--stats", a.stats, {"json"})})
        if (!e.empty()) return fail(e, 2);
    if (!a.stats.empty() && same_file(a.output, a.stats))
        return fail("-o and --stats name the same file '" + a.output + "'", 2);
    const std::string ext = extension(a.output);
    if (ext == "pdf" && !lines_pdf_available())
        return fail("-o '" + a.output + "': PDF output needs cairo: this avis was built without it (install libcairo2-dev and reconfigure)", 2);
    if (!(a.crease_angle >= 0 && a.crease_angle <= 180))
        return fail("--crease-angle must be between 0 and 180 degrees", 2);
    if (!(a.stroke_width > 0 && std::isfinite(a.stroke_width))) return fail("--stroke-width must be > 0", 2);
    if (a.precision < -1 || a.precision > 17) return fail("--precision must be -1 (shortest exact) or 0..17", 2);
    if (a.threads < 0) return fail("--threads must be >= 0", 2);
    auto flags = parse_camera_flags(a);
    if (!flags) return fail(flags.error().what(), 2);

    Stats stats;
    stats["time"] = Stats::object();
    const auto t0 = std::chrono::steady_clock::now();
    auto s = load_input(a.input);
    if (!s) return fail(s.error().what());
    const Scene& scene = *s;
    stats["time"]["load"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const std::string& w : scene.report.warnings)
        if (!a.quiet) std::fprintf(stderr, "avis: warning: %s\n", w.c_str());
    const Bounds bounds = scene.bounds();
    bool fitted = false;
    const CameraSpec spec = choose_camera(*flags, scene, bounds, fitted);
    if (fitted && !a.quiet) std::printf("camera: %s\n", spec.flags().c_str());
    auto cam = make_camera(spec, bounds);
    if (!cam) return fail(cam.error().what(), 2);

    LineOptions opt;
    opt.crease_angle = a.crease_angle;
    opt.hidden = a.hidden;
    opt.intersections = !a.no_intersections;
    opt.threads = a.threads;
    const auto t1 = std::chrono::steady_clock::now();
    const LineDrawing d = draw_lines(scene, *cam, opt, &stats);
    stats["time"]["draw"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    LineStyle style;
    style.stroke_width = a.stroke_width;
    style.precision = a.precision;
    const auto t2 = std::chrono::steady_clock::now();
    // Each output written atomically, the drawing first; when the statistics then fail, the drawing
    // is removed again (no partial output).
    const Status w = ext == "pdf" ? write_lines_pdf(a.output, d, style) : write_lines_svg(a.output, d, style);
    if (!w) return fail(w.error().what());
    stats["time"]["write"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
    if (!a.stats.empty()) {
        stats["input"] = a.input;
        stats["facets"] = scene.facets.size();
        stats["camera"] = spec.flags();
        if (auto st = write_file_atomic(a.stats, stats.dump(2) + "\n"); !st) {
            std::error_code ec;
            std::filesystem::remove(a.output, ec);
            return fail(st.error().what());
        }
    }
    if (!a.quiet) {
        size_t nv = 0, nh = 0;
        for (const Stroke& k : d.strokes) (k.visible ? nv : nh) += 1;
        std::printf("%s: %zu visible strokes (%.1f px)", a.output.c_str(), nv, d.visible_length);
        if (a.hidden) std::printf(", %zu hidden (%.1f px)", nh, d.hidden_length);
        std::printf(", drawn in %.3f s\n", stats["time"]["draw"].get<double>());
    }
    return 0;
}

}  // namespace avis::cli
