#include "core/depth_tie.hpp"

#include "core/predicates.hpp"

#include <CGAL/Exact_rational.h>

#include <optional>

namespace avis {

namespace {

using Q = CGAL::Exact_rational;

// The exact ndc z at s of the plane through three vertices of f (core/project's depth_triple).
std::optional<Q> depth_at(const ScreenFacet& f, const Vec2& s) {
    Vec3 p0, p1, p2;
    if (!depth_triple(f, p0, p1, p2)) return std::nullopt;
    const Q ax = Q(p1.x) - Q(p0.x), ay = Q(p1.y) - Q(p0.y), az = Q(p1.z) - Q(p0.z);
    const Q bx = Q(p2.x) - Q(p0.x), by = Q(p2.y) - Q(p0.y), bz = Q(p2.z) - Q(p0.z);
    const Q nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    // n . (q - p0) = 0 with q = (s, z): z = p0.z - (nx (s.x - p0.x) + ny (s.y - p0.y)) / nz.
    return Q(p0.z) - (nx * (Q(s.x) - Q(p0.x)) + ny * (Q(s.y) - Q(p0.y))) / nz;
}

}  // namespace

std::string SampleTruth::str() const {
    if (a_covers && b_covers) return order == 0 ? "tie" : coplanar ? "coplanar tie" : order < 0 ? "a nearer" : "b nearer";
    if (a_covers) return "a only";
    if (b_covers) return "b only";
    return "neither";
}

bool DepthTieRule::covers(const ScreenFacet& f, const Vec2& s) {
    bool inside = false;
    for (const ScreenRing& r : f.rings) {
        const size_t n = r.size();
        for (size_t i = 0; i < n; ++i) {
            const Vec2 a(r[i].p), b(r[(i + 1) % n].p);
            const int o = exact::orient2d(a, b, s);
            if (o == 0 && std::min(a.x, b.x) <= s.x && s.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= s.y &&
                s.y <= std::max(a.y, b.y))
                return true;  // on the edge (or on a repeated vertex)
            // Crossing of the horizontal ray from s towards +x, half-open in y.
            if ((a.y > s.y) != (b.y > s.y)) {
                // The edge crosses the line y = s.y to the right of s when s is on its left side
                // walking upwards (y increasing).
                const bool up = b.y > a.y;
                if ((o > 0) == up) inside = !inside;
            }
        }
    }
    return inside;
}

bool DepthTieRule::compare_depth(const ScreenFacet& f, const ScreenFacet& g, const Vec2& s, int& order) {
    const auto zf = depth_at(f, s), zg = depth_at(g, s);
    if (!zf || !zg) return false;
    order = *zf < *zg ? -1 : *zf > *zg ? 1 : 0;
    return true;
}

bool DepthTieRule::coplanar(const Facet& f, const Facet& g) {
    if (f.rings.empty()) return false;
    const Ring3& r = f.rings[0];
    for (size_t i = 0; i < r.size(); ++i)
        for (size_t j = i + 1; j < r.size(); ++j)
            for (size_t k = j + 1; k < r.size(); ++k) {
                if (exact::collinear(r[i], r[j], r[k])) continue;
                for (const Ring3& gr : g.rings)
                    for (const Vec3& v : gr)
                        if (exact::orient3d(r[i], r[j], r[k], v) != 0) return false;
                return true;
            }
    return false;
}

DepthTieRule::DepthTieRule(const Scene& scene, const ProjectedScene& proj) : scene_(scene), proj_(proj) {
    for (const std::vector<int>* list : {&proj.opaque, &proj.transparent})
        for (int f : *list) {
            const int id = proj.facets[f].id;
            if (id < 0) continue;
            if (size_t(id) >= by_id_.size()) by_id_.resize(size_t(id) + 1);
            by_id_[id].push_back(f);
        }
}

SampleTruth DepthTieRule::classify(int x, int y, int id_a, int id_b) const {
    const Vec2 s(x + 0.5, y + 0.5);
    // The covering facets of each id; depth order decided between every pair, nearest kept.
    auto covering = [&](int id) {
        std::vector<int> out;
        if (id < 0 || size_t(id) >= by_id_.size()) return out;
        for (int f : by_id_[id])
            if (covers(proj_.facets[f], s)) out.push_back(f);
        return out;
    };
    const std::vector<int> fa = covering(id_a), fb = covering(id_b);
    SampleTruth t;
    t.a_covers = !fa.empty();
    t.b_covers = !fb.empty();
    if (!t.a_covers || !t.b_covers) return t;
    // The nearest piece of each id (pieces of one id are disjoint but may share an edge at s).
    auto nearest = [&](const std::vector<int>& fs) {
        int best = -1;
        for (int f : fs) {
            int o = 0;
            if (best < 0) {
                if (depth_at(proj_.facets[f], s)) best = f;
            } else if (compare_depth(proj_.facets[f], proj_.facets[best], s, o) && o < 0) {
                best = f;
            }
        }
        return best;
    };
    const int na = nearest(fa), nb = nearest(fb);
    if (na < 0 || nb < 0) {  // a covering facet without area: only an edge sample of a sliver
        t.a_covers = na >= 0;
        t.b_covers = nb >= 0;
        return t;
    }
    compare_depth(proj_.facets[na], proj_.facets[nb], s, t.order);
    if (t.order != 0) t.coplanar = coplanar(scene_.facets[proj_.facets[na].facet], scene_.facets[proj_.facets[nb].facet]);
    return t;
}

}  // namespace avis
