// The exact scanline sweep (scanline_visible_map: trapezoids in strips) against the exact rational
// oracle (tests/oracle.hpp), including facets that pierce each other, holes and transparency; and
// partition of unity on a triangle fan.
#include "exact_testing.hpp"
#include "scanline/scanline.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

using namespace avis;
using namespace avis::exacttest;

namespace {

void check_against_oracle(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent, int w, int h) {
    check_map_against_oracle(scanline_visible_map(facets, transparent, w, h), facets, transparent, w, h);
}

}  // namespace

TEST_CASE("exact sweep: single facets against the oracle", "[scanline][exact]") {
    check_against_oracle({make_facet(0, {{{1, 1}, {5, 1}, {5, 3}, {1, 3}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{0.5, 0.25}, {4.5, 0.25}, {4.5, 3.75}, {0.5, 3.75}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{-3, -2}, {9.5, 1.3}, {2.2, 8.7}}}, 0, 0, 0)}, {false}, 6, 6);
    check_against_oracle({make_facet(0, {{{0.3, 0.2}, {5.7, 0.4}, {5.2, 5.6}, {2.9, 2.1}, {0.4, 5.1}},
                                         {{1.1, 1.0}, {2.0, 1.9}, {1.3, 2.8}}},
                                     0, 0, 0)},
                         {false}, 6, 6);
}

TEST_CASE("exact sweep: random facets piercing each other, with holes and transparency", "[scanline][exact]") {
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> slope(-0.08, 0.08), off(-0.5, 0.5);
    for (int scene = 0; scene < 16; ++scene) {
        const int w = 7, h = 6;
        std::vector<ScreenFacet> facets;
        std::vector<bool> tr;
        const int n = 2 + scene % 5;
        for (int k = 0; k < n; ++k) {
            std::vector<Ring2> rings{k % 2 ? random_triangle(rng, -1, 8) : random_star(rng, -1, 8, 7, false)};
            if (k % 3 == 2) {  // a hole: a small triangle around the outer ring's first vertex's centroid side
                const Vec2 c = (rings[0][0] + rings[0][1] + rings[0][2]) / 3.0;
                rings.push_back({c + Vec2(-0.3, -0.2), c + Vec2(0.3, -0.2), c + Vec2(0, 0.3)});
            }
            // Tilted planes that cross inside the image: the facets pierce each other.
            facets.push_back(make_facet(k, rings, slope(rng), slope(rng), off(rng)));
            tr.push_back(scene >= 8 && k % 3 == 1);
        }
        INFO("scene " << scene);
        check_against_oracle(facets, tr, w, h);
    }
}

TEST_CASE("exact sweep: a triangle fan covers its pixels exactly once (no conflation)", "[scanline][exact]") {
    std::vector<ScreenFacet> fan;
    const Vec2 c(4.3, 3.7);
    const int n = 13;
    for (int k = 0; k < n; ++k) {
        const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
        fan.push_back(make_facet(k, {{c, c + 9.0 * Vec2(std::cos(a0), std::sin(a0)), c + 9.0 * Vec2(std::cos(a1), std::sin(a1))}},
                                 0.01 * k, -0.02, 0.1));
    }
    const VisibleMap m = scanline_visible_map(fan, std::vector<bool>(n, false), 8, 8);
    for (size_t p = 0; p < m.pixel_count(); ++p) CHECK(std::fabs(m.covered(p) - 1.0) <= 1e-12);
}

#include "core/depth_tie.hpp"
#include "core/exact/exact_render.hpp"
#include "scanline_testing.hpp"

TEST_CASE("exact sweep on a closed mesh: no conflation, ids as the z-buffer's", "[scanline][exact]") {
    using namespace avis::scantest;
    const Scene scene = torus(24, 12, 1.0, 0.4);
    const Camera cam = camera_for(scene, 64, 48);
    RenderContext ctx(scene, cam, ShadingMode::flat);
    Stats st;
    const VisibleMap m = scanline_exact_map(ctx, st);
    const Frame exact = render_exact(m, ctx);
    const SampleImage z = render_zbuffer(ctx, st);
    size_t inside = 0;
    for (int j = 1; j + 1 < cam.height; ++j)
        for (int i = 1; i + 1 < cam.width; ++i) {
            // A pixel whose 3 x 3 neighbourhood is all covered at the centres is inside the silhouette.
            bool all = true;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) all = all && z.id[(j + dj) * cam.width + i + di] >= 0;
            if (!all) continue;
            ++inside;
            CHECK(std::fabs(*exact.alpha.at(i, j) - 1.0) <= 1e-6);  // float image: 1 to its precision
            CHECK(std::fabs(m.covered(size_t(j) * cam.width + i) - 1.0) <= 1e-12);
        }
    // Ids at pixel centres: the exact region containing the centre against the z-buffer's sample;
    // they may differ only at an exact depth tie (an edge shared by two facets through the centre).
    const ProjectedScene proj = project_scene(ctx);
    const DepthTieRule rule(scene, proj);
    size_t untied = 0;
    for (int k = 0; k < cam.width * cam.height; ++k)
        if (int(exact.ids.data[k]) != z.id[k] && !rule.classify(k % cam.width, k / cam.width, int(exact.ids.data[k]), z.id[k]).tie()) {
            UNSCOPED_INFO("pixel " << k % cam.width << "," << k / cam.width << ": exact " << int(exact.ids.data[k])
                                   << " zbuffer " << z.id[k]);
            ++untied;
        }
    CHECK(inside > 200);
    CHECK(untied == 0);
}

TEST_CASE("exact sweep on a small projected closed mesh against the oracle", "[scanline][exact]") {
    using namespace avis::scantest;
    // Small: the oracle's arrangement holds every pair's piercing line.
    const Scene scene = torus(4, 3, 1.0, 0.45);
    const Camera cam = camera_for(scene, 9, 7);
    RenderContext ctx(scene, cam, ShadingMode::flat);
    const ProjectedScene proj = project_scene(ctx);
    std::vector<ScreenFacet> facets;
    for (int f : proj.opaque) facets.push_back(proj.facets[f]);
    check_against_oracle(facets, std::vector<bool>(facets.size(), false), cam.width, cam.height);
}

// bones.off (libcgal-demo) at 64x48 with the fitted camera: the 35 projected facets that touch
// pixel (43, 35), literal. A gap opens downwards from the point where two segments cross on the
// mesh edge shared by facets 65 and 72 (a fold: 72 is in front). The gap was decided at its
// one-ulp apex, a hair beyond that edge, where facet 65's plane is the nearer, and the decision was
// kept for the sub-strips below: 3e-4 px^2 of facet 65 where facet 72 is. A decision is now kept
// only when its point is strictly inside every facet covering the gap.
namespace {

std::vector<ScreenFacet> bones_fold_facets() {
    return {
        literal_facet(54, {{44.576429796010999, 35.686404165943998, -0.35344901126641132}, {43.975737776826477, 36.313271070694817, -0.33703010472655492}, {44.588089650859686, 36.16621471785357, -0.34334224518001766}}),
        literal_facet(55, {{43.954733143627422, 35.554881631502411, -0.35299339537922092}, {43.975737776826477, 36.313271070694817, -0.33703010472655492}, {44.576429796010999, 35.686404165943998, -0.35344901126641132}}),
        literal_facet(57, {{43.954733143627422, 35.554881631502411, -0.35299339537922092}, {44.576429796010999, 35.686404165943998, -0.35344901126641132}, {44.353847967041467, 34.733300772793839, -0.31828561018936119}}),
        literal_facet(62, {{44.121901115892463, 35.150693463221387, -0.23718047766678199}, {43.729602933793849, 34.58923752484931, -0.29694812068497656}, {44.125520839123865, 34.538511578496525, -0.25031419084026424}}),
        literal_facet(63, {{43.74823881283006, 35.919939496203405, -0.26878766505257834}, {43.729602933793849, 34.58923752484931, -0.29694812068497656}, {44.121901115892463, 35.150693463221387, -0.23718047766678199}}),
        literal_facet(64, {{43.544437232894317, 36.030646537463554, -0.32312280854634057}, {43.729602933793849, 34.58923752484931, -0.29694812068497656}, {43.74823881283006, 35.919939496203405, -0.26878766505257834}}),
        literal_facet(65, {{43.546227967493358, 35.406868849406592, -0.33685793042258394}, {43.729602933793849, 34.58923752484931, -0.29694812068497656}, {43.544437232894317, 36.030646537463554, -0.32312280854634057}}),
        literal_facet(66, {{44.392528397550244, 36.236357223146371, -0.28701489198442265}, {43.74823881283006, 35.919939496203405, -0.26878766505257834}, {44.121901115892463, 35.150693463221387, -0.23718047766678199}}),
        literal_facet(68, {{43.975737776826477, 36.313271070694817, -0.33703010472655492}, {43.544437232894317, 36.030646537463554, -0.32312280854634057}, {43.74823881283006, 35.919939496203405, -0.26878766505257834}}),
        literal_facet(69, {{44.392528397550244, 36.236357223146371, -0.28701489198442265}, {43.975737776826477, 36.313271070694817, -0.33703010472655492}, {43.74823881283006, 35.919939496203405, -0.26878766505257834}}),
        literal_facet(70, {{43.954733143627422, 35.554881631502411, -0.35299339537922092}, {43.546227967493358, 35.406868849406592, -0.33685793042258394}, {43.544437232894317, 36.030646537463554, -0.32312280854634057}}),
        literal_facet(71, {{43.975737776826477, 36.313271070694817, -0.33703010472655492}, {43.954733143627422, 35.554881631502411, -0.35299339537922092}, {43.544437232894317, 36.030646537463554, -0.32312280854634057}}),
        literal_facet(72, {{43.729602933793849, 34.58923752484931, -0.29694812068497656}, {43.546227967493358, 35.406868849406592, -0.33685793042258394}, {43.954733143627422, 35.554881631502411, -0.35299339537922092}}),
        literal_facet(73, {{44.353847967041467, 34.733300772793839, -0.31828561018936119}, {43.729602933793849, 34.58923752484931, -0.29694812068497656}, {43.954733143627422, 35.554881631502411, -0.35299339537922092}}),
        literal_facet(88, {{43.61713354302762, 35.399265130842522, -0.33781018500452509}, {42.840684544538938, 35.264411211024196, -0.30804087948954506}, {42.934662152317181, 35.868798060292143, -0.29244817192596168}}),
        literal_facet(89, {{43.980999008760719, 36.040564044737174, -0.32824190539485332}, {43.61713354302762, 35.399265130842522, -0.33781018500452509}, {42.934662152317181, 35.868798060292143, -0.29244817192596168}}),
        literal_facet(90, {{43.833190167241689, 36.295720025396371, -0.30640701800498149}, {43.980999008760719, 36.040564044737174, -0.32824190539485332}, {42.934662152317181, 35.868798060292143, -0.29244817192596168}}),
        literal_facet(91, {{44.141895378439386, 34.889211206524543, -0.24249528089576733}, {43.571167211738043, 35.343041096453369, -0.22095334539266179}, {43.006743957253491, 34.982754279829898, -0.22376297865950934}}),
        literal_facet(93, {{42.934662152317181, 35.868798060292143, -0.29244817192596168}, {38.914553880057554, 34.967627065335321, -0.17448020557032873}, {43.006743957253491, 34.982754279829898, -0.22376297865950934}}),
        literal_facet(102, {{42.840684544538938, 35.264411211024196, -0.30804087948954506}, {43.61713354302762, 35.399265130842522, -0.33781018500452509}, {43.59937803853478, 34.768442037069448, -0.32976826329400266}}),
        literal_facet(103, {{42.840684544538938, 35.264411211024196, -0.30804087948954506}, {43.59937803853478, 34.768442037069448, -0.32976826329400266}, {43.663869911015489, 34.19363318422679, -0.29689754060508616}}),
        literal_facet(104, {{42.753450775803685, 34.766360615243585, -0.27367999356717637}, {42.840684544538938, 35.264411211024196, -0.30804087948954506}, {43.663869911015489, 34.19363318422679, -0.29689754060508616}}),
        literal_facet(109, {{43.571167211738043, 35.343041096453369, -0.22095334539266179}, {44.141895378439386, 34.889211206524543, -0.24249528089576733}, {43.768977830415288, 35.347831050099721, -0.2819681182378283}}),
        literal_facet(110, {{43.571167211738043, 35.343041096453369, -0.22095334539266179}, {43.340797614078468, 35.4602721559408, -0.26562362164405773}, {43.006743957253491, 34.982754279829898, -0.22376297865950934}}),
        literal_facet(111, {{43.768977830415288, 35.347831050099721, -0.2819681182378283}, {43.340797614078468, 35.4602721559408, -0.26562362164405773}, {43.571167211738043, 35.343041096453369, -0.22095334539266179}}),
        literal_facet(112, {{43.006743957253491, 34.982754279829898, -0.22376297865950934}, {43.340797614078468, 35.4602721559408, -0.26562362164405773}, {42.934662152317181, 35.868798060292143, -0.29244817192596168}}),
        literal_facet(113, {{42.934662152317181, 35.868798060292143, -0.29244817192596168}, {43.340797614078468, 35.4602721559408, -0.26562362164405773}, {43.833190167241689, 36.295720025396371, -0.30640701800498149}}),
        literal_facet(114, {{43.833190167241689, 36.295720025396371, -0.30640701800498149}, {43.340797614078468, 35.4602721559408, -0.26562362164405773}, {43.768977830415288, 35.347831050099721, -0.2819681182378283}}),
        literal_facet(117, {{43.768977830415288, 35.347831050099721, -0.2819681182378283}, {44.141895378439386, 34.889211206524543, -0.24249528089576733}, {43.59937803853478, 34.768442037069448, -0.32976826329400266}}),
        literal_facet(118, {{43.833190167241689, 36.295720025396371, -0.30640701800498149}, {43.768977830415288, 35.347831050099721, -0.2819681182378283}, {43.980999008760719, 36.040564044737174, -0.32824190539485332}}),
        literal_facet(119, {{43.980999008760719, 36.040564044737174, -0.32824190539485332}, {43.768977830415288, 35.347831050099721, -0.2819681182378283}, {43.59937803853478, 34.768442037069448, -0.32976826329400266}}),
        literal_facet(143, {{43.59937803853478, 34.768442037069448, -0.32976826329400266}, {43.61713354302762, 35.399265130842522, -0.33781018500452509}, {43.980999008760719, 36.040564044737174, -0.32824190539485332}}),
        literal_facet(465, {{43.02164638156372, 34.546303318081954, -0.078828264384784436}, {42.940764019054697, 34.527766897162543, -0.092472330806996961}, {41.468925715440825, 35.070294133290062, -0.047118610516831673}}),
        literal_facet(466, {{43.181615506690527, 34.452763414192503, -0.062159013586168106}, {43.02164638156372, 34.546303318081954, -0.078828264384784436}, {41.468925715440825, 35.070294133290062, -0.047118610516831673}}),
        literal_facet(467, {{41.723875413518378, 34.363302706368742, -0.007137802059100932}, {43.181615506690527, 34.452763414192503, -0.062159013586168106}, {41.468925715440825, 35.070294133290062, -0.047118610516831673}})};
}

}  // namespace

TEST_CASE("regression: a decision at a gap's apex on a mesh edge is not kept", "[scanline][exact][regression]") {
    // The oracle (the test below) sees no area of facet 65 in pixel (43, 35): facet 72 is in front
    // over the whole fold.
    const std::vector<ScreenFacet> facets = bones_fold_facets();
    const VisibleMap m = scanline_visible_map(facets, std::vector<bool>(facets.size(), false), 64, 48);
    const size_t pixel = 35 * 64 + 43;
    double a65 = 0, a72 = 0;
    for (uint32_t k = m.begin(pixel); k < m.end(pixel); ++k) {
        const VisibleRegion& r = m.regions[k];
        if (r.facet == 65) a65 += m.area(pixel, r);
        if (r.facet == 72) a72 += m.area(pixel, r);
    }
    CHECK(a65 <= 1e-9);  // the 1e-9 px^2 of every comparison with the oracle (was 3e-4)
    CHECK(a72 > 0.1);
}

// The sweep of `facets` on the W x H raster against the oracle on the same facets translated by
// (-dx, -dy), exactly (Sterbenz), on a w x h raster that holds them: exact rational arithmetic
// gives the same visibility, at a fraction of the cost of the whole grid (the sweep itself must
// see the original coordinates). Returns the number of (pixel, facet) keys compared.
static size_t check_window_against_oracle(const std::vector<ScreenFacet>& facets, int W, int H, int dx, int dy, int w, int h) {
    const VisibleMap m = scanline_visible_map(facets, std::vector<bool>(facets.size(), false), W, H);
    std::vector<ScreenFacet> moved = facets;
    for (ScreenFacet& f : moved)
        for (ScreenRing& r : f.rings)
            for (ScreenVertex& v : r) v.p.x -= dx, v.p.y -= dy;
    const auto want = oracle::by_key(oracle::visible_pieces(moved, std::vector<bool>(moved.size(), false), w, h));
    std::map<oracle::AreaKey, std::pair<double, double>> all;
    for (const auto& [k, a] : want) all[k].first = a;
    for (const auto& [k, a] : map_by_key(m)) {
        const int i = int(k.first % size_t(W)) - dx, j = int(k.first / size_t(W)) - dy;
        REQUIRE((i >= 0 && i < w && j >= 0 && j < h));
        all[{size_t(j) * size_t(w) + size_t(i), k.second}].second += a;
    }
    size_t bad = 0;
    for (const auto& [k, a] : all) {
        if (std::fabs(a.first - a.second) <= 1e-9) continue;
        ++bad;
        INFO("pixel " << k.first % size_t(w) + size_t(dx) << "," << k.first / size_t(w) + size_t(dy) << " facet "
                      << k.second[0] << " oracle " << a.first << " sweep " << a.second);
        CHECK(std::fabs(a.first - a.second) <= 1e-9);
    }
    CHECK(bad == 0);
    return all.size();
}

TEST_CASE("regression: the bones fold against the oracle", "[scanline][exact][regression]") {
    CHECK(check_window_against_oracle(bones_fold_facets(), 64, 48, 38, 32, 8, 8) > 20);
}

TEST_CASE("regression: a decision beside a piercing segment is not kept", "[scanline][exact][regression]") {
    // Three facets of mask_cone.off projected at 200 x 150: 0 and 1 share an edge, 2 pierces both.
    // In row 71 two piercing segments cross; the gap decided at their crossing (an apex one ulp
    // wide, its point on the far side of the exact line where the depth planes of 0 and 2 meet)
    // was kept for the sub-strip below: 2 in front of 0 over 1.3e-3 px^2 of pixel (95, 71).
    const std::vector<ScreenFacet> facets = {
        literal_facet(0, {{92.550803618434912, 72.416144889911166, 0.58098116460691374}, {92.155186680244341, 80.953074177065631, -0.17324592984836812}, {96.74090643315445, 68.490201259850309, 0.050990504526156735}}),
        literal_facet(1, {{94.002001700810524, 85.076379786141402, -0.32245990959875659}, {96.74090643315445, 68.490201259850309, 0.050990504526156735}, {92.155186680244341, 80.953074177065631, -0.17324592984836812}}),
        literal_facet(2, {{94.472596971191052, 71.324077524592397, -0.046519334244876719}, {95.810553224269341, 71.738112534162383, -0.10340838999636423}, {95.86030834379315, 72.24020289774802, 0.046639211327878273}})};
    CHECK(check_window_against_oracle(facets, 200, 150, 88, 64, 12, 24) > 20);
}
