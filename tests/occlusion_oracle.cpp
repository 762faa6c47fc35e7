// The ray-cast occlusion oracle of the shadow tests: Appel's shadow ray (Appel 1968, "Some
// techniques for shading machine renderings of solids"), decided in exact rational arithmetic.
#include "occlusion_oracle.hpp"

#include "core/predicates.hpp"
#include "shadowvol/predicates.hpp"

#include <CGAL/Exact_rational.h>

#include <array>

namespace avis::shadow {
namespace {

using Q = CGAL::Exact_rational;
using Q3 = std::array<Q, 3>;

Q3 q3(const Vec3& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
Q3 sub(const Q3& a, const Q3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Q dot(const Q3& a, const Q3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Q3 cross(const Q3& a, const Q3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// 0: outside, 1: inside, 2: on the boundary; (x, y) against the facet's rings projected by
// dropping coordinate `axis`.
int point_in_rings(const Facet& f, int axis, const Q& x, const Q& y) {
    const int ax = axis == 0 ? 1 : 0, ay = axis == 2 ? 1 : 2;
    bool inside = false;
    for (const Ring3& r : f.rings)
        for (size_t i = 0, n = r.size(); i < n; ++i) {
            const Q ux(r[i][ax]), uy(r[i][ay]), vx(r[(i + 1) % n][ax]), vy(r[(i + 1) % n][ay]);
            // On the edge: collinear and inside its box.
            const Q o = (vx - ux) * (y - uy) - (vy - uy) * (x - ux);
            if (CGAL::sign(o) == CGAL::ZERO && CGAL::min(ux, vx) <= x && x <= CGAL::max(ux, vx) &&
                CGAL::min(uy, vy) <= y && y <= CGAL::max(uy, vy))
                return 2;
            if ((uy > y) != (vy > y)) {
                const Q cx = ux + (vx - ux) * (y - uy) / (vy - uy);
                if (x < cx) inside = !inside;
            }
        }
    return inside ? 1 : 0;
}

}  // namespace

Occlusion occlusion(const Scene& scene, const Light& light, const Vec3& p, int exclude) {
    const bool dir = light.kind == Light::Kind::directional;
    const HPoint hp = HPoint::finite(p);
    const HPoint hl = dir ? HPoint::at_infinity(light.position) : HPoint::finite(light.position);
    // The box of the segment (for a directional light: of the ray up to beyond the scene, with a
    // margin): facets whose boxes miss it cannot be crossed.
    Bounds reach;
    reach.add(p);
    const Bounds sb = scene.bounds();
    if (dir) {
        const double len = glm::length(light.position);
        const double far = 2 * (sb.diagonal() + glm::length(sb.center() - p)) + 1;
        reach.add(p + light.position * (far / len));
        const double m = 1e-6 * far;
        reach.lo -= Vec3(m);
        reach.hi += Vec3(m);
    } else {
        reach.add(light.position);
    }
    bool tie = false;
    for (size_t fi = 0; fi < scene.facets.size(); ++fi) {
        if (int(fi) == exclude) continue;
        const Facet& f = scene.facets[fi];
        Bounds fb;
        for (const Ring3& r : f.rings)
            for (const Vec3& v : r) fb.add(v);
        if (fb.hi.x < reach.lo.x || fb.lo.x > reach.hi.x || fb.hi.y < reach.lo.y || fb.lo.y > reach.hi.y ||
            fb.hi.z < reach.lo.z || fb.lo.z > reach.hi.z)
            continue;
        // Three non-collinear vertices span the facet's (exact) plane.
        const Vec3 *a = nullptr, *b = nullptr, *c = nullptr;
        for (const Ring3& r : f.rings)
            for (const Vec3& v : r) {
                if (!a) a = &v;
                else if (!b) { if (v != *a) b = &v; }
                else if (!c && !exact::collinear(*a, *b, v)) c = &v;
            }
        if (!c) continue;  // zero area: crosses nothing
        const HPoint A = HPoint::finite(*a), B = HPoint::finite(*b), C = HPoint::finite(*c);
        const int sp = orient(A, B, C, hp), sl = orient(A, B, C, hl);
        if (sp == sl && sp != 0) continue;  // both strictly on one side
        const Q3 n = cross(sub(q3(*b), q3(*a)), sub(q3(*c), q3(*a)));
        const Q3 P = q3(p);
        const Q3 d = dir ? q3(light.position) : sub(q3(light.position), P);
        const Q den = dot(n, d);
        if (CGAL::sign(den) == CGAL::ZERO) {  // the segment is parallel to the plane
            if (sp == 0) tie = true;          // and in it
            continue;
        }
        const Q t = dot(n, sub(q3(*a), P)) / den;
        if (t < 0 || (!dir && t > 1)) continue;
        const Q3 X = {P[0] + t * d[0], P[1] + t * d[1], P[2] + t * d[2]};
        const Q n0 = CGAL::abs(n[0]), n1 = CGAL::abs(n[1]), n2 = CGAL::abs(n[2]);
        const int axis = n0 >= n1 && n0 >= n2 ? 0 : (n1 >= n2 ? 1 : 2);
        const int ax = axis == 0 ? 1 : 0, ay = axis == 2 ? 1 : 2;
        const int in = point_in_rings(f, axis, X[ax], X[ay]);
        if (in == 0) continue;
        if (CGAL::sign(t) == CGAL::ZERO || (!dir && t == 1) || in == 2) {
            tie = true;  // an endpoint on the facet, or the segment through its boundary
            continue;
        }
        return Occlusion::shadow;
    }
    return tie ? Occlusion::tie : Occlusion::lit;
}

}  // namespace avis::shadow
