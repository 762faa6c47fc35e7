// Test support for the scanline shadow counter and the exact shadow split: small scenes (a ground
// quad and occluders under a point light) with hand-made shadow volumes (each occluder: its facet
// as cap and one quad per edge through the light, extruded away from it), a minimal Shadows
// implementation over them (the generic counter with core fill, a constant C0), a ray-cast
// occlusion oracle, and an exact rational oracle of the shadowed area of each pixel.
#pragma once

#include "core/predicates.hpp"
#include "core/fill.hpp"
#include "core/generators.hpp"
#include "core/render.hpp"
#include "core/samples.hpp"
#include "core/scene.hpp"
#include "core/shading.hpp"
#include "core/shadow.hpp"
#include "core/exact/visible_map.hpp"
#include "oracle.hpp"
#include <CGAL/Exact_rational.h>
#include "shadowvol/exact_split.hpp"

#include <map>
#include <vector>

namespace avis::shadowtest {

// Segment p q strictly crosses triangle t (exact: interiors meet at one point).
inline bool crosses(const Vec3& p, const Vec3& q, const Ring3& t) {
    const int sp = exact::orient3d(t[0], t[1], t[2], p), sq = exact::orient3d(t[0], t[1], t[2], q);
    if (sp == 0 || sq == 0 || sp == sq) return false;
    const int a = exact::orient3d(p, q, t[0], t[1]), b = exact::orient3d(p, q, t[1], t[2]),
              c = exact::orient3d(p, q, t[2], t[0]);
    return a != 0 && a == b && b == c;
}

struct World {
    Scene scene;
    std::vector<int> occluders;  // facet indices casting shadows (triangles)
    Vec3 light;
};

// Dyadic coordinates throughout, so that the extrusion below is exact and the quads exactly planar.
inline World two_occluders() {
    World w;
    auto add = [&](int id, Ring3 r) {
        Facet f;
        f.id = id;
        f.rings = {r};
        w.scene.facets.push_back(f);
    };
    add(0, {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}});  // the ground
    add(1, {{-1, -0.75, 1}, {0.25, -0.5, 1.25}, {-0.5, 0.5, 1}});
    add(2, {{0.25, 0, 0.5}, {1.25, 0.25, 0.75}, {0.5, 1, 0.625}});
    w.occluders = {1, 2};
    w.light = {0.25, 0.125, 4};
    Light l;
    l.position = w.light;
    w.scene.lights = {l};
    return w;
}

// Shadow polygons of light 0 for each occluder: its cap and one quad per edge, extruded by 4 times
// the distance from the light (exact on these dyadic inputs). Signs: +1 when the eye is outside
// the volume across the polygon's plane (exact orient3d), volume `k` = k-th occluder.
// The side of plane (a, b, c) the eye of `cam` is on (orient3d's sign; for a parallel camera the
// eye at infinity along to_eye: the sign of det(b - a, c - a, d), in exact rationals).
inline int eye_side(const Camera& cam, const Vec3& a, const Vec3& b, const Vec3& c) {
    if (!cam.ortho()) return exact::orient3d(a, b, c, cam.eye);
    using Q = CGAL::Exact_rational;
    const Vec3 d = cam.to_eye(a);
    const Q ux = Q(b.x) - Q(a.x), uy = Q(b.y) - Q(a.y), uz = Q(b.z) - Q(a.z);
    const Q vx = Q(c.x) - Q(a.x), vy = Q(c.y) - Q(a.y), vz = Q(c.z) - Q(a.z);
    const Q det = (uy * vz - uz * vy) * Q(d.x) + (uz * vx - ux * vz) * Q(d.y) + (ux * vy - uy * vx) * Q(d.z);
    return CGAL::sign(det);
}

inline std::vector<ShadowPolygon> hand_polygons(const World& w, const Camera& cam) {
    std::vector<ShadowPolygon> out;
    for (size_t k = 0; k < w.occluders.size(); ++k) {
        const int f = w.occluders[k];
        const Ring3& t = w.scene.facets[f].rings[0];
        const Vec3 L = w.light;
        Vec3 c = (t[0] + t[1] + t[2]) * (1.0 / 3);
        const Vec3 inside = c + (c - L) * 0.5;  // a point of the volume
        auto push = [&](Ring3 r) {
            ShadowPolygon p;
            p.light = 0;
            p.volume = int(k);
            p.caster = f;
            const int se = eye_side(cam, r[0], r[1], r[2]), si = exact::orient3d(r[0], r[1], r[2], inside);
            p.sign = se == 0 ? 0 : se != si ? 1 : -1;
            p.ring = std::move(r);
            out.push_back(std::move(p));
        };
        push(t);
        for (int e = 0; e < 3; ++e) {
            const Vec3 a = t[e], b = t[(e + 1) % 3];
            push({a, b, b + (b - L) * 4.0, a + (a - L) * 4.0});
        }
    }
    return out;
}

// Volumes containing point p: the occluders the segment p -> light crosses.
inline int volumes_containing(const World& w, const Vec3& p) {
    int n = 0;
    for (int f : w.occluders) n += crosses(p, w.light, w.scene.facets[f].rings[0]);
    return n;
}

// The ray-cast occlusion oracle: the segment from world point p (on facet `on`) to the light
// crosses an occluder other than `on`.
inline bool occluded(const World& w, const Vec3& p, int on) {
    for (int f : w.occluders)
        if (f != on && crosses(p, w.light, w.scene.facets[f].rings[0])) return true;
    return false;
}

// A Shadows over given polygons with C0 constant per light. classify() is the generic counter:
// every polygon rasterized with core's clip/project/fill over the same row blocks as the
// renderers, its sign added where it is strictly in front of the visible depth, except on its caster.
class TestShadows final : public Shadows {
public:
    TestShadows(const Camera& cam, std::vector<ShadowPolygon> polys, std::vector<int> c0)
        : cam_(cam), polys_(std::move(polys)), c0_(std::move(c0)) {}
    ShadowMethod method() const override { return ShadowMethod::volume; }
    void classify(const RenderContext&, const ProjectedScene&, const std::vector<int>& winner, const std::vector<double>& depth,
                  std::vector<uint32_t>& mask, Stats&, int threads) const override {
        const int W = cam_.width, H = cam_.height;
        std::vector<int> count(c0_.size() * winner.size(), 0);
        parallel_rows(H, threads, [&](int y0, int y1) {
            for (const ShadowPolygon& p : polys_) {
                if (p.sign == 0) continue;
                std::vector<ClipRing> rings(1);
                for (const Vec3& v : p.ring) rings[0].push_back({cam_.clip(v), Attr{}});
                ScreenFacet sf;
                if (!project_facet(cam_, rings, 0, -1, sf)) continue;
                fill(
                    sf, W, y0, y1,
                    [&](int i, int j, double z, const Attr&) {
                        const size_t k = size_t(j) * W + i;
                        if (winner[k] < 0 || winner[k] == p.caster) return;
                        if (z < depth[k]) count[p.light * winner.size() + k] += p.sign;
                    },
                    false);
            }
        });
        mask.assign(winner.size(), 0);
        for (size_t k = 0; k < winner.size(); ++k)
            for (size_t l = 0; l < c0_.size(); ++l)
                if (winner[k] >= 0 && c0_[l] + count[l * winner.size() + k] > 0) mask[k] |= 1u << l;
    }
    VisibleMap split(const VisibleMap& map, const RenderContext& ctx, Stats& stats, int threads = 0) const override {
        return split_by_shadow_polygons(map, ctx, *this, stats, threads);
    }
    const std::vector<ShadowPolygon>& polygons() const override { return polys_; }
    int start_count(int light, double, double) const override { return c0_[light]; }

private:
    const Camera& cam_;
    std::vector<ShadowPolygon> polys_;
    std::vector<int> c0_;
};

// The exact shadowed area (light 0) of each pixel, in rational arithmetic on the projected
// doubles (x, y, ndc z), independent of the split (oracle::shadowed_area): the projected opaque
// facets and the projected shadow polygons of light 0.
inline std::vector<double> shadowed_area(const RenderContext& ctx, const std::vector<ShadowPolygon>& polys, int c0) {
    const Camera& cam = ctx.camera();
    const ProjectedScene proj = project_scene(ctx);
    std::vector<ScreenFacet> facets;
    for (int f : proj.opaque) facets.push_back(proj.facets[f]);
    std::vector<ScreenFacet> shadow;
    std::vector<int> caster, sign;
    for (const ShadowPolygon& p : polys) {
        if (p.sign == 0 || p.light != 0) continue;
        std::vector<ClipRing> rings(1);
        for (const Vec3& v : p.ring) rings[0].push_back({cam.clip(v), Attr{}});
        ScreenFacet sf;
        if (!project_facet(cam, rings, 0, -1, sf)) continue;
        shadow.push_back(sf);
        caster.push_back(p.caster);
        sign.push_back(p.sign);
    }
    return oracle::shadowed_area(facets, shadow, caster, sign, c0, cam.width, cam.height);
}

// Shadowed area (light 0) per pixel of a split map, and covered area per pixel and facet.
inline std::vector<double> shadowed_area(const VisibleMap& m) {
    std::vector<double> out(m.pixel_count(), 0.0);
    for (size_t p = 0; p < m.pixel_count(); ++p)
        for (uint32_t r = m.begin(p); r < m.end(p); ++r)
            if (m.regions[r].facet >= 0 && (m.regions[r].shadow & 1u)) out[p] += m.area(p, m.regions[r]);
    return out;
}
inline std::map<std::pair<size_t, int>, double> facet_area(const VisibleMap& m) {
    std::map<std::pair<size_t, int>, double> out;
    for (size_t p = 0; p < m.pixel_count(); ++p)
        for (uint32_t r = m.begin(p); r < m.end(p); ++r) out[{p, m.regions[r].facet}] += m.area(p, m.regions[r]);
    return out;
}

}  // namespace avis::shadowtest
