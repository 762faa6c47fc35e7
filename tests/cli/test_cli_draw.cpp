// `avis draw` (hidden-line SVG and PDF) and the SVG of the exact map rasterized by librsvg
// (rsvg-convert, Debian librsvg2-bin, installed by scripts/bootstrap.sh --tests).
#include "cli_testing.hpp"

#include "core/exact/hidden_lines.hpp"
#include "core/io/image.hpp"
#include "core/texture.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

using namespace avis;
using namespace avis::test;

namespace {

const char* kCube =
    "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";
const std::string kView = " --eye 2.1,1.7,3.3 --target 0.5,0.5,0.5 --size 120x90";

}  // namespace

TEST_CASE("avis draw: an SVG with the visible and hidden layers and its statistics", "[cli][draw]") {
    const fs::path cube = write("cube.off", kCube), out = tmpdir() / "cube.svg", stats = tmpdir() / "cube.json";
    const Run r = run_avis("draw " + cube.string() + " -o " + out.string() + kView + " --hidden --stats " + stats.string());
    INFO(r.err);
    REQUIRE(r.code == 0);
    // "<out>: N visible strokes": the 9 visible edges are chained into fewer strokes.
    const size_t at = r.out.find(" visible strokes");
    REQUIRE(at != std::string::npos);
    const size_t num = r.out.find_last_of(' ', at - 1);
    const int strokes = std::stoi(r.out.substr(num + 1, at - num - 1));
    CHECK(strokes >= 1);
    CHECK(strokes < 9);
    const std::string svg = slurp(out);
    CHECK(svg.find("inkscape:label=\"visible\"") != std::string::npos);
    CHECK(svg.find("inkscape:label=\"hidden\"") != std::string::npos);
    const auto j = nlohmann::json::parse(slurp(stats));
    CHECK(j["draw"]["lines"]["silhouette"] == 6);
    CHECK(j["draw"]["lines"]["crease"] == 6);
    CHECK(j["draw"]["pieces"] == 12);
    CHECK(j["draw"]["visible_length_px"].get<double>() > 0);
    CHECK(j["draw"]["hidden_length_px"].get<double>() > 0);
}

TEST_CASE("avis draw: PDF through cairo, or a clear error in a build without it", "[cli][draw]") {
    const fs::path cube = write("cube2.off", kCube), out = tmpdir() / "cube.pdf";
    if (lines_pdf_available()) {
        const Run r = run_avis("draw " + cube.string() + " -o " + out.string() + kView + " -q");
        INFO(r.err);
        REQUIRE(r.code == 0);
        CHECK(slurp(out).rfind("%PDF", 0) == 0);
    } else {
        check_fails("draw " + cube.string() + " -o " + out.string() + kView, "cairo", out);
    }
}

TEST_CASE("avis draw: bad flags and inputs fail with one line and no output", "[cli][draw]") {
    const fs::path cube = write("cube3.off", kCube), out = tmpdir() / "bad.svg";
    check_fails("draw " + cube.string() + " -o " + (tmpdir() / "bad.png").string(), "bad.png", tmpdir() / "bad.png");
    check_fails("draw " + (tmpdir() / "missing.off").string() + " -o " + out.string(), "missing.off", out);
    check_fails("draw " + cube.string() + " -o " + out.string() + " --crease-angle -3", "--crease-angle", out);
    check_fails("draw " + cube.string() + " -o " + out.string() + " --stroke-width 0", "--stroke-width", out);
    check_fails("draw " + cube.string() + " -o " + out.string() + " --precision 40", "--precision", out);
    // The output flags are checked before any work, and a failed run leaves no file behind.
    check_fails("draw " + cube.string() + " -o " + out.string() + " --stats " + (tmpdir() / "no-such-dir" / "s.json").string(),
                "no-such-dir", out);
    check_fails("draw " + cube.string() + " -o " + out.string() + " --stats " + (tmpdir() / "s.txt").string(), "s.txt", out);
    check_fails("draw " + cube.string() + " -o " + (tmpdir() / "no-such-dir" / "d.svg").string(), "no-such-dir", out);
    {
        const fs::path target = tmpdir() / "same.json", link = tmpdir() / "same.svg";
        fs::remove(target), fs::remove(link);
        std::ofstream(target) << "{}\n";
        fs::create_symlink(target, link);
        const Run r = run_avis("draw " + cube.string() + " -o " + link.string() + " --stats " + target.string());
        INFO(r.err);
        CHECK(r.code != 0);
        CHECK(r.err.find("same file") != std::string::npos);
        CHECK(slurp(target) == "{}\n");  // untouched
        fs::remove(link), fs::remove(target);
    }
    {
        const fs::path dir = tmpdir() / "stats-dir.json";  // a directory: the statistics cannot be written
        fs::create_directories(dir);
        check_fails("draw " + cube.string() + " -o " + out.string() + " --stats " + dir.string(), "stats-dir.json", out);
    }
    check_fails("draw " + write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n").string() + " -o " + out.string(),
                "nan.off", out);
}

TEST_CASE("the exact map's SVG rasterized by rsvg-convert: the exact PNG inside the facets, no seams on their edges",
          "[cli][svg]") {
    REQUIRE(std::system("rsvg-convert --version >/dev/null 2>&1") == 0);  // librsvg2-bin (bootstrap.sh --tests)
    const fs::path cube = write("cube4.off", kCube), png = tmpdir() / "exact.png", ids = tmpdir() / "ids.pfm",
                   svg = tmpdir() / "exact.svg", raster = tmpdir() / "rsvg.png";
    const std::string base = "render " + cube.string() + kView + " --aa exact --shading flat -q";
    REQUIRE(run_avis(base + " -o " + png.string() + " --ids " + ids.string()).code == 0);
    REQUIRE(run_avis(base + " -o " + svg.string()).code == 0);
    REQUIRE(std::system(("rsvg-convert " + svg.string() + " -o " + raster.string()).c_str()) == 0);
    auto a = load_texture(png.string(), true), b = load_texture(raster.string(), true);
    auto id = read_pfm(ids.string());
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    REQUIRE(id.ok());
    const int W = (*a)->width(), H = (*a)->height();
    REQUIRE((*b)->width() == W);
    REQUIRE((*b)->height() == H);
    auto val = [&](const Texture& t, int x, int y, int c) { return int(std::lround(t.texel(x, H - 1 - y)[c] * 255)); };
    auto ident = [&](int x, int y) { return *id->at(x, y); };
    size_t inside = 0, edge = 0;
    for (int y = 1; y + 1 < H; ++y)
        for (int x = 1; x + 1 < W; ++x) {
            bool same = true, covered = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    same &= ident(x + dx, y + dy) == ident(x, y);
                    covered &= ident(x + dx, y + dy) >= 0;
                }
            for (int c = 0; c < 3; ++c) {
                INFO("pixel " << x << "," << y << " channel " << c);
                if (same) {
                    CHECK(std::abs(val(**a, x, y, c) - val(**b, x, y, c)) <= 2);
                } else if (covered) {
                    // A pixel on an edge between two faces: no darker than the exact pixels around it
                    // (the background showing through between two paths would make it darker).
                    int lo = 255;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) lo = std::min(lo, val(**a, x + dx, y + dy, c));
                    CHECK(val(**b, x, y, c) >= lo - 3);
                }
            }
            inside += same;
            edge += !same && covered;
        }
    CHECK(inside > 1000);
    CHECK(edge > 50);
}

TEST_CASE("avis bench: the hidden-line rows only when draw is asked for (or no --algos is given)", "[cli][draw]") {
    const std::string base = "bench --scenes sphere:16 --sizes 32x24 --aa none --shadows none -q --out ";
    auto draw_rows = [&](const std::string& algos, const std::string& dir) {
        const fs::path out = tmpdir() / dir;
        fs::remove_all(out);
        const Run r = run_avis(base + out.string() + " --algos " + algos);
        INFO(r.err);
        REQUIRE(r.code == 0);
        const std::string csv = slurp(out / "bench.csv");
        size_t n = 0;
        for (size_t at = csv.find(",draw,lines,"); at != std::string::npos; at = csv.find(",draw,lines,", at + 1)) ++n;
        CHECK(csv.find(",zbuffer,none,") != std::string::npos);
        return n;
    };
    CHECK(draw_rows("zbuffer", "bench-no-draw") == 0);
    CHECK(draw_rows("zbuffer,draw", "bench-draw") == 1);
    CHECK(draw_rows("draw", "bench-draw-only") == 1);
}
