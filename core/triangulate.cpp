// Ear clipping with hole bridges. Meisters, "Polygons have ears", Amer. Math. Monthly 82 (1975);
// Eberly, "Triangulation by Ear Clipping" (Geometric Tools, 2002) for joining holes to the outer
// boundary. Decisions are exact orient2d on the double input; no epsilon anywhere.
#include "core/triangulate.hpp"

#include "core/predicates.hpp"

#include <algorithm>
#include <numeric>

namespace avis {
namespace {

// Orientation of a simple ring from its lowest-then-leftmost vertex: exact, unlike the sign of
// the floating-point area. +1 counter-clockwise, -1 clockwise, 0 degenerate.
int ring_orientation(const Ring2& r) {
    const size_t n = r.size();
    if (n < 3) return 0;
    size_t m = 0;
    for (size_t i = 1; i < n; ++i)
        if (r[i].y < r[m].y || (r[i].y == r[m].y && r[i].x < r[m].x)) m = i;
    // Skip neighbours equal to the extreme point (repeated vertices).
    size_t p = (m + n - 1) % n, q = (m + 1) % n;
    for (size_t k = 0; k < n && r[p] == r[m]; ++k) p = (p + n - 1) % n;
    for (size_t k = 0; k < n && r[q] == r[m]; ++k) q = (q + 1) % n;
    const int o = exact::orient2d(r[p], r[m], r[q]);
    if (o != 0) return o;
    // Collinear at the extreme vertex: fall back to the sign of the area.
    const double a = signed_area(r);
    return a > 0 ? 1 : a < 0 ? -1 : 0;
}

// Closed segments [a, b] and [c, d] intersect (touching counts).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const int o1 = exact::orient2d(a, b, c), o2 = exact::orient2d(a, b, d);
    const int o3 = exact::orient2d(c, d, a), o4 = exact::orient2d(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    auto on = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on segment pq, given collinear
        return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
               r.y <= std::max(p.y, q.y);
    };
    return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) ||
           (o4 == 0 && on(c, d, b));
}

// Direction v - p lies strictly inside the interior angle at p of a counter-clockwise boundary
// a -> p -> b (interior on the left).
bool in_cone(const Vec2& a, const Vec2& p, const Vec2& b, const Vec2& v) {
    const int l1 = exact::orient2d(a, p, v), l2 = exact::orient2d(p, b, v);
    if (exact::orient2d(a, p, b) >= 0) return l1 > 0 && l2 > 0;  // convex (or straight)
    return l1 > 0 || l2 > 0;                                       // reflex
}

struct Poly {
    const std::vector<Ring2>* rings;
    std::vector<VertexRef> v;  // the merged boundary, counter-clockwise
    const Vec2& at(size_t i) const { return (*rings)[size_t(v[i].ring)][size_t(v[i].index)]; }
    const Vec2& pt(const VertexRef& r) const { return (*rings)[size_t(r.ring)][size_t(r.index)]; }
};

// Does segment (m, p) cross any edge of `boundary` or of the holes not yet merged, other than
// at m or p themselves?
bool bridge_blocked(const Poly& poly, const std::vector<std::vector<VertexRef>>& holes, size_t first_hole,
                    const Vec2& m, const Vec2& p) {
    auto check = [&](const Vec2& a, const Vec2& b) {
        if (a == m || a == p || b == m || b == p) {
            // An edge sharing an endpoint blocks only if it runs along the bridge.
            const Vec2& other = (a == m || a == p) ? b : a;
            const Vec2& shared = (a == m || a == p) ? a : b;
            const Vec2& far = shared == m ? p : m;
            if (other == far) return false;
            return exact::orient2d(m, p, other) == 0 &&
                   glm::dot(other - shared, far - shared) > 0;  // collinear and pointing along it
        }
        return segments_meet(m, p, a, b);
    };
    const size_t n = poly.v.size();
    for (size_t i = 0; i < n; ++i)
        if (check(poly.at(i), poly.at((i + 1) % n))) return true;
    for (size_t h = first_hole; h < holes.size(); ++h) {
        const auto& r = holes[h];
        for (size_t i = 0; i < r.size(); ++i)
            if (check(poly.pt(r[i]), poly.pt(r[(i + 1) % r.size()]))) return true;
    }
    return false;
}

void merge_holes(Poly& poly, std::vector<std::vector<VertexRef>> holes) {
    // Holes by decreasing rightmost x, as in Eberly: each bridge then sees the boundary so far.
    auto rightmost = [&](const std::vector<VertexRef>& h) {
        size_t b = 0;
        for (size_t i = 1; i < h.size(); ++i) {
            const Vec2 &p = poly.pt(h[i]), &q = poly.pt(h[b]);
            if (p.x > q.x || (p.x == q.x && p.y < q.y)) b = i;
        }
        return b;
    };
    std::sort(holes.begin(), holes.end(), [&](const auto& a, const auto& b) {
        const Vec2 &pa = poly.pt(a[rightmost(a)]), &pb = poly.pt(b[rightmost(b)]);
        return pa.x > pb.x || (pa.x == pb.x && pa.y < pb.y);
    });
    for (size_t h = 0; h < holes.size(); ++h) {
        const std::vector<VertexRef>& hole = holes[h];
        const size_t mi = rightmost(hole);
        const Vec2& m = poly.pt(hole[mi]);
        const Vec2& ma = poly.pt(hole[(mi + hole.size() - 1) % hole.size()]);
        const Vec2& mb = poly.pt(hole[(mi + 1) % hole.size()]);
        // Candidates: boundary vertices by distance from m; the first one visible from m wins.
        const size_t n = poly.v.size();
        std::vector<size_t> order(n);
        std::iota(order.begin(), order.end(), size_t(0));
        std::vector<double> d2(n);
        for (size_t i = 0; i < n; ++i) {
            const Vec2 d = poly.at(i) - m;
            d2[i] = glm::dot(d, d);
        }
        std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d2[a] < d2[b]; });
        size_t best = n;
        for (size_t i : order) {
            const Vec2& p = poly.at(i);
            if (!in_cone(poly.at((i + n - 1) % n), p, poly.at((i + 1) % n), m)) continue;
            if (p != m && !in_cone(ma, m, mb, p)) continue;
            if (bridge_blocked(poly, holes, h + 1, m, p)) continue;
            // Edges of this hole (other than at m) must not cross the bridge either.
            bool blocked = false;
            for (size_t k = 0; k < hole.size() && !blocked; ++k) {
                const Vec2 &a = poly.pt(hole[k]), &b = poly.pt(hole[(k + 1) % hole.size()]);
                if (a == m || b == m) continue;
                blocked = segments_meet(m, p, a, b);
            }
            if (blocked) continue;
            best = i;
            break;
        }
        if (best == n) best = order.empty() ? 0 : order[0];  // degenerate input: nearest vertex
        // boundary[0..best], hole from m around back to m, boundary[best], rest.
        std::vector<VertexRef> merged;
        merged.reserve(n + hole.size() + 2);
        merged.insert(merged.end(), poly.v.begin(), poly.v.begin() + long(best) + 1);
        for (size_t k = 0; k <= hole.size(); ++k) merged.push_back(hole[(mi + k) % hole.size()]);
        merged.insert(merged.end(), poly.v.begin() + long(best), poly.v.end());
        poly.v = std::move(merged);
    }
}

bool inside_or_on(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p) {
    return exact::orient2d(a, b, p) >= 0 && exact::orient2d(b, c, p) >= 0 && exact::orient2d(c, a, p) >= 0;
}

}  // namespace

std::vector<VertexRef> bridge_holes(const std::vector<Ring2>& rings) {
    if (rings.empty() || rings[0].size() < 3) return {};
    Poly poly{&rings, {}};
    auto refs = [&](int ri, bool ccw) {
        std::vector<VertexRef> r;
        const int n = int(rings[size_t(ri)].size());
        for (int i = 0; i < n; ++i) r.push_back({ri, ccw ? i : n - 1 - i});
        return r;
    };
    poly.v = refs(0, ring_orientation(rings[0]) >= 0);
    std::vector<std::vector<VertexRef>> holes;
    for (size_t h = 1; h < rings.size(); ++h) {
        if (rings[h].size() < 3) continue;
        holes.push_back(refs(int(h), ring_orientation(rings[h]) < 0));  // holes clockwise
    }
    merge_holes(poly, std::move(holes));
    return poly.v;
}

std::vector<Ring2> project_face(const std::vector<Ring3>& rings) {
    if (rings.empty()) return {};
    const Vec3 nrm = newell_normal(rings[0]);  // the outer ring decides the plane and the winding
    const Vec3 a = glm::abs(nrm);
    const int k = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
    const bool flip = nrm[k] < 0;
    std::vector<Ring2> r2(rings.size());
    for (size_t r = 0; r < rings.size(); ++r)
        for (const Vec3& p : rings[r]) {
            const double u = p[(k + 1) % 3], v = p[(k + 2) % 3];
            r2[r].push_back(flip ? Vec2(v, u) : Vec2(u, v));
        }
    return r2;
}

std::vector<std::array<VertexRef, 3>> triangulate_2d(const std::vector<Ring2>& rings) {
    std::vector<std::array<VertexRef, 3>> out;
    Poly poly{&rings, bridge_holes(rings)};
    if (poly.v.size() < 3) return out;

    // Ear clipping on the merged boundary (a doubly linked list over poly.v).
    const size_t n = poly.v.size();
    std::vector<size_t> prev(n), next(n);
    for (size_t i = 0; i < n; ++i) {
        prev[i] = (i + n - 1) % n;
        next[i] = (i + 1) % n;
    }
    auto is_ear = [&](size_t i) {
        const Vec2 &a = poly.at(prev[i]), &b = poly.at(i), &c = poly.at(next[i]);
        if (exact::orient2d(a, b, c) <= 0) return false;
        for (size_t j = next[next[i]]; j != prev[i]; j = next[j]) {
            const Vec2& p = poly.at(j);
            if (p == a || p == b || p == c) continue;  // bridge duplicates
            if (inside_or_on(a, b, c, p)) return false;
        }
        return true;
    };
    size_t left = n, cur = 0;
    auto clip = [&](size_t i) {
        out.push_back({poly.v[prev[i]], poly.v[i], poly.v[next[i]]});
        next[prev[i]] = next[i];
        prev[next[i]] = prev[i];
        --left;
        cur = prev[i];
    };
    while (left > 3) {
        // One sweep looking for an ear; then for a collinear vertex (a zero-area ear); then, for
        // self-intersecting input, any convex vertex; else any vertex.
        size_t found = n;
        size_t i = cur;
        for (size_t k = 0; k < left; ++k, i = next[i])
            if (is_ear(i)) { found = i; break; }
        if (found == n) {
            i = cur;
            for (size_t k = 0; k < left; ++k, i = next[i])
                if (exact::orient2d(poly.at(prev[i]), poly.at(i), poly.at(next[i])) == 0) { found = i; break; }
        }
        if (found == n) {
            i = cur;
            for (size_t k = 0; k < left; ++k, i = next[i])
                if (exact::orient2d(poly.at(prev[i]), poly.at(i), poly.at(next[i])) > 0) { found = i; break; }
        }
        if (found == n) found = cur;
        clip(found);
    }
    if (left == 3) out.push_back({poly.v[prev[cur]], poly.v[cur], poly.v[next[cur]]});
    return out;
}

std::vector<std::array<VertexRef, 3>> triangulate_face(const std::vector<Ring3>& rings) {
    // Counter-clockwise in this projection is the face's winding seen from its normal.
    return triangulate_2d(project_face(rings));
}

}  // namespace avis
