// Scale-out (docs/SCALEOUT.md): `avis bsp --save` and `avis render --bsp` render byte for byte like
// a built tree; bad tree files and bad --tiles / --share values give one line and no output;
// --tiles gives the pixels of the whole image; under mpirun (a build with MPI) the files of 2 ranks
// are byte-identical to the single-process run, with --views, --tiles and both ways of sharing the
// tree.
#include "cli_testing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;
using namespace avis::test;

namespace {

// Two boxes, one piercing the other, on a floor: small, with overlaps, splits and shadows.
const char* kScene =
    "OFF\n20 15 0\n"
    "-2 -2 0\n2 -2 0\n2 2 0\n-2 2 0\n"
    "-1 -1 0.2\n0.6 -1 0.2\n0.6 0.6 0.2\n-1 0.6 0.2\n-1 -1 1.4\n0.6 -1 1.4\n0.6 0.6 1.4\n-1 0.6 1.4\n"
    "0 -0.2 0.5\n1.3 -0.2 0.5\n1.3 1.2 0.5\n0 1.2 0.5\n0 -0.2 1.0\n1.3 -0.2 1.0\n1.3 1.2 1.0\n0 1.2 1.0\n"
    "4 0 1 2 3\n"
    "4 4 7 6 5\n4 8 9 10 11\n4 4 5 9 8\n4 5 6 10 9\n4 6 7 11 10\n4 7 4 8 11\n"
    "4 12 15 14 13\n4 16 17 18 19\n4 12 13 17 16\n4 13 14 18 17\n4 14 15 19 18\n4 15 12 16 19\n"
    "3 0 4 5\n3 1 5 6\n";

const std::string kView = " --eye 3,-4,3 --target 0,0,0.5 --up 0,0,1 --size 64x48 -q";

void check_same_file(const fs::path& a, const fs::path& b) {
    INFO(a << " against " << b);
    REQUIRE(fs::exists(a));
    REQUIRE(fs::exists(b));
    CHECK(slurp(a) == slurp(b));
}

// The files of one run's outputs for `views` views (0: a single view).
std::vector<std::string> names(const std::string& dir, int views) {
    std::vector<std::string> n;
    for (const char* base : {"c.png", "a.pfm", "i.pfm", "s.pfm"}) {
        if (views == 0) {
            n.push_back(dir + "/" + base);
            continue;
        }
        const std::string b = base;
        for (int v = 0; v < views; ++v) {
            char num[16];
            std::snprintf(num, sizeof num, "-%03d", v);
            n.push_back(dir + "/" + b.substr(0, b.size() - 4) + num + b.substr(b.size() - 4));
        }
    }
    return n;
}

std::string outputs(const fs::path& dir) {
    fs::create_directories(dir);
    const std::string d = dir.string();
    return " -o " + d + "/c.png --alpha " + d + "/a.pfm --ids " + d + "/i.pfm --shadow-mask " + d + "/s.pfm";
}

}  // namespace

TEST_CASE("avis bsp --save, then avis render --bsp: the same files byte for byte", "[cli][scaleout][bsp]") {
    const fs::path mesh = write("scaleout.off", kScene);
    const fs::path tree = tmpdir() / "scaleout.bsp";
    const Run saved = run_avis("bsp " + mesh.string() + " --save " + tree.string());
    INFO(saved.err);
    REQUIRE(saved.code == 0);
    REQUIRE(fs::exists(tree));
    for (const std::string& aa : {std::string(" --aa none --shadows volume --light 2,-1,4"), std::string(" --aa exact --shadows object --light 2,-1,4")}) {
        const std::string base = "render " + mesh.string() + " --algo bsp" + aa + kView;
        const Run built = run_avis(base + outputs(tmpdir() / "built"));
        const Run loaded = run_avis(base + " --bsp " + tree.string() + outputs(tmpdir() / "loaded"));
        INFO(built.err << loaded.err);
        REQUIRE(built.code == 0);
        REQUIRE(loaded.code == 0);
        for (const char* f : {"c.png", "a.pfm", "i.pfm", "s.pfm"}) check_same_file(tmpdir() / "built" / f, tmpdir() / "loaded" / f);
    }
}

TEST_CASE("bad --bsp files, --tiles and --share values: one line, non-zero exit, no output", "[cli][scaleout][bad-input]") {
    const fs::path mesh = write("scaleout.off", kScene);
    const fs::path other = write("other.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const fs::path tree = tmpdir() / "good.bsp";
    REQUIRE(run_avis("bsp " + mesh.string() + " --save " + tree.string()).code == 0);
    const std::string good = slurp(tree);
    const fs::path out = tmpdir() / "bad.png";
    const std::string base = "render " + mesh.string() + " --algo bsp" + kView + " -o " + out.string();
    check_fails(base + " --bsp " + write("trunc.bsp", good.substr(0, good.size() / 2)).string(), "trunc.bsp: truncated", out);
    std::string flipped = good;
    flipped[flipped.size() - 20] ^= 1;
    check_fails(base + " --bsp " + write("flip.bsp", flipped).string(), "flip.bsp: corrupt", out);
    check_fails(base + " --bsp " + write("text.bsp", "hello\n").string(), "text.bsp: not an avis BSP file", out);
    check_fails(base + " --bsp " + (tmpdir() / "missing.bsp").string(), "missing.bsp", out);
    const fs::path other_tree = tmpdir() / "other.bsp";
    REQUIRE(run_avis("bsp " + other.string() + " --save " + other_tree.string()).code == 0);
    check_fails(base + " --bsp " + other_tree.string(), "other.bsp: the tree was built from another scene", out);
    check_fails("render " + mesh.string() + kView + " -o " + out.string() + " --bsp " + tree.string(), "--bsp", out);
    check_fails(base + " --bsp " + tree.string() + " --bsp-heuristic first", "built with --bsp-heuristic balanced", out);
    check_fails("bsp " + mesh.string() + " --save " + (tmpdir() / "tree.txt").string(), "--save", tmpdir() / "tree.txt");

    const std::string exact = "render " + mesh.string() + " --aa exact" + kView + " -o " + out.string();
    check_fails(exact + " --tiles -2", "--tiles", out);
    check_fails(exact + " --tiles 5000", "--tiles", out);
    check_fails(exact + " --tiles 4", "--tiles 4: the image has 48 rows, at most 3 bands", out);
    check_fails(exact + " --tiles x", "--tiles", out);
    check_fails("render " + mesh.string() + kView + " -o " + out.string() + " --tiles 2", "--tiles 2", out);
    check_fails(exact + " --tiles 2 --areas " + (tmpdir() / "a.csv").string(), "--areas", out);
    check_fails(exact + " --tiles 2 --depth " + (tmpdir() / "d.pfm").string(), "--depth", out);
    check_fails("render " + mesh.string() + " --aa exact" + kView + " -o " + (tmpdir() / "bad.svg").string() + " --tiles 2",
                "SVG", tmpdir() / "bad.svg");
    check_fails(exact + " --share everything", "--share", out);
}

TEST_CASE("bands of rows (--tiles N) give the pixels of the whole image", "[cli][scaleout][tiles]") {
    const fs::path mesh = write("scaleout.off", kScene);
    const std::string scene = "render " + mesh.string() + " --aa exact --shadows volume --light 2,-1,4";
    // 48 rows in 2 and 3 bands; 50 rows (4 tile rows) in 3 bands of 16, 16 and 18 rows and in 4,
    // none empty.
    const std::string view50 = " --eye 3,-4,3 --target 0,0,0.5 --up 0,0,1 --size 64x50 -q";
    for (const auto& [view, name, bands] : {std::tuple{kView, "48", std::vector<int>{2, 3}},
                                            std::tuple{view50, "50", std::vector<int>{3, 4}}}) {
        const std::string base = scene + view;
        const fs::path whole = tmpdir() / (std::string("whole") + name);
        REQUIRE(run_avis(base + outputs(whole)).code == 0);
        for (int n : bands) {
            const fs::path d = tmpdir() / ("bands" + std::string(name) + "_" + std::to_string(n));
            const Run r = run_avis(base + " --tiles " + std::to_string(n) + outputs(d));
            INFO(r.err);
            REQUIRE(r.code == 0);
            for (const char* f : {"c.png", "a.pfm", "i.pfm", "s.pfm"}) check_same_file(whole / f, d / f);
        }
    }
}

#ifdef AVIS_MPIEXEC
namespace {

// Runs `avis ARGS` on 2 ranks. Open MPI's own allocations at exit are not avis's leaks: a sanitizer
// build checks everything else.
Run run_mpi(const std::string& args, const std::string& program = AVIS_BINARY) {
    const fs::path o = tmpdir() / "mpi_stdout", e = tmpdir() / "mpi_stderr";
    const std::string cmd = "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1 " + std::string(AVIS_MPIEXEC) +
                            " --oversubscribe --allow-run-as-root -np 2 " + program + " " + args + " >" + o.string() +
                            " 2>" + e.string() + " </dev/null";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128, slurp(o), slurp(e)};
}

struct MpiCase {
    std::string flags;
    int views;  // 0: one image
};

// Each case rendered by one process and by 2 ranks: the same files, byte for byte; the stats
// list both ranks; no temporary file is left behind.
void check_same_over_mpi(const std::string& name, const std::vector<MpiCase>& cases) {
    const fs::path mesh = write("scaleout.off", kScene);
    int k = 0;
    for (const MpiCase& c : cases) {
        const std::string base = "render " + mesh.string() + kView + c.flags;
        const fs::path one = tmpdir() / (name + "one" + std::to_string(k)), two = tmpdir() / (name + "two" + std::to_string(k));
        ++k;
        const Run r1 = run_avis(base + outputs(one));
        const Run r2 = run_mpi(base + outputs(two) + " --stats " + (two / "stats.json").string());
        INFO(base << "\n" << r1.err << r2.err);
        REQUIRE(r1.code == 0);
        REQUIRE(r2.code == 0);
        const std::vector<std::string> a = names(one.string(), c.views), b = names(two.string(), c.views);
        for (size_t i = 0; i < a.size(); ++i) check_same_file(a[i], b[i]);
        const std::string stats = slurp(two / "stats.json");
        CHECK(stats.find("\"ranks\": 2") != std::string::npos);
        CHECK(stats.find("\"rank\": 1") != std::string::npos);
        for (const auto& e : fs::directory_iterator(two)) CHECK(e.path().string().find(".tmp") == std::string::npos);
    }
}

}  // namespace

TEST_CASE("mpirun -np 2 --views: the files are byte-identical to the single-process run", "[cli][scaleout][mpi]") {
    check_same_over_mpi("views", {{" --shadows volume --light 2,-1,4 --views 3", 3},
                                  {" --algo bsp --aa exact --shadows object --light 2,-1,4 --views 3", 3}});  // trees rebuilt per rank
}

TEST_CASE("mpirun -np 2 --share broadcast: rank 0's tree gives the same files", "[cli][scaleout][mpi]") {
    check_same_over_mpi("share", {{" --algo bsp --aa ssaa:2 --shadows volume --light 2,-1,4 --share broadcast --views 3", 3}});
}

TEST_CASE("mpirun -np 2 --tiles: bands over the ranks give the same files", "[cli][scaleout][mpi]") {
    check_same_over_mpi("tiles", {{" --aa exact --shadows volume --light 2,-1,4 --views 2 --tiles 3", 2},
                                  {" --aa exact --shadows volume --light 2,-1,4 --tiles 3", 0}});
}

TEST_CASE("mpirun -np 2: an error is one line from rank 0, non-zero exit, no output", "[cli][scaleout][mpi][bad-input]") {
    const fs::path mesh = write("scaleout.off", kScene);
    const fs::path out = tmpdir() / "mpi_bad.png";
    fs::remove(out);
    for (const std::string& args :
         {"render " + (tmpdir() / "missing.off").string() + " -o " + out.string(),
          "render " + mesh.string() + kView + " --algo bsp --bsp " + write("junk.bsp", "junk").string() + " -o " + out.string()}) {
        const Run r = run_mpi(args);
        INFO(args << "\n" << r.err);
        CHECK(r.code != 0);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') >= 1);
        CHECK(r.err.find("avis: error: ") != std::string::npos);
        CHECK(r.err.find("avis: error: ", r.err.find("avis: error: ") + 1) == std::string::npos);  // once, from rank 0
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("mpirun -np 2: an input only rank 1 cannot read stops every rank, named by rank 0", "[cli][scaleout][mpi][bad-input]") {
    const fs::path mesh = write("scaleout.off", kScene);
    const fs::path out = tmpdir() / "mpi_local.png";
    fs::remove(out);
    // Rank 1 is given a missing file, rank 0 a good one: rank 0 must not wait for rank 1 for ever.
    const fs::path script = write("ranks.sh", "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then f=" + (tmpdir() / "gone.off").string() +
                                                 "; else f=" + mesh.string() + "; fi\nexec " + AVIS_BINARY + " render $f -q -o " +
                                                 out.string() + "\n");
    const Run r = run_mpi(script.string(), "/bin/sh");
    INFO(r.err);
    CHECK(r.code != 0);
    CHECK(r.err.find("avis: error: rank 1: ") != std::string::npos);
    CHECK(r.err.find("gone.off") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}
#else
TEST_CASE("a build without MPI refuses a launch of several processes", "[cli][scaleout][bad-input]") {
    const fs::path out = tmpdir() / "nompi.png";
    const Run r = run_avis("render -o " + out.string() + " -q");  // the plain run works
    REQUIRE(r.code == 0);
    fs::remove(out);
    const fs::path o = tmpdir() / "nompi_err";
    const std::string cmd = "OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 " + std::string(AVIS_BINARY) + " render -q -o " +
                            out.string() + " 2>" + o.string();
    const int st = std::system(cmd.c_str());
    CHECK(WEXITSTATUS(st) == 2);
    CHECK(slurp(o).find("built without MPI") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}
#endif
