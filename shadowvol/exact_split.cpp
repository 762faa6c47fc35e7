// The exact path of the course's shadow-volume counter ("OMBRES PORTEES", volumes d'ombre: C
// initialised with the volumes containing the observer, +1 per visible shadow polygon, -1 per
// hidden one between the observer and P; P in the shadow when C > 0), evaluated not per sample
// but per region of the VisibleMap (exact_split.hpp): the counter is constant on each convex
// piece cut out of a region by the projected shadow polygons in front of the region's facet.
//
// Stages, per camera (split_by_shadow_polygons calls them in this order):
//   1. project_polygons, find_twins, bin_tiles: every shadow polygon (sign != 0) is clipped by the
//      view volume and projected (core's clip_ring and Camera::raster); twin polygons (same
//      vertices, opposite signs: the quad of an edge shared by two per-facet volumes) are paired,
//      they cancel except on the facet that casts one of them; each screen box is binned into
//      tiles of kTile pixels (a tile is skipped when one edge line of the polygon has the tile's
//      four corners strictly outside, by exact orient2d);
//   2. facet_planes: three input points of every facet seen and the side of its plane the eye is on;
//   3. BlockSplitter, per block of rows and per region of facet F: narrow_tile and
//      select_candidates keep the polygons of its tile whose box meets the region's, other than
//      those cast by F, clipped by F's plane to the eye's side (exact orient3d of each polygon
//      vertex against three input points of F; all on the eye's side: the projection of stage 1
//      is used as is; none: dropped; the clipped part is projected like stage 1, cached per facet
//      and polygon); cut_region splits the region (as it is, should a producer's rounding have
//      left it a reflex vertex: the cuts keep the area of any ring) by the edge lines of each
//      projected part in turn with core's half-plane cutter (core/exact/halfplane.hpp: exact
//      orient2d on the doubles; a vertex built on a line is known to be on it, so a line shared
//      by two polygons cuts once); the part inside adds the polygon's sign to its light's count;
//   4. emit_pieces: each piece gets C_j = start_count(j, interior point) + its count; bit j when
//      C_j > 0. A region whose pieces all have one mask is kept whole;
//   5. merge_blocks: the blocks' regions, in pixel order, as one VisibleMap.
// Constructed points (F-plane crossings, clip-space cuts, region cuts) are rounded doubles; the
// decisions made on them are exact, and the pieces of a region partition it (a cut vertex is
// shared by both sides), so lit + shadowed = region area up to the rounding of the areas.
#include "shadowvol/exact_split.hpp"

#include "core/exact/halfplane.hpp"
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

using halfplane::orient;
using halfplane::Vtx;  // a piece's vertex and the tag of its outgoing edge's line (into Cutter::lines)

// A projected convex polygon: counter-clockwise in the sense of orient2d > 0 inside.
using ScreenPoly = ProjectedHull;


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

// Stage 1: the shadow polygons in screen space, the same for every region.
struct ScreenPolygons {
    std::vector<ScreenPoly> screen;  // per polygon: its projection, valid where in_view
    std::vector<char> in_view;
    std::vector<int> twin;  // per polygon: the twin cancelling it, -1: none
    size_t twins = 0;
    int tiles_x = 0, tiles_y = 0;
    std::vector<std::vector<int>> tiles;  // per tile of kTile pixels: the polygons that may meet it
    size_t projected = 0;                 // polygons whose box meets the raster
};

// 1a. Every polygon that counts (sign != 0, one of the first L lights) clipped by the view volume
// and projected.
void project_polygons(const std::vector<ShadowPolygon>& polys, const Camera& cam, int L, int threads, ScreenPolygons& sp) {
    sp.screen.assign(polys.size(), ScreenPoly{});
    sp.in_view.assign(polys.size(), 0);
    parallel_rows(int(polys.size()), threads, [&](int a, int b) {
        for (int k = a; k < b; ++k) {
            const ShadowPolygon& p = polys[k];
            if (p.sign == 0 || p.light < 0 || p.light >= L || p.ring.size() < 3) continue;
            sp.in_view[k] = project_hull(cam, p.ring.data(), p.ring.size(), sp.screen[k]);
        }
    });
}

// 1b. Twins: two polygons of one light with the same vertices and opposite signs (the quad of an
// edge shared by two facets' volumes) cancel wherever both count, i.e. on every facet but their
// casters; there only the twin not cast by the facet counts.
void find_twins(const std::vector<ShadowPolygon>& polys, ScreenPolygons& sp) {
    sp.twin.assign(polys.size(), -1);
    std::map<std::vector<double>, std::vector<int>> by_points;
    for (size_t k = 0; k < polys.size(); ++k) {
        if (!sp.in_view[k]) continue;
        std::vector<Vec3> v = polys[k].ring;
        std::sort(v.begin(), v.end(), less_pt);
        std::vector<double> key{double(polys[k].light)};
        for (const Vec3& q : v) key.insert(key.end(), {q.x, q.y, q.z});
        by_points[key].push_back(int(k));
    }
    std::vector<int>& twin = sp.twin;
    for (auto& [key, list] : by_points)
        for (size_t a = 0; a < list.size(); ++a)
            for (size_t b = a + 1; b < list.size() && twin[list[a]] < 0; ++b)
                if (twin[list[b]] < 0 && polys[list[a]].sign == -polys[list[b]].sign) {
                    twin[list[a]] = list[b];
                    twin[list[b]] = list[a];
                }
    sp.twins = 0;
    for (int t : twin) sp.twins += t >= 0;
}

// 1c. Each projected polygon binned into the tiles its box meets, except those with the tile's
// four corners strictly outside one of its edge lines (exact orient2d).
void bin_tiles(int W, int H, ScreenPolygons& sp) {
    const int tx = (W + kTile - 1) / kTile, ty = (H + kTile - 1) / kTile;
    sp.tiles_x = tx, sp.tiles_y = ty;
    sp.tiles.assign(size_t(tx) * ty, {});
    sp.projected = 0;
    for (size_t k = 0; k < sp.screen.size(); ++k) {
        if (!sp.in_view[k]) continue;
        const ScreenPoly& s = sp.screen[k];
        const int i0 = std::max(0, int(std::floor(s.x0 / kTile))), i1 = std::min(tx - 1, int(std::floor(s.x1 / kTile)));
        const int j0 = std::max(0, int(std::floor(s.y0 / kTile))), j1 = std::min(ty - 1, int(std::floor(s.y1 / kTile)));
        if (i0 > i1 || j0 > j1) continue;
        ++sp.projected;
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
                if (!outside) sp.tiles[size_t(j) * tx + i].push_back(int(k));
            }
    }
}

// 2. The plane (three input points, the eye's side) and the largest projected ndc depth of every
// facet with a region in the map.
std::vector<FacetPlane> facet_planes(const VisibleMap& map, const RenderContext& ctx, int threads) {
    const Scene& scene = ctx.scene();
    std::vector<FacetPlane> planes(scene.facets.size());
    std::vector<char> seen(scene.facets.size(), 0);
    for (const VisibleRegion& r : map.regions)
        if (r.facet >= 0) seen[r.facet] = 1;
    parallel_rows(int(scene.facets.size()), threads, [&](int a, int b) {
        for (int f = a; f < b; ++f)
            if (seen[f]) {
                planes[f] = facet_plane(scene.facets[f], ctx.camera());
                ScreenFacet sf;
                if (ctx.project(f, sf)) {
                    double z1 = -std::numeric_limits<double>::infinity();
                    for (const ScreenRing& r : sf.rings)
                        for (const ScreenVertex& v : r) z1 = std::max(z1, v.p.z);
                    planes[f].z1 = z1;
                }
            }
    });
    return planes;
}

// What one block of rows produces: its pixels' regions, in pixel order.
struct BlockOut {
    std::vector<uint32_t> per_pixel;  // region count per pixel of the block
    std::vector<VisibleRegion> regions;
    std::vector<Vec2> points;
    SplitStats st;
};

// Stages 3 and 4 for one block of rows: every region of a pixel is cut by the polygons in front
// of its facet into pieces of constant count, which get their masks.
class BlockSplitter {
public:
    BlockSplitter(const VisibleMap& map, const RenderContext& ctx, const Shadows& shadows, const ScreenPolygons& sp,
                  const std::vector<FacetPlane>& planes, int L, size_t first_pixel, BlockOut& out)
        : map_(map), cam_(ctx.camera()), shadows_(shadows), polys_(shadows.polygons()), sp_(sp), planes_(planes),
          L_(L), first_pixel_(first_pixel), out_(out), base_(L) {}

    // Appends the pieces of every region of pixel p (at column i, row j) to the block's output.
    void pixel(size_t p, int i, int j) {
        narrow_tile(p, i, j);
        for (uint32_t r = map_.begin(p); r < map_.end(p); ++r) {
            const VisibleRegion& reg = map_.regions[r];
            if (reg.facet < 0) {
                emit(p, reg, nullptr, 0);
                continue;
            }
            map_.ring(p, reg, ring_);
            select_candidates(reg);
            cut_region(reg);
            emit_pieces(p, reg);
        }
    }

private:
    // The (facet f, polygon k) part of polygon k strictly in front of f's plane, projected; null
    // when nothing is in front. Cached for the block.
    const ScreenPoly* part_of(int f, int k) {
        const uint64_t key = (uint64_t(uint32_t(f)) << 32) | uint32_t(k);
        auto it = cache_.find(key);
        if (it == cache_.end()) {
            int idx = -1;
            const FacetPlane& fp = planes_[f];
            const int c = fp.eye == 0 ? 0 : clip_by_plane(fp, polys_[k].ring, clipped_);
            if (c == 1) {
                idx = -2;  // all of it: the projection of stage 1
            } else if (c == 2) {
                ++out_.st.clipped;
                ScreenPoly part;
                if (project_hull(cam_, clipped_.data(), clipped_.size(), part)) {
                    idx = int(parts_.size());
                    parts_.push_back(std::move(part));
                }
            }
            it = cache_.emplace(key, idx).first;
        }
        return it->second == -2 ? &sp_.screen[k] : it->second >= 0 ? &parts_[it->second] : nullptr;
    }

    // 3a. The polygons of the pixel's tile whose box meets the box of the pixel's opaque regions
    // (those a region's own box test would skip are dropped once per pixel).
    void narrow_tile(size_t p, int i, int j) {
        double ux0 = std::numeric_limits<double>::infinity(), uy0 = ux0, ux1 = -ux0, uy1 = -ux0;
        for (uint32_t r = map_.begin(p); r < map_.end(p); ++r) {
            if (map_.regions[r].facet < 0) continue;
            map_.ring(p, map_.regions[r], ring_);
            for (const Vec2& q : ring_) {
                ux0 = std::min(ux0, q.x), ux1 = std::max(ux1, q.x);
                uy0 = std::min(uy0, q.y), uy1 = std::max(uy1, q.y);
            }
        }
        tile_.clear();
        if (!(ux0 <= ux1)) return;
        for (int k : sp_.tiles[size_t(j / kTile) * sp_.tiles_x + i / kTile]) {
            const ScreenPoly& s = sp_.screen[k];
            if (!(s.x1 <= ux0 || s.x0 >= ux1 || s.y1 <= uy0 || s.y0 >= uy1)) tile_.push_back(k);
        }
    }

    // 3b. The polygons that count on region `reg` (ring_): those covering it add their sign to
    // base_ without a cut, those that may cut it go to cand_.
    void select_candidates(const VisibleRegion& reg) {
        double rx0 = ring_[0].x, rx1 = rx0, ry0 = ring_[0].y, ry1 = ry0;
        for (const Vec2& q : ring_) {
            rx0 = std::min(rx0, q.x), rx1 = std::max(rx1, q.x);
            ry0 = std::min(ry0, q.y), ry1 = std::max(ry1, q.y);
        }
        cand_.clear();
        std::fill(base_.begin(), base_.end(), 0);
        for (int k : tile_) {
            const ShadowPolygon& poly = polys_[k];
            if (poly.caster == reg.facet) continue;
            if (sp_.twin[k] >= 0 && polys_[sp_.twin[k]].caster != reg.facet) continue;  // cancelled
            const ScreenPoly& s = sp_.screen[k];
            if (s.x1 <= rx0 || s.x0 >= rx1 || s.y1 <= ry0 || s.y0 >= ry1) continue;
            // A filter, not a decision: a polygon whose nearest projected vertex is clearly deeper
            // than the facet's farthest (ndc depth grows along every ray) has no part in front of
            // it; polygons within rounding go on.
            const double zf = planes_[reg.facet].z1;
            if (s.z0 > zf + 1e-9 * (1 + std::fabs(zf))) continue;
            ++out_.st.candidates;
            const ScreenPoly* part = part_of(reg.facet, k);
            if (!part || part->x1 <= rx0 || part->x0 >= rx1 || part->y1 <= ry0 || part->y0 >= ry1) continue;
            // The region against each edge line of the part (exact orient on the region's
            // vertices; the region lies in their hull): strictly outside one line, the part misses
            // it and counts nowhere on it; strictly inside every line, the part covers it and adds
            // its sign everywhere, without a cut.
            bool inside_all = true, outside_one = false;
            for (size_t e = 0; e < part->v.size() && !outside_one; ++e) {
                const Vec2& a = part->v[e];
                const Vec2& b = part->v[e + 1 == part->v.size() ? 0 : e + 1];
                bool all_out = true;
                for (const Vec2& q : ring_) {
                    const int o = orient(a, b, q);
                    all_out &= o < 0;
                    inside_all &= o > 0;
                    if (!all_out && !inside_all) break;
                }
                outside_one = all_out;
            }
            if (outside_one) {
                ++out_.st.culled_outside;
                continue;
            }
            if (inside_all) {
                ++out_.st.covering;
                base_[poly.light] += poly.sign;
                continue;
            }
            cand_.push_back(k);
        }
    }

    // 3c. Pieces of constant count: the region (counter-clockwise with orient2d > 0 inside) cut by
    // the edge lines of each candidate in turn with core's half-plane cutter. A producer's rounding
    // can leave a region a reflex vertex: it is cut as it is, since the half-plane cuts
    // (Sutherland-Hodgman) keep the area of any ring, where a decomposition of a nearly degenerate
    // ring would not (counted in nonconvex_regions_in). The region's edges and each candidate's
    // edges are lines of lines_, so a crossing is a function of its two lines.
    void cut_region(const VisibleRegion& reg) {
        const size_t n = ring_.size();
        bool convex = true;
        for (size_t e = 0; e < n && convex; ++e) convex = orient(ring_[e], ring_[(e + 1) % n], ring_[(e + 2) % n]) >= 0;
        if (!convex) ++out_.st.nonconvex;
        lines_.clear();
        pieces_.clear();
        pieces_.emplace_back();
        for (size_t e = 0; e < n; ++e) {
            pieces_.back().v.push_back({ring_[e], int32_t(lines_.size())});
            lines_.push_back(halfplane::canonical(ring_[e], ring_[(e + 1) % n]));
        }
        for (int k : cand_) {
            const ScreenPoly& s = *part_of(reg.facet, k);
            const ShadowPolygon& poly = polys_[k];
            const int32_t l0 = int32_t(lines_.size());
            for (size_t e = 0; e < s.v.size(); ++e) lines_.push_back(halfplane::canonical(s.v[e], s.v[(e + 1) % s.v.size()]));
            next_.clear();
            for (Piece& pc : pieces_) {
                bool alive = true;
                for (size_t e = 0; e < s.v.size() && alive; ++e) {
                    const Vec2& a = s.v[e];
                    const Vec2& b = s.v[e + 1 == s.v.size() ? 0 : e + 1];
                    const int res = halfplane::split(lines_, pc.v.data(), pc.v.size(), l0 + int32_t(e), a, b, sides_, in_, outside_);
                    if (res == halfplane::kAllIn) continue;
                    if (res == halfplane::kAllOut) {
                        alive = false;
                        break;
                    }
                    if (in_.empty()) {  // only a rounding sliver inside: all out
                        if (!outside_.empty()) pc.v.swap(outside_);
                        alive = false;
                        break;
                    }
                    if (!outside_.empty()) next_.push_back(Piece{outside_, pc.count});
                    pc.v.swap(in_);
                }
                if (alive) pc.count[poly.light] += poly.sign;
                next_.push_back(std::move(pc));
            }
            pieces_.swap(next_);
        }
    }

    // 4. Each piece's mask from C_j = start_count(j, interior point) + base + its count; the
    // region is kept whole when every piece has one mask, else its pieces of positive area are
    // emitted.
    void emit_pieces(size_t p, const VisibleRegion& reg) {
        uint32_t first_mask = 0;
        bool same = true;
        masks_.clear();
        for (size_t q = 0; q < pieces_.size(); ++q) {
            const Vec2 c = interior_point(pieces_[q].v);
            uint32_t m = 0;
            for (int l = 0; l < L_; ++l)
                if (shadows_.start_count(l, c.x, c.y) + base_[l] + pieces_[q].count[l] > 0) m |= 1u << l;
            masks_.push_back(m);
            if (q == 0) first_mask = m;
            else same &= m == first_mask;
        }
        if (same || pieces_.empty()) return emit(p, reg, nullptr, first_mask);
        ++out_.st.regions_split;
        for (size_t q = 0; q < pieces_.size(); ++q) {
            // A piece whose vertices are all collinear (exactly) has no area: dropped.
            const std::vector<Vtx>& v = pieces_[q].v;
            bool flat = true;
            for (size_t e = 1; e + 1 < v.size() && flat; ++e) flat = orient(v[0].p, v[e].p, v[e + 1].p) == 0;
            if (flat) continue;
            ++out_.st.pieces;
            emit(p, reg, &pieces_[q].v, masks_[q]);
        }
    }

    // Region `reg` of pixel p with mask `mask`: its own ring when v is null, else ring v.
    void emit(size_t p, const VisibleRegion& reg, const std::vector<Vtx>* v, uint32_t mask) {
        VisibleRegion o = reg;
        o.shadow = mask;
        if (v) {
            o.first = uint32_t(out_.points.size());
            o.count = uint32_t(v->size());
            for (const Vtx& q : *v) out_.points.push_back(q.p);
        } else if (reg.count > 0) {
            o.first = uint32_t(out_.points.size());
            for (uint32_t k = 0; k < reg.count; ++k) out_.points.push_back(map_.points[reg.first + k]);
        }
        if (mask) ++out_.st.shadowed_regions;
        out_.regions.push_back(o);
        ++out_.per_pixel[p - first_pixel_];
    }

    const VisibleMap& map_;
    const Camera& cam_;
    const Shadows& shadows_;
    const std::vector<ShadowPolygon>& polys_;
    const ScreenPolygons& sp_;
    const std::vector<FacetPlane>& planes_;
    const int L_;
    const size_t first_pixel_;  // the block's first pixel
    BlockOut& out_;
    std::unordered_map<uint64_t, int> cache_;  // (facet, polygon) -> index into parts_, -2: whole, -1: none
    std::vector<ScreenPoly> parts_;
    std::vector<Vec3> clipped_;
    std::vector<int> tile_, cand_, base_, sides_;
    std::vector<Piece> pieces_, next_;
    std::vector<Vtx> in_, outside_;
    std::vector<halfplane::Line> lines_;
    std::vector<uint32_t> masks_;
    Ring2 ring_;
};

// 5. The blocks' regions and points, in block order, as one map (with `map`'s layers).
VisibleMap merge_blocks(const VisibleMap& map, const std::vector<BlockOut>& blocks, SplitStats& st) {
    for (const BlockOut& b : blocks) st.add(b.st);
    return concat_row_blocks(map.width, map.height, map.layers, blocks);
}

}  // namespace

VisibleMap split_by_shadow_polygons(const VisibleMap& map, const RenderContext& ctx, const Shadows& shadows, Stats& stats,
                                    int threads) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ShadowPolygon>& polys = shadows.polygons();
    const int L = int(std::min<size_t>(ctx.lights().size(), kMaxShadowLights));
    const int W = map.width, H = map.height;

    // 1. The polygons projected, their twins, their tiles. 2. The planes of the facets seen.
    ScreenPolygons sp;
    project_polygons(polys, ctx.camera(), L, threads, sp);
    find_twins(polys, sp);
    bin_tiles(W, H, sp);
    const std::vector<FacetPlane> planes = facet_planes(map, ctx, threads);

    // 3-4. Regions, by blocks of rows (fixed, so the output does not depend on `threads`).
    std::vector<BlockOut> blocks((H + kRowBlock - 1) / kRowBlock);
    parallel_rows(H, threads, [&](int y0, int y1) {
        BlockOut& out = blocks[y0 / kRowBlock];
        out.per_pixel.assign(size_t(y1 - y0) * W, 0);
        BlockSplitter splitter(map, ctx, shadows, sp, planes, L, size_t(y0) * W, out);
        for (int j = y0; j < y1; ++j)
            for (int i = 0; i < W; ++i) splitter.pixel(size_t(j) * W + i, i, j);
    });

    // 5. One map.
    SplitStats st;
    VisibleMap res = merge_blocks(map, blocks, st);
    Stats& s = stats["shadow_split"];
    s["polygons_in_view"] = sp.projected;
    s["twins_cancelled"] = sp.twins;
    s["candidates"] = st.candidates;
    s["clipped_by_facet_plane"] = st.clipped;
    s["candidates_outside_region"] = st.culled_outside;  // one edge line has the region strictly outside
    s["candidates_covering_region"] = st.covering;       // counted without cutting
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
