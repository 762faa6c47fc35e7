// The exact path of the course's shadow-volume counter ("OMBRES PORTEES", volumes d'ombre: C
// initialised with the volumes containing the observer, +1 per visible shadow polygon, -1 per
// hidden one between the observer and P; P in the shadow when C > 0), evaluated not per sample
// but per region of the VisibleMap (exact_split.hpp): the counter is constant on each convex
// piece cut out of a region by the projected shadow polygons in front of the region's facet.
//
// Pipeline, per camera:
//   1. every shadow polygon (sign != 0) is clipped by the view volume and projected (core's
//      clip_ring and Camera::raster); its screen box is binned into tiles of kTile pixels (a tile
//      is skipped when one edge line of the polygon has the tile's four corners strictly outside,
//      by exact orient2d);
//   2. per region of facet F, the polygons of its tile whose box meets the region's, other than
//      those cast by F itself, are clipped by F's plane to the eye's side: exact orient3d of each
//      polygon vertex against three input points of F (all on the eye's side: the projection of
//      step 1 is used as is; none: dropped); the clipped part is then projected like step 1
//      (cached per facet and polygon);
//   3. the region (as it is, should a producer's rounding have left it a reflex vertex: the cuts
//      keep the area of any ring) is split by the edge lines of each projected part in
//      turn (exact orient2d on the doubles; a vertex built on a line is known to be on it, so a
//      line shared by two polygons cuts once); the part inside adds the polygon's sign to its
//      light's count. Twin
//      polygons (same vertices, opposite signs: the quad of an edge shared by two per-facet
//      volumes) cancel and are skipped, except on the facet that casts one of them;
//   4. each piece gets C_j = start_count(j, interior point) + its count; bit j when C_j > 0. A
//      region whose pieces all have one mask is kept whole.
// Constructed points (F-plane crossings, clip-space cuts, region cuts) are rounded doubles; the
// decisions made on them are exact, and the pieces of a region partition it (a cut vertex is
// shared by both sides), so lit + shadowed = region area up to the rounding of the areas.
#include "shadowvol/exact_split.hpp"

#include "core/predicates.hpp"
#include "core/project.hpp"
#include "core/render.hpp"

#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

namespace avis {

namespace {

constexpr int kTile = 8;

struct Vtx {
    Vec2 p;
    int tag;  // line of the edge from this vertex to the next; < 0: none shared with a polygon
};

// A projected convex polygon: counter-clockwise in the sense of orient2d > 0 inside.
struct ScreenPoly {
    std::vector<Vec2> v;
    double x0, y0, x1, y1;
    double z0 = 0;  // smallest ndc depth of the projected vertices (a filter only)
};

inline int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
    // Shewchuk's static filter, exact fallback (core/predicates.hpp) when uncertain.
    const double l = (a.x - c.x) * (b.y - c.y), r = (a.y - c.y) * (b.x - c.x);
    const double det = l - r, sum = std::fabs(l) + std::fabs(r);
    const double bound = 3.3306690738754716e-16 * sum;
    if (sum > 1e-280) {
        if (det > bound) return 1;
        if (-det > bound) return -1;
    }
    return exact::orient2d(a, b, c);
}

// Clips world ring `w` by the view volume and projects it; false when nothing (of positive area)
// is left. The result is the convex hull of the projected vertices (Andrew's monotone chain with
// exact orient2d), counter-clockwise with orient2d > 0 inside: rounding can leave a projected
// convex polygon with a reflex spike (a crossing one ulp from a vertex), whose edge line would cut
// at a random angle; the hull's edges are supporting lines, and it differs from the polygon by
// rounding only.
bool project_ring(const Camera& cam, const std::vector<Vec3>& w, ScreenPoly& out) {
    ClipRing ring;
    ring.reserve(w.size());
    for (const Vec3& p : w) ring.push_back({cam.clip(p), Attr{}});
    const ClipRing c = clip_ring(ring);
    thread_local std::vector<Vec2> pts;
    pts.clear();
    out.z0 = std::numeric_limits<double>::infinity();
    for (const ClipVertex& cv : c) {
        const Vec3 r = cam.raster(cv.clip);
        if (!std::isfinite(r.x) || !std::isfinite(r.y)) return false;
        pts.push_back({r.x, r.y});
        out.z0 = std::min(out.z0, r.z);
    }
    std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    out.v.clear();
    if (pts.size() < 3) return false;
    // Lower then upper chain; a point is kept only at a strict left turn.
    std::vector<Vec2>& h = out.v;
    h.resize(2 * pts.size());
    size_t k = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && orient(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, lo = k + 1; i-- > 0;) {
        while (k >= lo && orient(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    h.resize(k - 1);
    if (h.size() < 3) return false;
    out.x0 = out.y0 = std::numeric_limits<double>::infinity();
    out.x1 = out.y1 = -out.x0;
    for (const Vec2& q : out.v) {
        out.x0 = std::min(out.x0, q.x), out.x1 = std::max(out.x1, q.x);
        out.y0 = std::min(out.y0, q.y), out.y1 = std::max(out.y1, q.y);
    }
    return true;
}

// Three input points of a facet's plane and the side of it the eye is on.
struct FacetPlane {
    double z1 = std::numeric_limits<double>::infinity();  // largest ndc depth of the projected facet
    Vec3 a, b, c;
    int eye = 0;  // sign of orient3d(a, b, c, eye side); 0: the eye is in the plane (or no plane)
    Vec3 n;       // (b - a) x (c - a) in doubles: only to place the crossings, never to decide
};

FacetPlane facet_plane(const Facet& f, const Camera& cam) {
    FacetPlane fp;
    if (f.rings.empty() || f.rings[0].size() < 3) return fp;
    const Ring3& r = f.rings[0];
    fp.a = r[0];
    size_t kb = 1;
    while (kb < r.size() && r[kb] == fp.a) ++kb;
    if (kb == r.size()) return fp;
    fp.b = r[kb];
    size_t kc = kb + 1;
    while (kc < r.size() && exact::collinear(fp.a, fp.b, r[kc])) ++kc;
    if (kc == r.size()) return fp;
    fp.c = r[kc];
    fp.n = glm::cross(fp.b - fp.a, fp.c - fp.a);
    if (!cam.ortho()) {
        fp.eye = exact::orient3d(fp.a, fp.b, fp.c, cam.eye);
    } else {
        // The eye at infinity along d: the sign of det(b - a, c - a, d), exactly (the same sign
        // as orient3d(a, b, c, a + t d) for large t).
        using Q = CGAL::Exact_rational;
        const Vec3 d = cam.to_eye(fp.a);
        const Q ux = Q(fp.b.x) - Q(fp.a.x), uy = Q(fp.b.y) - Q(fp.a.y), uz = Q(fp.b.z) - Q(fp.a.z);
        const Q vx = Q(fp.c.x) - Q(fp.a.x), vy = Q(fp.c.y) - Q(fp.a.y), vz = Q(fp.c.z) - Q(fp.a.z);
        const Q det = (uy * vz - uz * vy) * Q(d.x) + (uz * vx - ux * vz) * Q(d.y) + (ux * vy - uy * vx) * Q(d.z);
        // orient3d(a, b, c, p) = sign det(b - a, c - a, p - a) (CGAL::orientation).
        fp.eye = CGAL::sign(det);
    }
    return fp;
}

inline bool less_pt(const Vec3& a, const Vec3& b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

// The part of world polygon `w` strictly on the eye's side of F's plane (its closure), into `out`.
// Returns 1 when all of it is there (out untouched), 0 when none, 2 when clipped.
int clip_by_plane(const FacetPlane& fp, const std::vector<Vec3>& w, std::vector<Vec3>& out) {
    thread_local std::vector<int> s;
    const size_t n = w.size();
    s.resize(n);
    bool pos = false, neg = false;
    for (size_t k = 0; k < n; ++k) {
        s[k] = exact::orient3d(fp.a, fp.b, fp.c, w[k]) * fp.eye;
        pos |= s[k] > 0;
        neg |= s[k] < 0;
    }
    if (!pos) return 0;
    if (!neg) return 1;
    out.clear();
    for (size_t k = 0; k < n; ++k) {
        const size_t kn = k + 1 == n ? 0 : k + 1;
        if (s[k] >= 0) out.push_back(w[k]);
        if ((s[k] > 0 && s[kn] < 0) || (s[k] < 0 && s[kn] > 0)) {
            // The crossing, from the edge's canonical end, so that both polygons sharing the edge
            // get the same point.
            const Vec3& p = less_pt(w[k], w[kn]) ? w[k] : w[kn];
            const Vec3& q = less_pt(w[k], w[kn]) ? w[kn] : w[k];
            const double dp = glm::dot(fp.n, p - fp.a), dq = glm::dot(fp.n, q - fp.a);
            double t = dp / (dp - dq);
            if (!(t >= 0)) t = 0;
            if (t > 1) t = 1;
            out.push_back(p + (q - p) * t);
        }
    }
    return 2;
}

// Per-region line registry: a polygon edge line by its canonical endpoints, so that two polygons
// sharing an edge share the tag.
struct Lines {
    std::vector<std::array<Vec2, 2>> v;
    int get(const Vec2& p, const Vec2& q) {
        const bool pq = p.x < q.x || (p.x == q.x && p.y < q.y);
        const Vec2& a = pq ? p : q;
        const Vec2& b = pq ? q : p;
        for (size_t k = 0; k < v.size(); ++k)
            if (v[k][0] == a && v[k][1] == b) return int(k);
        v.push_back({a, b});
        return int(v.size()) - 1;
    }
};

// Splits convex piece `v` by the directed line (a, b) of tag l: `in` gets the part with
// orient > 0, `out` the rest. 1: all in, 2: all out (in, out untouched), 3: cut.
int split(const std::vector<Vtx>& v, int l, const Vec2& a, const Vec2& b, std::vector<Vtx>& in,
          std::vector<Vtx>& out) {
    thread_local std::vector<int> s;
    const size_t n = v.size();
    s.resize(n);
    bool pos = false, neg = false;
    for (size_t k = 0; k < n; ++k) {
        const size_t kp = k == 0 ? n - 1 : k - 1;
        s[k] = (v[k].tag == l || v[kp].tag == l) ? 0 : orient(a, b, v[k].p);
        pos |= s[k] > 0;
        neg |= s[k] < 0;
    }
    if (!neg) return 1;
    if (!pos) return 2;
    in.clear();
    out.clear();
    for (size_t k = 0; k < n; ++k) {
        const size_t kn = k + 1 == n ? 0 : k + 1;
        const int sk = s[k], sn = s[kn];
        const Vtx& p = v[k];
        if ((sk > 0 && sn < 0) || (sk < 0 && sn > 0)) {
            // The crossing of segment p q with the line, clamped to the segment's box.
            const Vec2& q = v[kn].p;
            const Vec2 d = b - a;
            const double dp = d.x * (p.p.y - a.y) - d.y * (p.p.x - a.x);
            const double dq = d.x * (q.y - a.y) - d.y * (q.x - a.x);
            // The signs are exact, dp and dq rounded: a non-finite or out-of-range t is clamped.
            double t = dp / (dp - dq);
            if (!(t >= 0)) t = 0;
            if (t > 1) t = 1;
            Vec2 x = p.p + (q - p.p) * t;
            x.x = std::clamp(x.x, std::min(p.p.x, q.x), std::max(p.p.x, q.x));
            x.y = std::clamp(x.y, std::min(p.p.y, q.y), std::max(p.p.y, q.y));
            if (sk > 0) {
                in.push_back(p);
                in.push_back({x, l});
                out.push_back({x, p.tag});
            } else {
                out.push_back(p);
                out.push_back({x, l});
                in.push_back({x, p.tag});
            }
        } else if (sk > 0) {
            in.push_back(p);
        } else if (sk < 0) {
            out.push_back(p);
        } else {  // on the line
            in.push_back({p.p, sn < 0 ? l : p.tag});
            out.push_back({p.p, sn > 0 ? l : p.tag});
        }
    }
    if (in.size() < 3) in.clear();
    if (out.size() < 3) out.clear();
    return 3;
}

struct Piece {
    std::vector<Vtx> v;
    std::array<int, kMaxShadowLights> count{};
};

Vec2 interior_point(const std::vector<Vtx>& v) {
    // The vertex mean of a convex polygon is inside it (up to rounding, for a non-degenerate one).
    Vec2 o = v[0].p, s(0);
    for (const Vtx& q : v) s += q.p - o;
    return o + s * (1.0 / double(v.size()));
}

struct SplitStats {
    size_t candidates = 0, clipped = 0, regions_split = 0, pieces = 0, shadowed_regions = 0, nonconvex = 0;
    size_t culled_outside = 0, covering = 0;
    void add(const SplitStats& o) {
        culled_outside += o.culled_outside, covering += o.covering;
        nonconvex += o.nonconvex;
        candidates += o.candidates, clipped += o.clipped, regions_split += o.regions_split;
        pieces += o.pieces, shadowed_regions += o.shadowed_regions;
    }
};

struct BlockOut {
    std::vector<uint32_t> per_pixel;  // region count per pixel of the block
    std::vector<VisibleRegion> regions;
    std::vector<Vec2> points;
    SplitStats st;
};

}  // namespace

VisibleMap split_by_shadow_polygons(const VisibleMap& map, const Shader& shader, const Shadows& shadows, Stats& stats,
                                    int threads) {
    const auto t0 = std::chrono::steady_clock::now();
    const Camera& cam = shader.camera();
    const Scene& scene = shader.scene();
    const std::vector<ShadowPolygon>& polys = shadows.polygons();
    const int L = int(std::min<size_t>(shader.lights().size(), kMaxShadowLights));
    const int W = map.width, H = map.height;

    // 1. Projections and tiles.
    std::vector<ScreenPoly> screen(polys.size());
    std::vector<char> in_view(polys.size(), 0);
    parallel_rows(int(polys.size()), threads, [&](int a, int b) {
        for (int k = a; k < b; ++k) {
            const ShadowPolygon& p = polys[k];
            if (p.sign == 0 || p.light < 0 || p.light >= L || p.ring.size() < 3) continue;
            in_view[k] = project_ring(cam, p.ring, screen[k]);
        }
    });
    // Twins: two polygons of one light with the same vertices and opposite signs (the quad of an
    // edge shared by two facets' volumes) cancel wherever both count, i.e. on every facet but
    // their casters; there only the twin not cast by the facet counts.
    std::vector<int> twin(polys.size(), -1);
    {
        std::map<std::vector<double>, std::vector<int>> by_points;
        for (size_t k = 0; k < polys.size(); ++k) {
            if (!in_view[k]) continue;
            std::vector<Vec3> v = polys[k].ring;
            std::sort(v.begin(), v.end(), less_pt);
            std::vector<double> key{double(polys[k].light)};
            for (const Vec3& q : v) key.insert(key.end(), {q.x, q.y, q.z});
            by_points[key].push_back(int(k));
        }
        for (auto& [key, list] : by_points)
            for (size_t a = 0; a < list.size(); ++a)
                for (size_t b = a + 1; b < list.size() && twin[list[a]] < 0; ++b)
                    if (twin[list[b]] < 0 && polys[list[a]].sign == -polys[list[b]].sign) {
                        twin[list[a]] = list[b];
                        twin[list[b]] = list[a];
                    }
    }
    size_t twins = 0;
    for (int t : twin) twins += t >= 0;
    const int tx = (W + kTile - 1) / kTile, ty = (H + kTile - 1) / kTile;
    std::vector<std::vector<int>> tiles(size_t(tx) * ty);
    size_t projected = 0;
    for (size_t k = 0; k < polys.size(); ++k) {
        if (!in_view[k]) continue;
        const ScreenPoly& s = screen[k];
        const int i0 = std::max(0, int(std::floor(s.x0 / kTile))), i1 = std::min(tx - 1, int(std::floor(s.x1 / kTile)));
        const int j0 = std::max(0, int(std::floor(s.y0 / kTile))), j1 = std::min(ty - 1, int(std::floor(s.y1 / kTile)));
        if (i0 > i1 || j0 > j1) continue;
        ++projected;
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const Vec2 c[4] = {{double(i * kTile), double(j * kTile)},
                                   {double((i + 1) * kTile), double(j * kTile)},
                                   {double(i * kTile), double((j + 1) * kTile)},
                                   {double((i + 1) * kTile), double((j + 1) * kTile)}};
                bool outside = false;
                for (size_t e = 0; e < s.v.size() && !outside; ++e) {
                    const Vec2& a = s.v[e];
                    const Vec2& b = s.v[e + 1 == s.v.size() ? 0 : e + 1];
                    outside = orient(a, b, c[0]) < 0 && orient(a, b, c[1]) < 0 && orient(a, b, c[2]) < 0 &&
                              orient(a, b, c[3]) < 0;
                }
                if (!outside) tiles[size_t(j) * tx + i].push_back(int(k));
            }
    }

    // 2-4. Regions, by blocks of rows (fixed, so the output does not depend on `threads`).
    const int nblocks = (H + kRowBlock - 1) / kRowBlock;
    std::vector<BlockOut> blocks(nblocks);
    std::vector<FacetPlane> planes(scene.facets.size());
    std::vector<char> plane_done(scene.facets.size(), 0);
    {
        // Planes of the facets seen, once.
        for (const VisibleRegion& r : map.regions)
            if (r.facet >= 0 && !plane_done[r.facet]) plane_done[r.facet] = 1;
        parallel_rows(int(scene.facets.size()), threads, [&](int a, int b) {
            for (int f = a; f < b; ++f)
                if (plane_done[f]) {
                    planes[f] = facet_plane(scene.facets[f], cam);
                    ScreenFacet sf;
                    if (shader.project(f, sf)) {
                        double z1 = -std::numeric_limits<double>::infinity();
                        for (const ScreenRing& r : sf.rings)
                            for (const ScreenVertex& v : r) z1 = std::max(z1, v.p.z);
                        planes[f].z1 = z1;
                    }
                }
        });
    }
    parallel_rows(H, threads, [&](int y0, int y1) {
        BlockOut& out = blocks[y0 / kRowBlock];
        out.per_pixel.assign(size_t(y1 - y0) * W, 0);
        // (facet, polygon) -> index into parts (-1: nothing in front), for this block.
        std::unordered_map<uint64_t, int> cache;
        std::vector<ScreenPoly> parts;
        std::vector<Vec3> clipped;
        std::vector<int> cand;
        std::vector<Piece> pieces, next;
        std::vector<Vtx> in, outside;
        Lines lines;
        Ring2 ring;
        const auto part_of = [&](int f, int k) -> const ScreenPoly* {
            const uint64_t key = (uint64_t(uint32_t(f)) << 32) | uint32_t(k);
            auto it = cache.find(key);
            if (it == cache.end()) {
                int idx = -1;
                const FacetPlane& fp = planes[f];
                const int c = fp.eye == 0 ? 0 : clip_by_plane(fp, polys[k].ring, clipped);
                if (c == 1) {
                    idx = -2;  // all of it: the projection of step 1
                } else if (c == 2) {
                    ++out.st.clipped;
                    ScreenPoly sp;
                    if (project_ring(cam, clipped, sp)) {
                        idx = int(parts.size());
                        parts.push_back(std::move(sp));
                    }
                }
                it = cache.emplace(key, idx).first;
            }
            return it->second == -2 ? &screen[k] : it->second >= 0 ? &parts[it->second] : nullptr;
        };
        std::vector<int> tile;
        std::vector<int> base(L);
        for (int j = y0; j < y1; ++j)
            for (int i = 0; i < W; ++i) {
                const size_t p = size_t(j) * W + i;
                // The polygons of the pixel's tile whose box meets the box of the pixel's opaque
                // regions (those a region's own box test below would skip are dropped once).
                double ux0 = std::numeric_limits<double>::infinity(), uy0 = ux0, ux1 = -ux0, uy1 = -ux0;
                for (uint32_t r = map.begin(p); r < map.end(p); ++r) {
                    if (map.regions[r].facet < 0) continue;
                    map.ring(p, map.regions[r], ring);
                    for (const Vec2& q : ring) {
                        ux0 = std::min(ux0, q.x), ux1 = std::max(ux1, q.x);
                        uy0 = std::min(uy0, q.y), uy1 = std::max(uy1, q.y);
                    }
                }
                tile.clear();
                if (ux0 <= ux1)
                    for (int k : tiles[size_t(j / kTile) * tx + i / kTile]) {
                        const ScreenPoly& s = screen[k];
                        if (!(s.x1 <= ux0 || s.x0 >= ux1 || s.y1 <= uy0 || s.y0 >= uy1)) tile.push_back(k);
                    }
                for (uint32_t r = map.begin(p); r < map.end(p); ++r) {
                    const VisibleRegion& reg = map.regions[r];
                    const auto emit = [&](const std::vector<Vtx>* v, uint32_t mask) {
                        VisibleRegion o = reg;
                        o.shadow = mask;
                        if (v) {
                            o.first = uint32_t(out.points.size());
                            o.count = uint32_t(v->size());
                            for (const Vtx& q : *v) out.points.push_back(q.p);
                        } else if (reg.count > 0) {
                            o.first = uint32_t(out.points.size());
                            for (uint32_t k = 0; k < reg.count; ++k) out.points.push_back(map.points[reg.first + k]);
                        }
                        if (mask) ++out.st.shadowed_regions;
                        out.regions.push_back(o);
                        ++out.per_pixel[p - size_t(y0) * W];
                    };
                    if (reg.facet < 0) {
                        emit(nullptr, 0);
                        continue;
                    }
                    map.ring(p, reg, ring);
                    double rx0 = ring[0].x, rx1 = rx0, ry0 = ring[0].y, ry1 = ry0;
                    for (const Vec2& q : ring) {
                        rx0 = std::min(rx0, q.x), rx1 = std::max(rx1, q.x);
                        ry0 = std::min(ry0, q.y), ry1 = std::max(ry1, q.y);
                    }
                    cand.clear();
                    std::fill(base.begin(), base.end(), 0);
                    for (int k : tile) {
                        const ShadowPolygon& sp = polys[k];
                        if (sp.caster == reg.facet) continue;
                        if (twin[k] >= 0 && polys[twin[k]].caster != reg.facet) continue;  // cancelled
                        const ScreenPoly& s = screen[k];
                        if (s.x1 <= rx0 || s.x0 >= rx1 || s.y1 <= ry0 || s.y0 >= ry1) continue;
                        // A filter, not a decision: a polygon whose nearest projected vertex is
                        // clearly deeper than the facet's farthest (ndc depth grows along every
                        // ray) has no part in front of it; polygons within rounding go on.
                        const double zf = planes[reg.facet].z1;
                        if (s.z0 > zf + 1e-9 * (1 + std::fabs(zf))) continue;
                        ++out.st.candidates;
                        const ScreenPoly* part = part_of(reg.facet, k);
                        if (!part || part->x1 <= rx0 || part->x0 >= rx1 || part->y1 <= ry0 || part->y0 >= ry1) continue;
                        // The region against each edge line of the part (exact orient on the
                        // region's vertices; the region lies in their hull): strictly outside one
                        // line, the part misses it and counts nowhere on it; strictly inside every
                        // line, the part covers it and adds its sign everywhere, without a cut.
                        bool inside_all = true, outside_one = false;
                        for (size_t e = 0; e < part->v.size() && !outside_one; ++e) {
                            const Vec2& a = part->v[e];
                            const Vec2& b = part->v[e + 1 == part->v.size() ? 0 : e + 1];
                            bool all_out = true;
                            for (const Vec2& q : ring) {
                                const int o = orient(a, b, q);
                                all_out &= o < 0;
                                inside_all &= o > 0;
                                if (!all_out && !inside_all) break;
                            }
                            outside_one = all_out;
                        }
                        if (outside_one) {
                            ++out.st.culled_outside;
                            continue;
                        }
                        if (inside_all) {
                            ++out.st.covering;
                            base[sp.light] += sp.sign;
                            continue;
                        }
                        cand.push_back(k);
                    }
                    // Pieces of constant count, starting from the region (counter-clockwise with
                    // orient2d > 0 inside). A producer's rounding can leave a region a reflex
                    // vertex: it is cut as it is, since the half-plane cuts (Sutherland-Hodgman)
                    // keep the area of any ring, where a decomposition of a nearly degenerate ring
                    // would not (counted in nonconvex_regions_in).
                    pieces.clear();
                    {
                        bool convex = true;
                        for (size_t e = 0; e < ring.size() && convex; ++e)
                            convex = orient(ring[e], ring[(e + 1) % ring.size()], ring[(e + 2) % ring.size()]) >= 0;
                        if (!convex) ++out.st.nonconvex;
                        int tag = -1;
                        pieces.emplace_back();
                        for (const Vec2& q : ring) pieces.back().v.push_back({q, tag--});
                    }
                    lines.v.clear();
                    for (int k : cand) {
                        const ScreenPoly& s = *part_of(reg.facet, k);
                        const ShadowPolygon& sp = polys[k];
                        next.clear();
                        for (Piece& pc : pieces) {
                            bool alive = true;
                            for (size_t e = 0; e < s.v.size() && alive; ++e) {
                                const Vec2& a = s.v[e];
                                const Vec2& b = s.v[e + 1 == s.v.size() ? 0 : e + 1];
                                const int res = split(pc.v, lines.get(a, b), a, b, in, outside);
                                if (res == 1) continue;
                                if (res == 2) {
                                    alive = false;
                                    break;
                                }
                                if (in.empty()) {  // only a rounding sliver inside: all out
                                    if (!outside.empty()) pc.v.swap(outside);
                                    alive = false;
                                    break;
                                }
                                if (!outside.empty()) next.push_back(Piece{outside, pc.count});
                                pc.v.swap(in);
                            }
                            if (alive) pc.count[sp.light] += sp.sign;
                            next.push_back(std::move(pc));
                        }
                        pieces.swap(next);
                    }
                    // Masks.
                    uint32_t first_mask = 0;
                    bool same = true;
                    thread_local std::vector<uint32_t> masks;
                    masks.clear();
                    for (size_t q = 0; q < pieces.size(); ++q) {
                        const Vec2 c = interior_point(pieces[q].v);
                        uint32_t m = 0;
                        for (int l = 0; l < L; ++l)
                            if (shadows.start_count(l, c.x, c.y) + base[l] + pieces[q].count[l] > 0) m |= 1u << l;
                        masks.push_back(m);
                        if (q == 0) first_mask = m;
                        else same &= m == first_mask;
                    }
                    if (same || pieces.empty()) {
                        emit(nullptr, first_mask);
                        continue;
                    }
                    ++out.st.regions_split;
                    for (size_t q = 0; q < pieces.size(); ++q) {
                        // A piece whose vertices are all collinear (exactly) has no area: dropped.
                        const std::vector<Vtx>& v = pieces[q].v;
                        bool flat = true;
                        for (size_t e = 1; e + 1 < v.size() && flat; ++e) flat = orient(v[0].p, v[e].p, v[e + 1].p) == 0;
                        if (flat) continue;
                        ++out.st.pieces;
                        emit(&pieces[q].v, masks[q]);
                    }
                }
            }
    });

    VisibleMap res(W, H);
    res.layers = map.layers;
    SplitStats st;
    size_t nreg = 0, npts = 0;
    for (const BlockOut& b : blocks) nreg += b.regions.size(), npts += b.points.size();
    res.regions.reserve(nreg);
    res.points.reserve(npts);
    size_t pixel = 0;
    for (const BlockOut& b : blocks) {
        const uint32_t base = uint32_t(res.points.size());
        for (uint32_t c : b.per_pixel) {
            res.pixel_first[pixel + 1] = res.pixel_first[pixel] + c;
            ++pixel;
        }
        for (VisibleRegion r : b.regions) {
            if (r.count > 0) r.first += base;
            res.regions.push_back(r);
        }
        res.points.insert(res.points.end(), b.points.begin(), b.points.end());
        st.add(b.st);
    }
    Stats& s = stats["shadow_split"];
    s["polygons_in_view"] = projected;
    s["twins_cancelled"] = twins;
    s["candidates"] = st.candidates;
    s["clipped_by_facet_plane"] = st.clipped;
    s["candidates_outside_region"] = st.culled_outside;   // one edge line has the region strictly outside
    s["candidates_covering_region"] = st.covering;        // counted without cutting
    s["regions_in"] = map.regions.size();
    s["regions_split"] = st.regions_split;
    s["nonconvex_regions_in"] = st.nonconvex;
    s["pieces"] = st.pieces;
    s["regions_out"] = res.regions.size();
    s["regions_shadowed"] = st.shadowed_regions;
    s["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

}  // namespace avis
