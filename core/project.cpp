// Sutherland & Hodgman 1974, "Reentrant polygon clipping", in homogeneous clip space (the
// course's "découpage"): a ring is clipped against each of the six planes of the view volume in
// turn. The intersection on an edge is computed from its endpoints in a canonical order, so an
// edge shared by two facets is cut at the same point for both.
#include "core/project.hpp"

#include "core/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace avis {

namespace {

// Signed distance-like value of a clip-space point to plane k (inside when >= 0).
inline double plane_value(const Vec4& c, int k) {
    switch (k) {
        case 0: return c.w + c.x;
        case 1: return c.w - c.x;
        case 2: return c.w + c.y;
        case 3: return c.w - c.y;
        case 4: return c.w + c.z;
        default: return c.w - c.z;
    }
}

inline bool before(const Vec4& a, const Vec4& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return a.w < b.w;
}

ClipVertex intersect(const ClipVertex& p, double dp, const ClipVertex& q, double dq) {
    // Canonical order: the same edge yields the same point whichever facet it belongs to.
    const bool swap = before(q.clip, p.clip);
    const ClipVertex& a = swap ? q : p;
    const ClipVertex& b = swap ? p : q;
    const double da = swap ? dq : dp, db = swap ? dp : dq;
    const double t = da / (da - db);
    ClipVertex r;
    r.clip = a.clip + (b.clip - a.clip) * t;
    r.attr = a.attr + (b.attr - a.attr) * t;
    return r;
}

}  // namespace

ClipRing clip_ring(const ClipRing& ring) {
    ClipRing in = ring, out;
    for (int k = 0; k < 6 && !in.empty(); ++k) {
        out.clear();
        const size_t n = in.size();
        for (size_t i = 0; i < n; ++i) {
            const ClipVertex& a = in[(i + n - 1) % n];
            const ClipVertex& b = in[i];
            const double da = plane_value(a.clip, k), db = plane_value(b.clip, k);
            const bool ia = da >= 0, ib = db >= 0;
            if (ia != ib) out.push_back(intersect(a, da, b, db));
            if (ib) out.push_back(b);
        }
        std::swap(in, out);
    }
    return in;
}

bool project_hull(const Camera& cam, const Vec3* w, size_t n, ProjectedHull& out) {
    thread_local ClipRing ring;
    ring.clear();
    for (size_t k = 0; k < n; ++k) ring.push_back({cam.clip(w[k]), Attr{}});
    const ClipRing c = clip_ring(ring);
    thread_local std::vector<Vec2> pts;
    pts.clear();
    out.v.clear();
    out.z0 = std::numeric_limits<double>::infinity();
    for (const ClipVertex& cv : c) {
        const Vec3 r = cam.raster(cv.clip);
        if (!std::isfinite(r.x) || !std::isfinite(r.y)) return false;
        pts.push_back({r.x, r.y});
        out.z0 = std::min(out.z0, r.z);
    }
    exact::convex_hull(pts, out.v);
    if (out.v.empty()) return false;
    out.x0 = out.y0 = std::numeric_limits<double>::infinity();
    out.x1 = out.y1 = -out.x0;
    for (const Vec2& q : out.v) {
        out.x0 = std::min(out.x0, q.x), out.x1 = std::max(out.x1, q.x);
        out.y0 = std::min(out.y0, q.y), out.y1 = std::max(out.y1, q.y);
    }
    return true;
}

void project_ring(const Camera& cam, const ClipRing& r, ScreenFacet& out) {
    // Fast path: a ring entirely inside the view volume needs no clipping (nor a copy).
    bool inside = true;
    for (const ClipVertex& v : r)
        for (int k = 0; k < 6 && inside; ++k) inside = plane_value(v.clip, k) >= 0;
    ClipRing cut;
    if (!inside) cut = clip_ring(r);
    const ClipRing& clipped = inside ? r : cut;
    if (clipped.size() < 3) return;
    ScreenRing s;
    s.reserve(clipped.size());
    for (const ClipVertex& v : clipped) {
        ScreenVertex sv;
        sv.p = cam.raster(v.clip);
        sv.inv_w = 1.0 / v.clip.w;
        sv.attr_w = v.attr * sv.inv_w;
        s.push_back(sv);
    }
    out.rings.push_back(std::move(s));
}

bool project_triangle(const Camera& cam, const Vec3* w, Vec3* out) {
    Vec4 c[3];
    for (int i = 0; i < 3; ++i) {
        c[i] = cam.clip(w[i]);
        for (int k = 0; k < 6; ++k)
            if (!(plane_value(c[i], k) >= 0)) return false;
    }
    for (int i = 0; i < 3; ++i) out[i] = cam.raster(c[i]);
    return true;
}

bool project_facet(const Camera& cam, const std::vector<ClipRing>& rings, int facet_index, int id, ScreenFacet& out) {
    out.facet = facet_index;
    out.id = id;
    out.rings.clear();
    out.rings.reserve(rings.size());
    for (const ClipRing& r : rings) project_ring(cam, r, out);
    return !out.rings.empty();
}

bool project_rings_xy(const Camera& cam, const std::vector<Ring3>& rings, std::vector<Ring2>& out) {
    thread_local ClipRing ring, cut;
    size_t k = 0;
    for (const Ring3& r : rings) {
        ring.resize(r.size());
        bool inside = true;
        for (size_t i = 0; i < r.size(); ++i) {
            ring[i].clip = cam.clip(r[i]);
            for (int p = 0; p < 6 && inside; ++p) inside = plane_value(ring[i].clip, p) >= 0;
        }
        if (!inside) cut = clip_ring(ring);
        const ClipRing& c = inside ? ring : cut;
        if (c.size() < 3) continue;
        if (out.size() <= k) out.emplace_back();
        Ring2& o = out[k++];
        o.resize(c.size());
        for (size_t i = 0; i < c.size(); ++i) {
            const Vec3 q = cam.raster(c[i].clip);
            o[i] = {q.x, q.y};
        }
    }
    out.resize(k);
    return k > 0;
}

bool depth_triple(const ScreenFacet& f, Vec3& p, Vec3& q, Vec3& r) {
    const ScreenVertex* first = nullptr;
    for (const ScreenRing& ring : f.rings)
        if (!ring.empty()) {
            first = &ring[0];
            break;
        }
    if (!first) return false;
    p = first->p;
    double best = -1;
    for (const ScreenRing& ring : f.rings)
        for (const ScreenVertex& v : ring) {
            const double dd = (v.p.x - p.x) * (v.p.x - p.x) + (v.p.y - p.y) * (v.p.y - p.y);
            if (dd > best) best = dd, q = v.p;
        }
    best = -1;
    for (const ScreenRing& ring : f.rings)
        for (const ScreenVertex& v : ring) {
            const double c = std::fabs((q.x - p.x) * (v.p.y - p.y) - (q.y - p.y) * (v.p.x - p.x));
            if (c > best) best = c, r = v.p;
        }
    return exact::orient2d({p.x, p.y}, {q.x, q.y}, {r.x, r.y}) != 0;
}

}  // namespace avis
