// Scenes and comparisons for the scanline tests: random exactly planar facets (concave rings,
// holes, facets piercing each other), a closed mesh, and the z-buffer as the oracle, sample by
// sample at the pixel centres.
#pragma once

#include "core/camera.hpp"
#include "core/depth_tie.hpp"
#include "core/error.hpp"
#include "core/fill.hpp"
#include "core/generators.hpp"
#include "core/samples.hpp"
#include "core/scene.hpp"
#include "core/shading.hpp"
#include "core/zbuffer.hpp"
#include "scanline/scanline.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace avis::scantest {

// Deterministic doubles on a dyadic grid (multiples of 2^-10), so that a x + b y + c below is exact.
struct Rng {
    std::mt19937_64 g;
    explicit Rng(uint64_t seed) : g(seed) {}
    double uniform(double lo, double hi) {
        const double u = double(g() >> 11) * 0x1p-53;
        return std::round((lo + (hi - lo) * u) * 1024.0) / 1024.0;
    }
    int integer(int lo, int hi) { return lo + int(g() % uint64_t(hi - lo + 1)); }
};

// A facet on the plane z = a x + b y + c (a, b, c multiples of 1/8: the points are exactly planar).
inline Facet planar_facet(int id, const std::vector<Ring2>& rings, double a, double b, double c) {
    Facet f;
    f.id = id;
    for (const Ring2& r : rings) {
        Ring3 q;
        for (const Vec2& p : r) q.push_back({p.x, p.y, a * p.x + b * p.y + c});
        f.rings.push_back(q);
    }
    return f;
}

// A star-shaped concave ring of k vertices around (cx, cy), radii in [r * lo, r].
inline Ring2 star(Rng& rng, double cx, double cy, double r, int k, double lo, bool clockwise = false) {
    Ring2 ring;
    for (int i = 0; i < k; ++i) {
        const double t = 2 * M_PI * (clockwise ? k - i : i) / k;
        const double rr = rng.uniform(r * lo, r);
        ring.push_back({std::round((cx + rr * std::cos(t)) * 1024) / 1024, std::round((cy + rr * std::sin(t)) * 1024) / 1024});
    }
    return ring;
}

// `n` random facets: concave stars with up to `max_holes` holes (small stars in disjoint cells
// near the centre), on random tilted planes through a common slab, so they pierce each other.
inline Scene random_scene(uint64_t seed, int n, int max_holes) {
    Rng rng(seed);
    Scene s;
    for (int i = 0; i < n; ++i) {
        const double cx = rng.uniform(-2, 2), cy = rng.uniform(-2, 2), r = rng.uniform(0.6, 1.6);
        std::vector<Ring2> rings{star(rng, cx, cy, r, rng.integer(5, 14), 0.6)};
        const int holes = rng.integer(0, max_holes);
        // Holes in the cells of a 2 x 2 grid inside the disc of radius 0.45 r.
        for (int h = 0; h < holes && h < 4; ++h) {
            const double hx = cx + ((h & 1) ? 0.2 : -0.2) * r, hy = cy + ((h & 2) ? 0.2 : -0.2) * r;
            rings.push_back(star(rng, hx, hy, 0.18 * r, rng.integer(3, 7), 0.5, true));
        }
        const double a = rng.integer(-6, 6) / 8.0, b = rng.integer(-6, 6) / 8.0, c = rng.integer(-8, 8) / 8.0;
        s.facets.push_back(planar_facet(i, rings, a, b, c));
    }
    return s;
}

// A closed torus of triangles (every edge shared by exactly two facets): core/generators, shared
// with bench/scanline_bench.
using gen::torus;

inline Camera camera_for(const Scene& s, int w, int h, bool ortho = false, double fov = 40) {
    Result<Camera> c = make_camera(fit_camera(s.bounds(), w, h, fov, ortho), s.bounds());
    return c.value();
}

struct Comparison {
    size_t samples = 0, covered = 0;
    size_t mismatches = 0;   // ids differ
    size_t ties = 0;         // ... at an exact depth tie of the two ids (core/depth_tie.hpp)
    size_t colour_diffs = 0; // ids equal but colours differ
    std::string first;       // the first mismatch that is not a tie
};

// The depth of facet f at sample (i, j) as the z-buffer computes it (core fill over the block).
inline bool zbuffer_depth(const ProjectedScene& proj, int f, int W, int i, int j, double& z) {
    const int y0 = j / kRowBlock * kRowBlock;
    bool hit = false;
    fill(
        proj.facets[f], W, y0, y0 + kRowBlock,
        [&](int x, int y, double d, const Attr&) {
            if (x == i && y == j) z = d, hit = true;
        },
        false);
    return hit;
}

// Renders with the z-buffer and with `algo` and compares sample by sample; a disagreement is
// forgiven only at an exact depth tie (DepthTieRule on the projected scene both algorithms
// render). `name` names the algorithm in the first mismatch's description.
inline Comparison compare_with_zbuffer(const RenderContext& ctx, const SampleRenderer& algo, const char* name,
                                       int threads = 0) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    Stats st;
    const SampleImage z = render_zbuffer(ctx, st, threads);
    const SampleImage s = algo(ctx, st);
    const ProjectedScene proj = project_scene(ctx);
    const DepthTieRule rule(scene, proj);
    std::vector<int> index_of_id(size_t(scene.max_id() + 1), -1);
    for (size_t f = 0; f < scene.facets.size(); ++f) index_of_id[scene.facets[f].id] = int(f);
    Comparison c;
    c.samples = z.id.size();
    for (size_t k = 0; k < z.id.size(); ++k) {
        if (z.id[k] >= 0) ++c.covered;
        if (z.id[k] == s.id[k]) {
            if (z.color[k] != s.color[k]) ++c.colour_diffs;
            continue;
        }
        ++c.mismatches;
        const int i = int(k % cam.width), j = int(k / cam.width);
        const SampleTruth truth = rule.classify(i, j, z.id[k], s.id[k]);
        if (truth.tie()) ++c.ties;
        else if (c.first.empty()) {
            double za = 0, zb = 0;
            if (z.id[k] >= 0) zbuffer_depth(proj, index_of_id[z.id[k]], cam.width, i, j, za);
            if (s.id[k] >= 0) zbuffer_depth(proj, index_of_id[s.id[k]], cam.width, i, j, zb);
            std::ostringstream o;
            o.precision(17);
            o << "sample (" << i << ", " << j << "): zbuffer id " << z.id[k] << " z " << za << ", " << name << " id "
              << s.id[k] << " z " << zb << " (exact rule, a = zbuffer: " << truth.str() << ")";
            c.first = o.str();
        }
    }
    return c;
}

// The z-buffer against the scanline in `mode`.
inline Comparison compare(const Scene& scene, const Camera& cam, ScanlineMode mode,
                          ShadingMode shading = ShadingMode::flat, int threads = 0) {
    const RenderContext ctx(scene, cam, shading);
    return compare_with_zbuffer(
        ctx, [mode, threads](const RenderContext& c, Stats& st) { return render_scanline(c, st, mode, threads); }, "scanline",
        threads);
}

}  // namespace avis::scantest
