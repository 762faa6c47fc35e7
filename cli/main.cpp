// avis: the command line. A thin layer: parse flags, call the libraries, print errors.
#include "cli/commands.hpp"
#include "core/memory.hpp"
#include "scaleout/group.hpp"

#include <CLI/CLI.hpp>

#include <tbb/global_control.h>

#include <cstdlib>
#include <iostream>
#include <sstream>
#include <thread>
#include <memory>

using namespace avis::cli;

int main(int argc, char** argv) {
    avis::reuse_freed_memory();
    CLI::App app{"avis: exact hidden-surface rendering (z-buffer, BSP, scanline, shadow volumes, exact coverage)"};
    app.require_subcommand(0, 1);
    app.set_version_flag("--version", std::string("avis ") + AVIS_VERSION);

    RenderArgs r;
    CLI::App* render = app.add_subcommand("render", "Render a mesh or scene file (no INPUT: the built-in demo)");
    render->add_option("input", r.input, "Mesh (.obj .off .ply .stl .om) or scene file (.json)");
    render->add_option("-o,--output", r.output, "Output image: .png (8-bit sRGB), .pfm (linear float), .exr (linear half or float, with --layers), .svg (--aa exact)")->capture_default_str();
    std::string algos;
    for (const auto& n : algorithm_names()) algos += (algos.empty() ? "" : "|") + n;
    render->add_option("--algo", r.algo,
                       "Visibility algorithm: " + algos + " (default: " + default_algorithm(false) +
                           "; with --aa exact: " + default_algorithm(true) + ")");
    render->add_option("--aa", r.aa, "Antialiasing: none | ssaa:N | bartlett:N | exact")->capture_default_str();
    render->add_option("--shading", r.shading, "flat | gouraud | phong")->capture_default_str();
    render->add_option("--texture-filter", r.texture_filter, "none | bilinear | mipmap | ripmap | sat | exact")->capture_default_str();
    add_camera_options(*render, r);
    render->add_option("--light", r.lights, "Point light X,Y,Z[,I] (repeatable; replaces the scene's lights)");
    render->add_option("--alpha", r.alpha, "Write the covered fraction per pixel (.pfm)");
    render->add_option("--ids", r.ids, "Write the facet id at each pixel centre, or -1 (.pfm)");
    render->add_option("--depth", r.depth, "Write the view-space depth of the nearest facet at each pixel centre, or inf (.pfm)");
    render->add_option("--layers", r.layers, "With -o F.exr: also write these layers: ids,depth,alpha,shadow (id, Z, A, shadow)");
    render->add_option("--exr-type", r.exr_type, "With -o F.exr: half | float colour channels")->capture_default_str();
    render->add_option("--areas", r.areas, "With --aa exact: write the exact visible area of every facet id (.csv)");
    render->add_option("--stats", r.stats, "Write what the run did and the time of each phase (.json)");
    render->add_option("--threads", r.threads, "Worker threads (0: all cores); the output does not depend on it")->capture_default_str();
    render->add_flag("-q,--quiet", r.quiet, "No progress bar, no camera line");
    render->add_option("--bsp-heuristic", r.algo_options.bsp_heuristic, "BSP partition choice: first | random | minsplit:K | balanced");
    render->add_flag("--cull-back-faces", r.algo_options.cull_back_faces,
                     "--aa exact --algo bsp: skip the back faces of closed, outward objects seen from outside "
                     "(exact facing; assumes the surfaces do not intersect themselves)");
    render->add_option("--views", r.views, "Render N views orbiting the target from one prepared scene (out-000.png, ...)");
    render->add_option("--tiles", r.tiles,
                       "With --aa exact: render each image as N bands of whole rows, tasks of their own (spread over the ranks of "
                       "an MPI launch); the same pixels");
    render->add_option("--bsp", r.bsp_file, "With --algo bsp: use this saved BSP tree of the scene (avis bsp INPUT --save F.bsp)");
    render->add_option("--share", r.share,
                       "Under mpirun with --algo bsp: rebuild (every rank builds the tree) | broadcast (rank 0 builds and sends it)")
        ->capture_default_str();
    render->add_option("--shadows", r.shadows, "Cast shadows: none | volume (shadow volumes, exact with --aa exact) | map | object (lit and shadowed fragments per light in object space, once per scene)")
        ->capture_default_str();
    render->add_option("--shadow-bias", r.shadow_bias, "Shadow map depth bias (fraction of the light's depth range)")
        ->capture_default_str();
    render->add_option("--shadow-map-size", r.shadow_map_size, "Shadow map resolution per side")->capture_default_str();
    render->add_option("--shadow-mask", r.shadow_mask,
                       "Write the fraction of each pixel covered and in the shadow of the first light (.pfm)");
    render->add_option("--shadow-counts", r.shadow_counts,
                       "Write the shadow-volume counter's terms for the first light at each pixel centre (any --shadows): "
                       "F.pfm, 3 channels: C0 (volumes holding the start of the pixel's ray), the shadow polygons in "
                       "front of the visible point facing the eye (+1) and facing away (-1); F-hidden.pfm, 1 channel: "
                       "the polygons behind it (inside the view volume); only C0 where no facet is visible; with "
                       "--views N, F-NNN.pfm and F-hidden-NNN.pfm. In the shadow where C0 + front - back > 0");
    render->add_option("--seed", r.algo_options.seed, "Seed of the randomised heuristics")->capture_default_str();

    CheckArgs c;
    CLI::App* check = app.add_subcommand(
        "check", "Render with every algorithm at 1 sample per pixel and compare the ids with the z-buffer's; "
                 "exit 1 on any disagreement that is not an exact depth tie");
    check->add_option("input", c.input, "Mesh or scene file (no INPUT: the built-in demo)");
    add_camera_options(*check, c);
    check->add_option("--algos", c.algos, "Comma-separated algorithms to check (default: all of " + algos + ")");
    check->add_option("--json", c.json, "Also write the report (.json)");
    check->add_option("--threads", c.threads, "Worker threads (0: all cores)")->capture_default_str();
    check->add_option("--max-print", c.max_print, "Disagreements printed per algorithm")->capture_default_str();
    check->add_flag("--print-ties", c.print_ties, "Also print the exact depth ties");
    check->add_flag("--no-exact", c.no_exact, "Skip the comparison of exact coverage between the exact producers");
    check->add_option("--light", c.lights, "Point light X,Y,Z[,I] (repeatable; replaces the scene's lights)");
    check->add_option("--shadows", c.shadows,
                      "Also compare shadow masks (per sample, and shadowed area per pixel between the exact "
                      "producers): none | volume | map | object (default: volume when built)");
    check->add_flag("-q,--quiet", c.quiet, "No camera line");
    check->add_option("--bsp-heuristic", c.algo_options.bsp_heuristic, "BSP partition choice");
    check->add_option("--seed", c.algo_options.seed, "Seed of the randomised heuristics")->capture_default_str();

    BenchArgs bn;
    CLI::App* bench = app.add_subcommand("bench", "Benchmark every algorithm x aa mode x scene x size (JSON, CSV, SVG plots)");
    bench->add_option("--data", bn.data, "Directory of meshes (default: libcgal-demo's, unpacked once into $XDG_CACHE_HOME/avis/cgal-data)");
    bench->add_option("--out", bn.out, "Output directory")->capture_default_str();
    bench->add_flag("--quick", bn.quick, "A small matrix that runs in about a minute");
    bench->add_option("--algos", bn.algos, "Comma-separated algorithms, and draw for avis draw's hidden lines (default: all and draw; zbuffer always runs)");
    bench->add_option("--shadows", bn.shadows, "Comma-separated shadow methods none|volume|map|object (default: none,volume,object)");
    bench->add_option("--aa", bn.aa, "Comma-separated aa modes, exact included (default: none,ssaa:2,ssaa:4,bartlett:3,bartlett:5)");
    bench->add_option("--sizes", bn.sizes, "Comma-separated image sizes WxH (default: 320x240,640x480,1280x960)");
    bench->add_option("--scenes", bn.scenes,
                      "Comma-separated scenes instead of the defaults: KIND:N generated (e.g. bumpy:1000000) or mesh files");
    bench->add_option("--max-facets", bn.max_facets, "Skip meshes with more facets")->capture_default_str();
    bench->add_option("--threads", bn.threads, "Worker threads (0: all cores)")->capture_default_str();
    bench->add_option("--seed", bn.seed, "Seed of the generated scenes")->capture_default_str();
    bench->add_flag("-q,--quiet", bn.quiet, "No progress lines");
    bench->add_flag("--peers", bn.peers, "Run Embree and llvmpipe beside avis (a build with -DAVIS_BENCH_PEERS=ON)");

    DrawArgs dr;
    CLI::App* draw = app.add_subcommand(
        "draw", "Exact hidden-line drawing of a mesh or scene: the visible silhouettes, creases, boundaries and "
                "intersection lines as SVG or PDF strokes");
    draw->add_option("input", dr.input, "Mesh (.obj .off .ply .stl .om) or scene file (.json)")->required();
    draw->add_option("-o,--output", dr.output, "Output drawing: .svg, or .pdf (when built with cairo)")->capture_default_str();
    add_camera_options(*draw, dr);
    draw->add_option("--crease-angle", dr.crease_angle, "Draw the edges whose two facets meet at more than this angle (degrees)")
        ->capture_default_str();
    draw->add_flag("--hidden", dr.hidden, "Also draw the hidden parts, dashed, in a layer of their own");
    draw->add_flag("--no-intersections", dr.no_intersections, "Do not draw the intersection lines of piercing facets");
    draw->add_option("--stroke-width", dr.stroke_width, "Stroke width of the visible lines (px; hidden ones: half)")->capture_default_str();
    draw->add_option("--precision", dr.precision, "Decimals of the SVG coordinates (-1: the shortest that round-trips)")
        ->capture_default_str();
    draw->add_option("--stats", dr.stats, "Write the counts (lines, strokes, length) and phase times (.json)");
    draw->add_option("--threads", dr.threads, "Worker threads (0: all cores); the output does not depend on it")->capture_default_str();
    draw->add_flag("-q,--quiet", dr.quiet, "No camera line, no summary");

    std::string info_input;
    CLI::App* info = app.add_subcommand("info", "Print what a mesh or scene file holds");
    info->add_option("input", info_input, "Mesh or scene file")->required();

    std::string bsp_input, bsp_heuristic, bsp_stats, bsp_save;
    unsigned bsp_seed = 1;
    int bsp_threads = 0;
    CLI::App* bsp = app.add_subcommand("bsp", "Build the BSP tree of a mesh or scene file and print its statistics");
    bsp->add_option("input", bsp_input, "Mesh or scene file")->required();
    bsp->add_option("--bsp-heuristic", bsp_heuristic, "first | random | minsplit:K | balanced[:K]");
    bsp->add_option("--seed", bsp_seed, "Seed of the randomised heuristics")->capture_default_str();
    bsp->add_option("--stats", bsp_stats, "Also write the statistics (.json)");
    bsp->add_option("--save", bsp_save, "Also save the tree (.bsp, for avis render --bsp)");
    bsp->add_option("--threads", bsp_threads, "Worker threads (0: all cores); the tree does not depend on it")->capture_default_str();

    // Under an MPI launcher the flags are parsed before MPI starts: only rank 0 prints their
    // errors and the help (Open MPI's and PMIx's rank variables tell the others).
    bool other_rank = false;
    for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK"})
        if (const char* rk = std::getenv(v); rk && std::atoi(rk) != 0) other_rank = true;
    std::ostringstream muted;
    std::ostream& out = other_rank ? muted : std::cout;
    std::ostream& err = other_rank ? muted : std::cerr;
    if (other_rank) print_errors(false);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e, out, err);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e, out, err);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e, out, err);
    } catch (const CLI::ParseError& e) {
        return fail(e.what(), 2);
    }
    print_errors(true);
    // Under an MPI launcher: `render` runs over the ranks (scaleout/), every other command on rank 0
    // only. A build without MPI refuses a launch of several processes (each would render alone).
    std::unique_ptr<avis::scaleout::Group> group;
    if (avis::scaleout::launched_by_mpi()) {
        const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
        if (!avis::scaleout::mpi_built()) {
            if (!n || std::atoi(n) > 1) {
                const char* rk = std::getenv("OMPI_COMM_WORLD_RANK");
                if (rk && std::atoi(rk) != 0) print_errors(false);
                return fail("started by an MPI launcher, but " + avis::scaleout::start_mpi(argc, argv).error().message, 2);
            }
        } else {
            auto g = avis::scaleout::start_mpi(argc, argv);
            if (!g) return fail(g.error().what(), 2);
            group = std::move(*g);
            if (group->rank() != 0) {
                print_errors(false);
                if (!render->parsed()) return 0;
                r.quiet = true;
            }
        }
    }
    if (!group) group = avis::scaleout::single_process();
    if (render->parsed()) {
        // The demo scene shows what avis is for: exact coverage and exact shadows, unless the flags
        // choose the antialiasing, the shadows or the algorithm.
        if (r.input.empty() && !render->count("--aa") && !render->count("--algo")) {
            r.aa = "exact";
            if (!render->count("--shadows")) r.shadows = "volume";
            r.demo = true;
        }
        if (r.threads < 0) return fail("--threads must be >= 0", 2);
        // Ranks sharing a machine share its cores: --threads 0 gives each its part.
        if (r.threads == 0 && group->local_size() > 1)
            r.threads = std::max(1, int(std::thread::hardware_concurrency()) / group->local_size());
        std::unique_ptr<tbb::global_control> gc;
        if (r.threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, r.threads);
        return cmd_render(r, *group);
    }
    // The command run with at most `threads` worker threads (0: all cores).
    auto with_threads = [](int threads, auto&& command) {
        if (threads < 0) return fail("--threads must be >= 0", 2);
        std::unique_ptr<tbb::global_control> gc;
        if (threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
        return command();
    };
    if (check->parsed()) return with_threads(c.threads, [&] { return cmd_check(c); });
    if (bench->parsed()) return with_threads(bn.threads, [&] { return cmd_bench(bn); });
    if (info->parsed()) return cmd_info(info_input);
    if (bsp->parsed())
        return with_threads(bsp_threads, [&] { return cmd_bsp(bsp_input, bsp_heuristic, bsp_seed, bsp_stats, bsp_save); });
    if (draw->parsed()) return with_threads(dr.threads, [&] { return cmd_draw(dr); });
    std::cout << app.help();
    return 0;
}
