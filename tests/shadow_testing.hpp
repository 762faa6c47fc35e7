// Helpers of the shadow tests (with support.hpp's cameras and triangles): small scenes, the opaque
// winner and depth of every sample (a plain z-buffer over core's projection and fill), and the
// comparison of a Shadows' masks with the exact occlusion oracle at the visible points.
#pragma once

#include "core/camera.hpp"
#include "core/fill.hpp"
#include "core/samples.hpp"
#include "core/scene.hpp"
#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "occlusion_oracle.hpp"
#include "support.hpp"

#include <glm/glm.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace avis::test {

inline Facet quad(int id, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    Facet f;
    f.id = id;
    f.rings = {{a, b, c, d}};
    return f;
}

inline void add(Scene& sc, Facet f) {
    f.id = int(sc.facets.size());
    sc.facets.push_back(std::move(f));
}

// Appends `part` as one object (its facets keep their order; ids continue).
inline void add_object(Scene& sc, const Scene& part) {
    Object o;
    o.first_facet = sc.facets.size();
    o.facet_count = part.facets.size();
    for (const Facet& f : part.facets) add(sc, f);
    sc.objects.push_back(o);
}

// Appends the floor of the shadow scenes as its own object: the square [-r, r]^2 of the plane
// y = height, facing +y.
inline void add_floor(Scene& sc, double height = 0, double r = 3) {
    Scene floor;
    add(floor, quad(0, {-r, height, -r}, {-r, height, r}, {r, height, r}, {r, height, -r}));
    add_object(sc, floor);
}

// A closed axis-aligned box [lo, hi] of six outward quads; without its top face (+y) when `open`.
inline Scene box(Vec3 lo, Vec3 hi, bool open = false) {
    Scene s;
    const auto P = [&](int x, int y, int z) { return Vec3(x ? hi.x : lo.x, y ? hi.y : lo.y, z ? hi.z : lo.z); };
    add(s, quad(0, P(0, 0, 0), P(0, 0, 1), P(0, 1, 1), P(0, 1, 0)));  // -x
    add(s, quad(0, P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1)));  // +x
    add(s, quad(0, P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1)));  // -y
    if (!open) add(s, quad(0, P(0, 1, 0), P(0, 1, 1), P(1, 1, 1), P(1, 1, 0)));  // +y
    add(s, quad(0, P(0, 0, 0), P(0, 1, 0), P(1, 1, 0), P(1, 0, 0)));  // -z
    add(s, quad(0, P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1)));  // +z
    return s;
}

inline Light point_light(Vec3 p) {
    Light l;
    l.position = p;
    return l;
}
inline Light directional_light(Vec3 d) {
    Light l;
    l.kind = Light::Kind::directional;
    l.position = d;
    return l;
}

struct Visible {
    std::vector<int> winner;
    std::vector<double> depth;
};

// The nearest opaque facet and its ndc depth per sample (first facet wins at equal depth).
inline Visible visible(const RenderContext& sh) {
    const Camera& cam = sh.camera();
    Visible v;
    v.winner.assign(size_t(cam.width) * cam.height, -1);
    v.depth.assign(v.winner.size(), std::numeric_limits<double>::infinity());
    const ProjectedScene ps = project_scene(sh);
    for (int f : ps.opaque)
        fill(
            ps.facets[f], cam.width, 0, cam.height,
            [&](int i, int j, double z, const Attr&) {
                const size_t k = size_t(j) * cam.width + i;
                if (z < v.depth[k]) {
                    v.depth[k] = z;
                    v.winner[k] = f;
                }
            },
            false);
    return v;
}

// The world point of raster point (x, y) at ndc depth z.
inline Vec3 world_at(const Camera& cam, double x, double y, double z) {
    const Vec4 w = glm::inverse(cam.viewproj) * Vec4(2 * x / cam.width - 1, 1 - 2 * y / cam.height, z, 1);
    return Vec3(w) / w.w;
}

// True when the oracle's answer changes within `delta` of p (along the axes), or is a tie: a shadow
// boundary passes that close, so a rounded visible point may fall on either side.
inline bool near_boundary(const Scene& sc, const Light& l, const Vec3& p, int exclude, double delta) {
    using shadow::Occlusion;
    const Occlusion o = shadow::occlusion(sc, l, p, exclude);
    if (o == Occlusion::tie) return true;
    for (int a = 0; a < 3; ++a)
        for (double s : {-delta, delta}) {
            Vec3 q = p;
            q[a] += s;
            if (shadow::occlusion(sc, l, q, exclude) != o) return true;
        }
    return false;
}

struct OracleCompare {
    size_t samples = 0;    // covered samples x lights
    size_t shadowed = 0;   // of which the oracle puts in the shadow
    size_t differ = 0;     // where the mask and the oracle differ
    size_t near = 0;       // of those, within `delta` of a shadow boundary
};

// Calls fn(k, p, winner) for every covered sample k of `v`, p its visible point in world space.
template <class Fn>
void for_each_visible(const Camera& cam, const Visible& v, Fn&& fn) {
    for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i) {
            const size_t k = size_t(j) * cam.width + i;
            if (v.winner[k] >= 0) fn(k, world_at(cam, i + 0.5, j + 0.5, v.depth[k]), v.winner[k]);
        }
}

// Compares mask bit j of every covered sample with the oracle at the visible point.
inline OracleCompare compare_with_oracle(const RenderContext& sh, const Visible& v, const std::vector<uint32_t>& mask,
                                         double delta) {
    OracleCompare r;
    for_each_visible(sh.camera(), v, [&](size_t k, const Vec3& p, int winner) {
        for (size_t l = 0; l < sh.lights().size(); ++l) {
            ++r.samples;
            const auto o = shadow::occlusion(sh.scene(), sh.lights()[l], p, winner);
            const bool in = o == shadow::Occlusion::shadow;
            r.shadowed += in;
            const bool m = (mask[k] >> l) & 1u;
            if (m == in) continue;  // (a tie counts as lit)
            ++r.differ;
            if (near_boundary(sh.scene(), sh.lights()[l], p, winner, delta)) ++r.near;
        }
    });
    return r;
}

// The masks `s` gives the visible samples `v` of `sh`, classified with `threads` threads.
inline std::vector<uint32_t> masks_of(const Shadows& s, const RenderContext& sh, const Visible& v, Stats& st, int threads) {
    std::vector<uint32_t> mask;
    s.classify(sh, ProjectedScene{}, v.winner, v.depth, mask, st, threads);
    return mask;
}

// The masks of `s` at the visible samples of `sh` (visible(sh), two threads) against the oracle.
inline OracleCompare shadows_vs_oracle(const Shadows& s, const RenderContext& sh, Stats& st, double delta = 1e-6) {
    const Visible v = visible(sh);
    return compare_with_oracle(sh, v, masks_of(s, sh, v, st, 2), delta);
}

}  // namespace avis::test
