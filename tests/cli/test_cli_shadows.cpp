// `avis render --shadows ...` end to end: the flags, the --shadow-mask layer of every algorithm
// against an analytic oracle, the exact mask's total area against the closed-form area, and the
// shadow map against the volumes away from shadow edges.
//
// The scene: a floor square [-4, 4]^2 at y = 0 (facet 0), a square occluder [-1, 1]^2 at y = 1
// (facet 1), a point light at (0, 3, 0), seen from straight above at (0, 10, 0). By similar
// triangles the occluder's shadow on the floor is [-1.5, 1.5]^2; the occluder itself (lit: it
// faces the light) hides [-10/9, 10/9]^2 of the floor from the eye.
#include "cli_testing.hpp"

#include "core/io/image.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace avis;
using namespace avis::test;

namespace {

constexpr int kSize = 64;
constexpr double kFov = 40;
const std::string kCamera = "--eye 0,10,0 --target 0,0,0 --up 0,0,-1 --fov 40 --size 64x64 -q";

fs::path scene_file() {
    return write("shadow_scene.json", R"({
  "lights": [{"type": "point", "position": [0, 3, 0], "intensity": 1}],
  "objects": [
    {"name": "floor", "polygons": [{"rings": [[[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]]]}]},
    {"name": "occluder", "polygons": [{"rings": [[[-1, 1, -1], [-1, 1, 1], [1, 1, 1], [1, 1, -1]]]}]}
  ]
})");
}

// The world point seen at raster point (x, y) and whether it is in the occluder's shadow:
// the pinned camera (lookAt from (0, 10, 0), up -z, vertical fov 40) gives the ray direction
// forward + ndc.x tan(fov/2) aspect right + ndc.y tan(fov/2) up' with right = +x, up' = -z.
bool shadowed_at(double x, double y, double* dist_to_edge = nullptr) {
    const double t = std::tan(kFov * M_PI / 360.0);
    const double nx = 2 * x / kSize - 1, ny = 1 - 2 * y / kSize;
    const double dx = nx * t, dz = -ny * t;  // per unit of descent (forward = -y)
    // The occluder at y = 1 (9 units below the eye) first, then the floor (10 units).
    const double ox = 9 * dx, oz = 9 * dz;
    if (std::abs(ox) < 1 && std::abs(oz) < 1) {
        if (dist_to_edge) *dist_to_edge = std::min(1 - std::abs(ox), 1 - std::abs(oz));
        return false;
    }
    const double fx = 10 * dx, fz = 10 * dz;
    const double m = std::max(std::abs(fx), std::abs(fz));
    if (dist_to_edge) *dist_to_edge = std::min(std::abs(m - 1.5), std::max(std::abs(ox), std::abs(oz)) - 1);
    return m < 1.5;
}

Image read(const fs::path& p) {
    auto img = read_pfm(p.string());
    REQUIRE(img);
    return std::move(*img);
}

}  // namespace

TEST_CASE("shadow flags are checked before any work", "[cli][shadows]") {
    const fs::path out = tmpdir() / "never.png";
    Run r = run_avis("render --shadows sometimes -o " + out.string());
    CHECK(r.code == 2);
    CHECK(r.err.find("--shadows 'sometimes'") != std::string::npos);
    r = run_avis("render --shadows none --shadow-mask " + (tmpdir() / "m.pfm").string() + " -o " + out.string());
    CHECK(r.code == 2);
    CHECK(r.err.find("needs --shadows") != std::string::npos);
    r = run_avis("render --shadows map --shadow-bias nan -o " + out.string());
    CHECK(r.code == 2);
    CHECK(r.err.find("--shadow-bias") != std::string::npos);
    r = run_avis("render --shadows map --shadow-map-size 0 -o " + out.string());
    CHECK(r.code == 2);
    r = run_avis("render --shadows volume --shadow-mask " + (tmpdir() / "m.png").string() + " -o " + out.string());
    CHECK(r.code == 2);
    CHECK(r.err.find("unsupported extension") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(tmpdir() / "m.pfm"));
}


TEST_CASE("shadow mask of every algorithm matches the analytic shadow at pixel centres", "[cli][shadows]") {
    const fs::path scene = scene_file();
    for (const char* algo : {"zbuffer", "raycast", "scanline", "scanline-zbuf", "bsp", "warnock", "depthsort"}) {
        INFO(algo);
        const fs::path mask = tmpdir() / (std::string("mask_") + algo + ".pfm");
        const fs::path ids = tmpdir() / (std::string("ids_") + algo + ".pfm");
        const Run r = run_avis("render " + scene.string() + " " + kCamera + " --algo " + algo +
                               " --shadows volume --shadow-mask " + mask.string() + " --ids " + ids.string() + " -o " +
                               (tmpdir() / "img.png").string());
        REQUIRE(r.code == 0);
        const Image m = read(mask), id = read(ids);
        int shadowed = 0, wrong = 0;
        for (int j = 0; j < kSize; ++j)
            for (int i = 0; i < kSize; ++i) {
                double edge = 0;
                const bool want = shadowed_at(i + 0.5, j + 0.5, &edge);
                REQUIRE(edge > 1e-9);  // no pixel centre on a shadow or silhouette edge
                const float got = *m.at(i, j);
                shadowed += got == 1.f;
                wrong += got != (want ? 1.f : 0.f);
                if (want) CHECK(*id.at(i, j) == 0.f);
            }
        CHECK(wrong == 0);
        CHECK(shadowed > 200);  // the shadow ring is visible
    }
}

TEST_CASE("shadow counts: the counter's layers at pixel centres, whatever the shadow method", "[cli][shadows]") {
    // The eye is in no volume (C0 = 0); a floor point in the shadow is seen through one side of the
    // occluder's volume, which faces the eye (front 1, back 0); a lit one through none.
    const fs::path scene = scene_file();
    for (const char* method : {"none", "object"}) {
        INFO(method);
        const fs::path counts = tmpdir() / (std::string("counts_") + method + ".pfm");
        const fs::path hidden = tmpdir() / (std::string("counts_") + method + "-hidden.pfm");
        const Run r = run_avis("render " + scene.string() + " " + kCamera + " --shadows " + method + " --shadow-counts " +
                               counts.string() + " -o " + (tmpdir() / "img.png").string());
        REQUIRE(r.code == 0);
        const Image c = read(counts), h = read(hidden);
        REQUIRE(c.channels == 3);
        REQUIRE(h.channels == 1);
        REQUIRE(c.width == kSize);
        int shadowed = 0;
        for (int j = 0; j < kSize; ++j)
            for (int i = 0; i < kSize; ++i) {
                const bool want = shadowed_at(i + 0.5, j + 0.5);
                const float* v = c.at(i, j);
                CHECK(v[0] == 0.f);
                CHECK(v[1] == (want ? 1.f : 0.f));
                CHECK(v[2] == 0.f);
                shadowed += want;
            }
        CHECK(shadowed > 200);
    }
    const Run bad = run_avis("render " + scene.string() + " " + kCamera + " --shadow-counts " + (tmpdir() / "c.png").string() +
                             " -o " + (tmpdir() / "never2.png").string());
    CHECK(bad.code == 2);
    CHECK(bad.err.find("--shadow-counts") != std::string::npos);
    CHECK_FALSE(fs::exists(tmpdir() / "never2.png"));
}

TEST_CASE("exact shadow mask: its total is the closed-form visible shadow area", "[cli][shadows][exact]") {
    const fs::path scene = scene_file();
    // Screen scale on the floor plane (10 units from the eye): pixels per world unit.
    const double s = kSize / (2 * 10 * std::tan(kFov * M_PI / 360.0));
    const double want = (3.0 * 3.0 - std::pow(20.0 / 9.0, 2)) * s * s;
    for (const char* algo : {"bsp", "scanline", "tiles"}) {
        INFO(algo);
        const fs::path mask = tmpdir() / (std::string("emask_") + algo + ".pfm");
        const Run r = run_avis("render " + scene.string() + " " + kCamera + " --algo " + algo +
                               " --aa exact --shadows volume --shadow-mask " + mask.string() + " -o " +
                               (tmpdir() / "eimg.png").string());
        REQUIRE(r.code == 0);
        const Image m = read(mask);
        double total = 0;
        for (float v : m.data) {
            CHECK(v >= 0.f);
            CHECK(v <= 1.f);
            total += v;
        }
        CHECK(total == Approx(want).epsilon(1e-6));
    }
}

TEST_CASE("shadow map agrees with the volumes away from shadow edges", "[cli][shadows]") {
    const fs::path scene = scene_file();
    const fs::path vm = tmpdir() / "vol.pfm", mm = tmpdir() / "map.pfm";
    REQUIRE(run_avis("render " + scene.string() + " " + kCamera + " --shadows volume --shadow-mask " + vm.string() +
                     " -o " + (tmpdir() / "v.png").string())
                .code == 0);
    REQUIRE(run_avis("render " + scene.string() + " " + kCamera + " --shadows map --shadow-map-size 1024 --shadow-mask " +
                     mm.string() + " -o " + (tmpdir() / "m.png").string())
                .code == 0);
    const Image v = read(vm), m = read(mm);
    int far_from_edge = 0, differ = 0;
    for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
            double edge = 0;
            shadowed_at(i + 0.5, j + 0.5, &edge);
            if (edge < 0.2) continue;  // within a fifth of a world unit (~1.1 px) of an edge
            ++far_from_edge;
            differ += *v.at(i, j) != *m.at(i, j);
        }
    CHECK(far_from_edge > 3000);
    CHECK(differ == 0);
}

TEST_CASE("avis check with shadows: a duplicated floor is on its twin's volume boundary, not inside", "[cli][shadows][check]") {
    // The floor twice (facets 0 and 1, same vertices): each one's cap lies in the other's plane.
    // The z-buffer and the ray caster find the visible floor point at depths that differ by
    // rounding; the twin's cap must count on neither (shadow_counts' coplanar rule), so their masks
    // agree, and the exact producers agree on the shadowed areas.
    const fs::path scene = write("dup_floor.json", R"({
  "lights": [{"type": "point", "position": [0.3, 3, 0.2], "intensity": 1}],
  "objects": [
    {"name": "floor", "polygons": [{"rings": [[[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]]]},
                                   {"rings": [[[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]]]}]},
    {"name": "occluder", "polygons": [{"rings": [[[-1, 1, -1], [-1, 1, 1], [1, 1, 1], [1, 1, -1]]]}]}
  ]
})");
    const fs::path json = tmpdir() / "dup_floor_check.json";
    const Run r = run_avis("check " + scene.string() + " --eye 2,7,5 --target 0,0,0 --size 48x36 -q --json " + json.string());
    INFO(r.out << r.err);
    CHECK(r.code == 0);
    const auto j = nlohmann::json::parse(slurp(json));
    CHECK(j["shadows"] == "volume");
    for (const auto& a : j["algorithms"]) CHECK(a["shadow_differing"] == 0);
}

