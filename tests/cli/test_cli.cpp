// The `avis` command: bad input and bad flags give a one-line error naming the file and the
// problem, a non-zero exit, and no output file; good runs write exactly what was asked.
#include "cli_testing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace avis::test;

namespace {

const char* kTetra = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

}  // namespace

TEST_CASE("bad input files: one line naming the file, non-zero exit, no output", "[cli][bad-input]") {
    const fs::path out = tmpdir() / "out.png";
    const std::string o = " -o " + out.string();
    check_fails("render " + (tmpdir() / "missing.off").string() + o, "missing.off", out);
    check_fails("render " + write("mesh.xyz", "1 2 3\n").string() + o, "mesh.xyz", out);
    check_fails("render " + write("trunc.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n").string() + o, "trunc.off", out);
    check_fails("render " + write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n").string() + o, "nan.off", out);
    check_fails("render " + write("inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n").string() + o, "inf.obj", out);
    check_fails("render " + write("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").string() + o, "index.off", out);
    check_fails("render " + write("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9\n").string() + o, "neg.obj", out);
    check_fails("render " + write("huge.off", "OFF\n999999999999 999999999999 0\n0 0 0\n").string() + o, "huge.off", out);
    check_fails("render " + write("garbage.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nend_header\n").string() + o,
                "garbage.ply", out);
    check_fails("render " + write("bad.json", "{ \"objects\": [ }").string() + o, "bad.json", out);
    check_fails("info " + (tmpdir() / "missing.stl").string(), "missing.stl", out);
}

TEST_CASE("bad flags: one line naming the flag, non-zero exit, no output", "[cli][bad-input]") {
    const fs::path mesh = write("tetra.off", kTetra);
    const fs::path out = tmpdir() / "flags.png";
    const std::string base = "render " + mesh.string() + " -o " + out.string();
    check_fails(base + " --size 0x10", "--size", out);
    check_fails(base + " --size 10", "--size", out);
    check_fails(base + " --eye 1,2", "--eye", out);
    check_fails(base + " --eye 1,nan,2", "--eye", out);
    check_fails(base + " --fov 190", "--fov", out);
    check_fails(base + " --aa ssaa:0", "--aa", out);
    check_fails(base + " --algo nosuch", "--algo", out);
    check_fails(base + " --shading smooth", "--shading", out);
    check_fails(base + " --light 1,2", "--light", out);
    check_fails(base + " --eye 0,0,5 --target 0,0,5", "camera", out);
    check_fails(base + " --no-such-flag", "--no-such-flag", out);
    check_fails("render " + mesh.string() + " -o " + (tmpdir() / "x.jpg").string(), "x.jpg", tmpdir() / "x.jpg");
    check_fails(base + " --ids " + (tmpdir() / "ids.png").string(), "--ids", out);
    check_fails(base + " --stats " + (tmpdir() / "nodir" / "s.json").string(), "--stats", out);
}

TEST_CASE("a good run writes the image, the layers and the stats", "[cli]") {
    const fs::path mesh = write("tetra2.off", kTetra);
    const fs::path png = tmpdir() / "t.png", ids = tmpdir() / "t_ids.pfm", alpha = tmpdir() / "t_alpha.pfm",
                   stats = tmpdir() / "t.json";
    const Run r = run_avis("render " + mesh.string() + " -o " + png.string() + " --ids " + ids.string() + " --alpha " +
                       alpha.string() + " --stats " + stats.string() + " --size 40x30 --aa ssaa:2");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("camera: --eye ") == 0);  // the fitted camera, printed so it can be reproduced
    CHECK(fs::file_size(png) > 0);
    CHECK(fs::file_size(ids) == std::string("Pf\n40 30\n-1.0\n").size() + 40 * 30 * 4);
    CHECK(fs::file_size(alpha) == fs::file_size(ids));
    const std::string js = slurp(stats);
    for (const char* key : {"\"load\"", "\"visibility\"", "\"shading\"", "\"output\"", "\"facets\""}) CHECK(js.find(key) != std::string::npos);
    // No temporary files are left behind.
    for (const auto& e : fs::directory_iterator(tmpdir())) CHECK(e.path().string().find(".tmp") == std::string::npos);
    CHECK(run_avis("--version").out.find("avis ") == 0);
    CHECK(run_avis("--help").code == 0);
}

TEST_CASE("exact coverage (--aa exact) with both exact producers, SVG output, and its flag errors", "[cli][exact]") {
    const fs::path mesh = write("tetra3.off", kTetra);
    const fs::path a1 = tmpdir() / "e_bsp.pfm", a2 = tmpdir() / "e_scan.pfm", svg = tmpdir() / "e.svg";
    const std::string base = "render " + mesh.string() + " --size 48x32 --aa exact -q";
    REQUIRE(run_avis(base + " --algo bsp -o " + (tmpdir() / "e1.png").string() + " --alpha " + a1.string()).code == 0);
    REQUIRE(run_avis(base + " --algo scanline -o " + (tmpdir() / "e2.png").string() + " --alpha " + a2.string()).code == 0);
    // The two independent producers give the same exact coverage.
    const std::string p1 = slurp(a1), p2 = slurp(a2);
    REQUIRE(p1.size() == p2.size());
    const size_t header = std::string("Pf\n48 32\n-1.0\n").size();
    double maxdiff = 0, sum = 0;
    for (size_t k = header; k + 4 <= p1.size(); k += 4) {
        float x, y;
        std::memcpy(&x, p1.data() + k, 4);
        std::memcpy(&y, p2.data() + k, 4);
        maxdiff = std::max(maxdiff, double(std::abs(x - y)));
        sum += x;
    }
    CHECK(maxdiff < 1e-6);  // float output of values that agree to 1e-9
    CHECK(sum > 10);
    // Exact coverage by tiles gives the same coverage, and is the default exact producer.
    const fs::path a3 = tmpdir() / "e_tiles.pfm";
    REQUIRE(run_avis(base + " --algo tiles -o " + (tmpdir() / "e9.png").string() + " --alpha " + a3.string()).code == 0);
    const std::string p3 = slurp(a3);
    REQUIRE(p3.size() == p1.size());
    for (size_t k = header; k + 4 <= p1.size(); k += 4) {
        float x, y;
        std::memcpy(&x, p1.data() + k, 4);
        std::memcpy(&y, p3.data() + k, 4);
        REQUIRE(std::abs(x - y) < 1e-6);
    }
    const fs::path a0 = tmpdir() / "e_default.pfm";
    REQUIRE(run_avis(base + " -o " + (tmpdir() / "e0.png").string() + " --alpha " + a0.string()).code == 0);
    CHECK(slurp(a0) == p3);
    // Tiles are an exact producer only.
    check_fails("render " + mesh.string() + " --algo tiles -o " + (tmpdir() / "e10.png").string(), "--algo tiles",
                tmpdir() / "e10.png");
    REQUIRE(run_avis(base + " --algo bsp -o " + svg.string()).code == 0);
    CHECK(slurp(svg).find("<path") != std::string::npos);
    check_fails("render " + mesh.string() + " --aa exact --algo zbuffer -o " + (tmpdir() / "e3.png").string(), "--aa exact",
                tmpdir() / "e3.png");
    check_fails("render " + mesh.string() + " -o " + (tmpdir() / "e4.svg").string(), "e4.svg", tmpdir() / "e4.svg");
    check_fails("render " + mesh.string() + " --algo bsp --bsp-heuristic nope -o " + (tmpdir() / "e5.png").string(),
                "--bsp-heuristic", tmpdir() / "e5.png");
    // Back-face culling belongs to the exact BSP and tiles producers: elsewhere the flag would be ignored.
    check_fails("render " + mesh.string() + " --cull-back-faces -o " + (tmpdir() / "e6.png").string(),
                "--cull-back-faces", tmpdir() / "e6.png");
    check_fails("render " + mesh.string() + " --aa exact --algo scanline --cull-back-faces -o " +
                    (tmpdir() / "e7.png").string(),
                "--cull-back-faces", tmpdir() / "e7.png");
    REQUIRE(run_avis(base + " --cull-back-faces -o " + (tmpdir() / "e8.png").string()).code == 0);
    REQUIRE(run_avis(base + " --algo bsp --cull-back-faces -o " + (tmpdir() / "e11.png").string()).code == 0);
}

TEST_CASE("exact visible area of every facet id (--areas), the same from every exact producer", "[cli][exact]") {
    const fs::path mesh = write("tetra_areas.off", kTetra);
    const std::string base = "render " + mesh.string() + " --size 48x32 --eye -1.5,-1.2,-2 --target 0.25,0.25,0.25 --aa exact -q -o " +
                             (tmpdir() / "areas.png").string();
    const fs::path tiles = tmpdir() / "areas_tiles.csv", bsp = tmpdir() / "areas_bsp.csv", alpha = tmpdir() / "areas_alpha.pfm";
    REQUIRE(run_avis(base + " --areas " + tiles.string() + " --alpha " + alpha.string()).code == 0);
    REQUIRE(run_avis(base + " --algo bsp --areas " + bsp.string()).code == 0);
    const auto read_csv = [](const fs::path& p) {
        std::istringstream in(slurp(p));
        std::string line;
        std::getline(in, line);
        CHECK(line == "id,visible_area_px2");
        std::vector<double> a;
        while (std::getline(in, line)) {
            const size_t comma = line.find(',');
            REQUIRE(comma != std::string::npos);
            CHECK(std::stoi(line.substr(0, comma)) == int(a.size()));
            a.push_back(std::stod(line.substr(comma + 1)));
        }
        return a;
    };
    const std::vector<double> t = read_csv(tiles), b = read_csv(bsp);
    REQUIRE(t.size() == 4);
    REQUIRE(b.size() == 4);
    double total = 0;
    int seen = 0;
    for (size_t i = 0; i < t.size(); ++i) {
        CHECK(std::abs(t[i] - b[i]) <= 1e-9);
        total += t[i];
        seen += t[i] > 0;
    }
    CHECK(seen == 3);  // from below, three faces of the tetrahedron are seen, the slanted one is hidden
    CHECK(t[3] == 0);
    // The areas add up to the covered area of the image (the alpha PFM, floats).
    const std::string p = slurp(alpha);
    const size_t header = std::string("Pf\n48 32\n-1.0\n").size();
    double covered = 0;
    for (size_t k = header; k + 4 <= p.size(); k += 4) {
        float x;
        std::memcpy(&x, p.data() + k, 4);
        covered += x;
    }
    CHECK(std::abs(covered - total) < 1e-3);
    check_fails("render " + mesh.string() + " --areas " + (tmpdir() / "a1.csv").string(), "--areas", tmpdir() / "a1.csv");
    check_fails("render " + mesh.string() + " --aa exact --areas " + (tmpdir() / "a2.txt").string(), "--areas",
                tmpdir() / "a2.txt");
}

TEST_CASE("avis render with no arguments: the demo with exact coverage and exact shadows, and one line saying so", "[cli][demo]") {
    const fs::path d = tmpdir() / "demo_cwd";
    fs::create_directories(d);
    const fs::path out = d / "stdout.txt";
    const std::string cmd = "cd " + d.string() + " && " + std::string(AVIS_BINARY) + " render >" + out.string() + " 2>&1 </dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(fs::exists(d / "out.png"));
    const std::string text = slurp(out);
    CHECK(std::count(text.begin(), text.end(), '\n') == 1);
    CHECK(text.find("demo scene") != std::string::npos);
    CHECK(text.find("exact coverage and exact shadows") != std::string::npos);
    CHECK(text.find("avis render MESH") != std::string::npos);
    // The same defaults: fractional coverage (exact, not one sample per pixel) and a shadow mask.
    const fs::path alpha = tmpdir() / "demo_alpha.pfm", mask = tmpdir() / "demo_mask.pfm";
    const Run r = run_avis("render -q --size 80x60 -o " + (tmpdir() / "demo.png").string() + " --alpha " + alpha.string() +
                           " --shadow-mask " + mask.string());
    REQUIRE(r.code == 0);
    CHECK(r.out.empty());
    auto count = [](const fs::path& p, bool fractional) {
        const std::string s = slurp(p);
        const size_t header = std::string("Pf\n80 60\n-1.0\n").size();
        size_t n = 0;
        for (size_t k = header; k + 4 <= s.size(); k += 4) {
            float x;
            std::memcpy(&x, s.data() + k, 4);
            n += fractional ? (x > 0 && x < 1) : x > 0;
        }
        return n;
    };
    CHECK(count(alpha, true) > 20);
    CHECK(count(mask, false) > 20);
    // Flags that choose otherwise are kept: one sample per pixel, no shadows.
    const fs::path a1 = tmpdir() / "demo_alpha1.pfm";
    REQUIRE(run_avis("render -q --aa none --size 80x60 -o " + (tmpdir() / "d1.png").string() + " --alpha " + a1.string()).code == 0);
    CHECK(count(a1, true) == 0);
    check_fails("render -q --aa none --shadow-mask " + (tmpdir() / "d2.pfm").string() + " -o " + (tmpdir() / "d2.png").string(),
                "--shadow-mask", tmpdir() / "d2.png");
}
