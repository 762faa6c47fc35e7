// `avis check`: every algorithm against the z-buffer, with exact depth ties told from real
// disagreements (core/depth_tie.hpp). The rule is tested directly on projected facets; the command
// through the binary (AVIS_BINARY), as tests/cli/test_cli.cpp does.
#include "cli_testing.hpp"
#include "support.hpp"

#include "core/depth_tie.hpp"
#include "core/shading.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace avis;
using namespace avis::test;

namespace {

ScreenFacet screen(int id, std::vector<Vec3> pts) {
    ScreenFacet f;
    f.facet = id;
    f.id = id;
    ScreenRing r;
    for (const Vec3& p : pts) r.push_back(ScreenVertex{p, 1.0, Attr{}});
    f.rings.push_back(r);
    return f;
}

// A closed octahedron: no two facets overlap in depth, so every algorithm must agree exactly.
const char* kOcta =
    "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
    "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";

// Two duplicated coplanar quads (ids 1, 2 and 3, 4), and a triangle behind them.
const char* kDup =
    "OFF\n9 5 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n0 0 0.5\n0.5 -0.5 -0.5\n-2 -2 -1\n2 -2 -1\n0 2 -1\n"
    "3 0 1 2\n3 0 2 3\n3 0 2 3\n3 0 1 2\n3 6 7 8\n";

}  // namespace

TEST_CASE("depth tie rule: coverage with edges included, exact depth order", "[check][tie]") {
    const ScreenFacet a = screen(0, {{0, 0, 0.5}, {4, 0, 0.5}, {0, 4, 0.5}});
    const ScreenFacet b = screen(1, {{0, 0, 0.5}, {4, 0, 0.5}, {0, 4, 0.5}});      // a's duplicate
    const ScreenFacet c = screen(2, {{0, 0, 0.25}, {4, 0, 0.75}, {0, 4, 0.5}});    // pierces a
    CHECK(DepthTieRule::covers(a, {1.5, 1.5}));
    CHECK(DepthTieRule::covers(a, {2, 2}));        // on the hypotenuse
    CHECK(DepthTieRule::covers(a, {0, 0.5}));      // on the left edge
    CHECK_FALSE(DepthTieRule::covers(a, {2.5, 2.5}));
    CHECK_FALSE(DepthTieRule::covers(a, {-0.5, 0.5}));
    int o = 7;
    REQUIRE(DepthTieRule::compare_depth(a, b, {1.5, 0.5}, o));
    CHECK(o == 0);
    // c's depth is 0.25 + x / 8 + y / 16: in front of a at (0.5, 0.5), behind it at (2, 2.5).
    REQUIRE(DepthTieRule::compare_depth(a, c, {0.5, 0.5}, o));
    CHECK(o == 1);
    REQUIRE(DepthTieRule::compare_depth(a, c, {2, 2.5}, o));
    CHECK(o == -1);
    REQUIRE(DepthTieRule::compare_depth(a, c, {2, 0}, o));  // on the line x / 8 + y / 16 = 1 / 4
    CHECK(o == 0);
    // Depth along a plane through rounded values: the comparison is exact, not within an epsilon.
    const ScreenFacet d = screen(3, {{0, 0, 0.5}, {4, 0, std::nextafter(0.5, 1.0)}, {0, 4, 0.5}});
    REQUIRE(DepthTieRule::compare_depth(a, d, {0.5, 0.5}, o));
    CHECK(o == -1);
    REQUIRE(DepthTieRule::compare_depth(a, d, {0, 0.5}, o));  // on the line where they meet
    CHECK(o == 0);
    // A facet collinear in (x, y) has no depth plane.
    const ScreenFacet e = screen(4, {{0, 0, 0}, {1, 1, 0}, {2, 2, 1}});
    CHECK_FALSE(DepthTieRule::compare_depth(a, e, {0.5, 0.5}, o));
}

// The plane z = 0.5 + 0.01 x through a square whose first three vertices are a sliver: the middle
// one rounded 1e-14 off the line of the others (and its depth by 1e-15), as world-space collinear
// vertices come out of the projection. The plane through that triple tilts by ~0.1 per pixel in y
// and put the square behind g at (2, 3); the rule takes a well-conditioned triple.
TEST_CASE("depth tie rule: the depth plane is not taken through a sliver", "[check][tie][regression]") {
    const ScreenFacet f = screen(0, {{0, 0, 0.5}, {2, 1e-14, 0.52 + 1e-15}, {4, 0, 0.54}, {4, 4, 0.54}, {0, 4, 0.5}});
    const ScreenFacet g = screen(1, {{0, 0, 0.55}, {4, 0, 0.59}, {4, 4, 0.59}, {0, 4, 0.55}});
    int o = 7;
    for (const Vec2 s : {Vec2(2, 3), Vec2(0.5, 3.5), Vec2(3.5, 0.5)}) {
        INFO("s " << s.x << "," << s.y);
        REQUIRE(DepthTieRule::compare_depth(f, g, s, o));
        CHECK(o == -1);
    }
}

TEST_CASE("depth tie rule on a rendered scene: duplicates tie, a piercing pair does not", "[check][tie]") {
    Scene sc;
    sc.facets.push_back(test::triangle(0, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
    sc.facets.push_back(test::triangle(1, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
    sc.facets.push_back(test::triangle(2, {-1, -1, -0.5}, {1, -1, 0.5}, {0, 1, 0}));
    const Camera cam = test::camera(sc, 32, 32, {0, 0, 4});
    const RenderContext sh(sc, cam, ShadingMode::flat);
    const ProjectedScene proj = project_scene(sh);
    const DepthTieRule rule(sc, proj);
    const SampleTruth t01 = rule.classify(16, 20, 0, 1);
    CHECK(t01.tie());
    CHECK(t01.str() == "tie");
    // Facet 2 is tilted about x = 0: nearer than facet 0 on the right, farther on the left.
    const SampleTruth right = rule.classify(20, 24, 0, 2), left = rule.classify(11, 24, 0, 2);
    CHECK(right.a_covers);
    CHECK(right.b_covers);
    CHECK(right.order == 1);
    CHECK(left.order == -1);
    CHECK_FALSE(right.tie());
    // Background against a facet.
    const SampleTruth bg = rule.classify(1, 1, -1, 0);
    CHECK_FALSE(bg.a_covers);
    CHECK_FALSE(bg.b_covers);
    CHECK(bg.str() == "neither");
    CHECK(rule.classify(16, 20, -1, 0).str() == "b only");
}

TEST_CASE("avis check: a scene where every algorithm agrees exits 0", "[check][cli]") {
    const fs::path off = write("octa.off", kOcta), json = tmpdir() / "octa.json";
    const Run r = run_avis("check " + off.string() + " --size 64x48 --json " + json.string());
    INFO(r.out << r.err);
    CHECK(r.code == 0);
    CHECK(r.out.find("check: pass") != std::string::npos);
    const auto j = nlohmann::json::parse(slurp(json));
    CHECK(j["pass"] == true);
    CHECK(j["facets"] == 8);
    REQUIRE(j["algorithms"].size() >= 1);  // raycast at least
    for (const auto& a : j["algorithms"]) {
        INFO(a["name"]);
        CHECK(a["differing"] == 0);
        CHECK(a["real"] == 0);
    }
    // The exact producers (BSP front to back, scanline sweep) agree per pixel and facet.
    REQUIRE(j.contains("exact_coverage"));
    CHECK(j["exact_coverage"]["compared"].size() >= 1);
    for (const auto& c : j["exact_coverage"]["compared"]) {
        CHECK(c["differing"] == 0);
        CHECK(c["max_diff_px2"].get<double>() <= 1e-9);
    }
    // The demo scene (no INPUT) too, at the pinned camera flags.
    const Run d = run_avis("check --eye 5,4,8 --target 0,0.8,0 --size 80x60 -q");
    INFO(d.out << d.err);
    CHECK(d.code == 0);
}

TEST_CASE("avis check --shadows object: the shadow methods against each other", "[check][cli][shadow]") {
    // The octahedron over a floor quad, one light: the fragments' and the counter's exact shadowed
    // areas agree, and the samples' masks are compared too.
    const std::string scene = std::string("OFF\n10 9 0\n1 1 0\n-1 1 0\n0 2 0\n0 0 0\n0 1 1\n0 1 -1\n") +
                              "-3 -0.5 -3\n-3 -0.5 3\n3 -0.5 3\n3 -0.5 -3\n"
                              "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n4 6 7 8 9\n";
    const fs::path off = write("octa_floor.off", scene), json = tmpdir() / "octa_floor.json";
    const Run r = run_avis("check " + off.string() + " --size 48x36 --shadows object --light 0.5,5,0.25 -q --json " + json.string());
    INFO(r.out << r.err);
    CHECK(r.code == 0);
    CHECK(r.out.find("shadow methods") != std::string::npos);
    const auto j = nlohmann::json::parse(slurp(json));
    CHECK(j["shadows"] == "object");
    REQUIRE(j.contains("shadow_methods"));
    CHECK(j["shadow_methods"]["exact_area_differing"] == 0);
    CHECK(j["shadow_methods"]["exact_area_max_difference"].get<double>() <= 1e-9);
    CHECK(j["shadow_stats"]["shadows"]["fragments"]["shadowed_fragments"].get<int>() > 0);
}

TEST_CASE("avis check: duplicate coplanar facets are exact ties, reported, exit 0", "[check][cli]") {
    const fs::path off = write("dup.off", kDup), json = tmpdir() / "dup.json";
    const Run r = run_avis("check " + off.string() + " --size 64x48 --print-ties --json " + json.string());
    INFO(r.out << r.err);
    CHECK(r.code == 0);
    const auto j = nlohmann::json::parse(slurp(json));
    CHECK(j["pass"] == true);
    size_t ties = 0;
    for (const auto& a : j["algorithms"]) {
        CHECK(a["real"] == 0);
        ties += a["ties"].get<size_t>();
        for (const auto& d : a["listed"]) {
            CHECK(d["class"] == "tie");
            // Only the duplicated pairs can tie.
            const int x = d["zbuffer_id"], y = d["id"];
            CHECK(std::min(x, y) + std::max(x, y) == 3);
        }
    }
    for (const auto& c : j["exact_coverage"]["compared"]) CHECK(c["differing"] == 0);
    // The BSP painter draws coplanar facets in its own order, so at least it reports ties.
    CHECK(ties > 0);
    CHECK(r.out.find("tie") != std::string::npos);
}

// Found by fuzz/fuzz_render (crash-7dcd00cd): two triangles in the plane y = 0 that share only an
// edge direction, a degenerate face and a zero-area face. Seen from the fitted orthographic camera
// the BSP painter and the z-buffer pick different coplanar facets at two samples; their projected
// planes differ by rounding, so only world-space coplanarity makes it a tie.
const char* kFuzzCoplanar = "OFF\n4 4 0\n0 0 1\n1 0 0\n0 0 0\n0 0 9\n3 0 2 1\n3 0 0 3\n3 0 3 2\n3 1 2 3\n";

TEST_CASE("regression (fuzz): coplanar facets with different vertices tie", "[check][tie][regression]") {
    const fs::path off = write("fuzz_coplanar.off", kFuzzCoplanar), json = tmpdir() / "fuzz_coplanar.json";
    const Run r = run_avis("check " + off.string() + " --size 16x16 --ortho --no-exact --print-ties --json " + json.string());
    INFO(r.out << r.err);
    CHECK(r.code == 0);
    const auto j = nlohmann::json::parse(slurp(json));
    for (const auto& a : j["algorithms"]) {
        CHECK(a["real"] == 0);
        for (const auto& d : a["listed"]) CHECK(d["exact"] == "coplanar tie");
    }
    Facet f, g;
    f.rings = {{{0, 0, 1}, {0, 0, 0}, {1, 0, 0}}};
    g.rings = {{{1, 0, 0}, {0, 0, 0}, {0, 0, 9}}};
    CHECK(DepthTieRule::coplanar(f, g));
    g.rings[0][2].y = 1e-300;
    CHECK_FALSE(DepthTieRule::coplanar(f, g));
}

TEST_CASE("avis check: bad flags exit 2 with one line", "[check][cli]") {
    const fs::path off = write("octa2.off", kOcta);
    for (const std::string& args : {std::string(" --algos nosuch"), std::string(" --json out.txt"),
                                    std::string(" --size 0x4"), std::string(" --fov 200"),
                                    std::string(" --json /no/such/dir/x.json")}) {
        const Run r = run_avis("check " + off.string() + args);
        INFO(args << ": " << r.err);
        CHECK(r.code == 2);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    }
    const Run missing = run_avis("check " + (tmpdir() / "missing.off").string());
    CHECK(missing.code == 1);
    CHECK(missing.err.find("missing.off") != std::string::npos);
}
