// Exact coverage by tiles (see tiles.hpp): projection and binning once per view, then per tile an
// exact priority order (or a local BSP) fed to the coverage accumulator, then the merge.
#include "bsp/tiles.hpp"

#include "bsp/internal/fragment_hull.hpp"
#include "bsp/internal/view_depth.hpp"
#include "bsp/kernel.hpp"
#include "core/backface.hpp"
#include "core/predicates.hpp"
#include "core/project.hpp"
#include "core/memory.hpp"
#include "core/render.hpp"
#include "core/exact/convex_pieces.hpp"
#include "core/exact/coverage.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <queue>

namespace avis {

namespace {

// What a tile needs of a visible facet.
struct FacetInfo {
    double x0, y0, x1, y1;  // raster box of its pieces
    double dmin, dmax;      // its depth range along the view axis, widened by the rounding bound
    uint32_t piece_first, piece_count;  // its convex pieces in Projection::start
    uint32_t b, c;          // its plane: outer ring vertices 0, b, c (not collinear)
    int8_t eye;             // the eye's side of that plane (+1, -1); 0: seen edge-on
};

// Every visible facet of the view, in facet order.
struct Projection {
    std::vector<int> facet;            // visible index -> Scene::facets index
    std::vector<FacetInfo> info;       // per visible index
    std::vector<uint32_t> start{0};    // piece k: pts[start[k], start[k + 1]), positively oriented
    std::vector<Vec2> pts;
    size_t culled = 0, clipped_away = 0, empty = 0;
};

// Projects facets [f0, f1) into `out` (a block of a parallel loop).
void project_block(const RenderContext& ctx, const std::vector<uint8_t>& back, size_t f0, size_t f1, Projection& out) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    const bsp::ViewDepth depth(cam);
    const bool parallel = cam.ortho();
    const Vec3 to_eye = cam.to_eye(cam.eye);
    ScreenFacet sf;
    std::vector<Ring2> rings, pieces;
    for (size_t f = f0; f < f1; ++f) {
        if (!back.empty() && back[f]) {
            ++out.culled;
            continue;
        }
        const Facet& F = scene.facets[f];
        if (F.rings.empty() || F.rings[0].size() < 3) {
            ++out.empty;
            continue;
        }
        // The plane: vertex 0, the first vertex apart from it, the first vertex off their line.
        const Ring3& r0 = F.rings[0];
        uint32_t b = 1, c = 0;
        while (b < r0.size() && r0[b] == r0[0]) ++b;
        for (uint32_t k = b + 1; k < r0.size() && !c; ++k)
            if (!exact::collinear(r0[0], r0[b], r0[k])) c = k;
        if (!c) {  // every vertex on one line: covers nothing
            ++out.empty;
            continue;
        }
        if (!project_facet(cam, ctx.clip_rings(int(f)), int(f), F.id, sf)) {
            ++out.clipped_away;
            continue;
        }
        rings.clear();
        pieces.clear();
        for (const ScreenRing& sr : sf.rings) {
            Ring2 r;
            r.reserve(sr.size());
            for (const ScreenVertex& v : sr) r.push_back({v.p.x, v.p.y});
            rings.push_back(std::move(r));
        }
        if (rings.size() == 1 && rings[0].size() == 3) {
            Ring2 t = rings[0];
            clean_ring(t);
            if (t.size() == 3) {
                if (exact::orient2d(t[0], t[1], t[2]) < 0) std::swap(t[1], t[2]);
                pieces.push_back(std::move(t));
            }
        } else {
            convex_pieces(rings, pieces);
        }
        if (pieces.empty()) {
            ++out.empty;
            continue;
        }
        FacetInfo fi{};
        fi.x0 = fi.y0 = INFINITY;
        fi.x1 = fi.y1 = -INFINITY;
        fi.piece_first = uint32_t(out.start.size() - 1);
        fi.piece_count = uint32_t(pieces.size());
        for (const Ring2& p : pieces) {
            for (const Vec2& q : p) {
                fi.x0 = std::min(fi.x0, q.x), fi.x1 = std::max(fi.x1, q.x);
                fi.y0 = std::min(fi.y0, q.y), fi.y1 = std::max(fi.y1, q.y);
            }
            out.pts.insert(out.pts.end(), p.begin(), p.end());
            out.start.push_back(uint32_t(out.pts.size()));
        }
        fi.dmin = INFINITY, fi.dmax = -INFINITY;
        for (const Ring3& r : F.rings)
            for (const Vec3& p : r) depth.range(p, fi.dmin, fi.dmax);
        fi.b = b, fi.c = c;
        fi.eye = int8_t(parallel ? bsp::direction_side(r0[0], r0[b], r0[c], to_eye) : exact::orient3d(r0[0], r0[b], r0[c], cam.eye));
        out.facet.push_back(int(f));
        out.info.push_back(fi);
    }
}

Projection project_all(const RenderContext& ctx, const std::vector<uint8_t>& back, int threads) {
    const size_t n = ctx.scene().facets.size(), block = 2048;
    std::vector<Projection> parts((n + block - 1) / block);
    parallel_for_each(parts.size(), threads, [&](size_t k) {
        project_block(ctx, back, k * block, std::min(n, (k + 1) * block), parts[k]);
    });
    Projection all;
    for (Projection& p : parts) {
        const uint32_t piece0 = uint32_t(all.start.size() - 1), pt0 = uint32_t(all.pts.size());
        for (FacetInfo fi : p.info) {
            fi.piece_first += piece0;
            all.info.push_back(fi);
        }
        all.facet.insert(all.facet.end(), p.facet.begin(), p.facet.end());
        for (size_t k = 1; k < p.start.size(); ++k) all.start.push_back(p.start[k] + pt0);
        all.pts.insert(all.pts.end(), p.pts.begin(), p.pts.end());
        all.culled += p.culled, all.clipped_away += p.clipped_away, all.empty += p.empty;
        p = {};
    }
    return all;
}

// Side of every outer-ring vertex of facet `q` with respect to the plane of facet `p`, seen from
// the eye: whether all are on the eye's side or on it (front), and whether all are on the far side
// or on it (back). Exact orient3d on input points.
void sides(const Scene& scene, const Projection& pr, uint32_t p, uint32_t q, bool& front, bool& back) {
    const FacetInfo& P = pr.info[p];
    const Ring3& rp = scene.facets[pr.facet[p]].rings[0];
    const Vec3 &a = rp[0], &b = rp[P.b], &c = rp[P.c];
    front = back = true;
    for (const Vec3& x : scene.facets[pr.facet[q]].rings[0]) {
        if (x == a || x == b || x == c) continue;  // on the plane (a shared vertex: no exact zero test)
        const int s = exact::orient3d(a, b, c, x) * P.eye;
        if (s > 0) back = false;
        if (s < 0) front = false;
        if (!front && !back) return;
    }
}

// True when the interiors of two positively oriented convex rings are disjoint: an edge of one
// has the other wholly on its outer side or on it (exact orient2d on the raster doubles).
bool separated(const Vec2* a, size_t na, const Vec2* b, size_t nb) {
    auto outside = [](const Vec2* u, size_t nu, const Vec2* v, size_t nv) {
        for (size_t e = 0; e < nu; ++e) {
            const Vec2 &p = u[e], &q = u[e + 1 == nu ? 0 : e + 1];
            bool all = true;
            for (size_t k = 0; k < nv && all; ++k) all = v[k] == p || v[k] == q || exact::orient2d(p, q, v[k]) <= 0;
            if (all) return true;
        }
        return false;
    };
    return outside(a, na, b, nb) || outside(b, nb, a, na);
}

bool projections_disjoint(const Projection& pr, uint32_t p, uint32_t q) {
    const FacetInfo &P = pr.info[p], &Q = pr.info[q];
    for (uint32_t i = P.piece_first; i < P.piece_first + P.piece_count; ++i)
        for (uint32_t j = Q.piece_first; j < Q.piece_first + Q.piece_count; ++j)
            if (!separated(&pr.pts[pr.start[i]], pr.start[i + 1] - pr.start[i], &pr.pts[pr.start[j]],
                           pr.start[j + 1] - pr.start[j]))
                return false;
    return true;
}

// The order of two disjoint convex facets from a separating plane through an edge of one parallel
// to an edge of the other (with the two facet planes, which order_pair tries first, these are the
// candidate separating planes of two convex polygons): +1 p first, -1 q first, 0 either (the eye
// on that plane: no ray meets both), 2 none found (the facets meet). Exact determinants of input
// point differences.
int separating_order(const Scene& scene, const Projection& pr, uint32_t p, uint32_t q, const Camera& cam,
                     const Vec3& to_eye) {
    const Ring3& P = scene.facets[pr.facet[p]].rings[0];
    const Ring3& Q = scene.facets[pr.facet[q]].rings[0];
    const Vec3 zero(0);
    for (size_t i = 0; i < P.size(); ++i) {
        const Vec3 &a = P[i], &b = P[(i + 1) % P.size()];
        if (a == b) continue;
        for (size_t j = 0; j < Q.size(); ++j) {
            const Vec3 &c = Q[j], &d = Q[(j + 1) % Q.size()];
            if (c == d) continue;
            // Sides of the plane through a with normal (b - a) x (d - c).
            int ps = 0, qs = 0;
            bool ok = true;
            auto side = [&](const Vec3& x, int& s) {
                const int v = x == a || x == b ? 0 : bsp::det_sign(a, b, c, d, a, x);
                if (v != 0 && s != 0 && v != s) ok = false;
                if (v != 0) s = v;
            };
            for (size_t k = 0; k < P.size() && ok; ++k) side(P[k], ps);
            for (size_t k = 0; k < Q.size() && ok; ++k) side(Q[k], qs);
            if (!ok || ps == qs || (ps == 0 && qs == 0)) continue;  // not separating (or degenerate)
            const int eye = cam.ortho() ? bsp::det_sign(a, b, c, d, zero, to_eye) : bsp::det_sign(a, b, c, d, a, cam.eye);
            if (eye == 0) return 0;
            // The facet on the eye's side (or on the plane, the other being strictly across) is first.
            if (ps == eye || (ps == 0 && qs == -eye)) return 1;
            return -1;
        }
    }
    return 2;
}

// The order two facets whose boxes and depth ranges overlap must keep: +1 p first, -1 q first,
// 0 either, 2 undecided (they pierce each other, or the tests cannot tell).
int order_pair(const Scene& scene, const Projection& pr, uint32_t p, uint32_t q, const Camera& cam, const Vec3& to_eye,
               size_t& exact_tests) {
    if (pr.info[p].eye == 0 || pr.info[q].eye == 0) return 0;  // an edge-on facet covers nothing
    ++exact_tests;
    bool qf, qb, pf, pb;
    sides(scene, pr, p, q, qf, qb);
    if (qf && qb) return pr.facet[p] < pr.facet[q] ? 1 : -1;  // coplanar: the first drawn is seen
    sides(scene, pr, q, p, pf, pb);
    const bool q_cannot_hide_p = qb || pf, p_cannot_hide_q = pb || qf;
    if (q_cannot_hide_p && p_cannot_hide_q) return 0;
    // A constraint between facets whose projections do not overlap would only restrict the order
    // (and could close a false cycle).
    if (projections_disjoint(pr, p, q)) return 0;
    if (q_cannot_hide_p) return 1;
    if (p_cannot_hide_q) return -1;
    return separating_order(scene, pr, p, q, cam, to_eye);
}

struct TileStats {
    size_t facets = 0, pairs = 0, exact_tests = 0, constraints = 0;
    size_t sorted = 0, reordered = 0, local_bsp = 0, bsp_fragments = 0, undecided = 0, cycles = 0, subdivided = 0, split_dense = 0;
    CoverageStats coverage;

    void add(const TileStats& o) {
        facets += o.facets, pairs += o.pairs, exact_tests += o.exact_tests, constraints += o.constraints;
        sorted += o.sorted, reordered += o.reordered, local_bsp += o.local_bsp, bsp_fragments += o.bsp_fragments;
        undecided += o.undecided, cycles += o.cycles, subdivided += o.subdivided, split_dense += o.split_dense;
        CoverageStats& c = coverage;
        const CoverageStats& d = o.coverage;
        c.polygons += d.polygons, c.culled += d.culled, c.convex_pieces += d.convex_pieces;
        c.pixel_visits += d.pixel_visits, c.full_closes += d.full_closes, c.regions += d.regions;
        c.slivers += d.slivers, c.sliver_area += d.sliver_area, c.pixels_closed += d.pixels_closed;
    }
};

struct Item {
    uint32_t v;              // visible index
    double x0, y0, x1, y1;   // its box inside the tile
    double dmin, dmax;
};

bool boxes_overlap(const Item& a, const Item& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

// Kahn's algorithm on positions [0, n) with constraints `edges` (before, after), the smallest
// position first; with `depth_rule`, an item waits while another waiting item's dmax is below its
// dmin. False when it stops short (a cycle, or the rule blocks).
bool kahn(const std::vector<Item>& it, const std::vector<std::pair<uint32_t, uint32_t>>& edges, bool depth_rule,
          std::vector<uint32_t>& order) {
    const size_t n = it.size();
    std::vector<uint32_t> indeg(n, 0), first(n + 1, 0), next(edges.size());
    for (const auto& e : edges) ++indeg[e.second], ++first[e.first + 1];
    for (size_t k = 0; k < n; ++k) first[k + 1] += first[k];
    {
        std::vector<uint32_t> fill(first.begin(), first.end() - 1);
        for (const auto& e : edges) next[fill[e.first]++] = e.second;
    }
    std::priority_queue<uint32_t, std::vector<uint32_t>, std::greater<>> ready;
    using Depth = std::pair<double, uint32_t>;
    std::priority_queue<Depth, std::vector<Depth>, std::greater<>> waiting;  // (dmax, position)
    std::vector<uint8_t> done(n, 0);
    for (uint32_t k = 0; k < n; ++k) {
        if (!indeg[k]) ready.push(k);
        if (depth_rule) waiting.push({it[k].dmax, k});
    }
    order.clear();
    while (!ready.empty()) {
        const uint32_t k = ready.top();
        if (depth_rule) {
            while (done[waiting.top().second]) waiting.pop();
            if (it[k].dmin > waiting.top().first) return false;
        }
        ready.pop();
        done[k] = 1;
        order.push_back(k);
        for (uint32_t e = first[k]; e < first[k + 1]; ++e)
            if (--indeg[next[e]] == 0) ready.push(next[e]);
    }
    return order.size() == n;
}

// The front-to-back order of a tile's items (sorted by nearest depth), or false when it needs a
// BSP (a pair no test orders, or a cycle).
bool tile_order(const Scene& scene, const Projection& pr, const std::vector<Item>& it, const Camera& cam,
                std::vector<uint32_t>& order, TileStats& ts) {
    const Vec3 to_eye = cam.to_eye(cam.eye);
    const size_t n = it.size();
    std::vector<std::pair<uint32_t, uint32_t>> edges;  // (before, after) positions
    bool backward = false;
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = i + 1; j < n && it[j].dmin <= it[i].dmax; ++j) {
            if (!boxes_overlap(it[i], it[j])) continue;
            ++ts.pairs;
            const int r = order_pair(scene, pr, it[i].v, it[j].v, cam, to_eye, ts.exact_tests);
            if (r == 2) {
                ++ts.undecided;
                return false;
            }
            if (r == 1) edges.push_back({i, j});
            if (r == -1) edges.push_back({j, i}), backward = true;
        }
    ts.constraints += edges.size();
    order.resize(n);
    for (uint32_t k = 0; k < n; ++k) order[k] = k;
    if (!backward) {  // every constraint, and every pair skipped by depth, follows the sort
        ++ts.sorted;
        return true;
    }
    // Kahn's topological sort, the smallest sorted position first, emitting an item only when no
    // item still waiting is wholly nearer than it (dmin <= the least dmax still waiting), so that
    // the pairs skipped by depth keep their order too; when that blocks, the skipped pairs become
    // constraints and the sort runs again without the rule.
    if (kahn(it, edges, true, order)) {
        ++ts.reordered;
        return true;
    }
    for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = i + 1; j < n; ++j)
            if (it[j].dmin > it[i].dmax && boxes_overlap(it[i], it[j]) && !projections_disjoint(pr, it[i].v, it[j].v))
                edges.push_back({i, j});
    if (kahn(it, edges, false, order)) {
        ++ts.reordered;
        return true;
    }
    ++ts.cycles;
    return false;
}

// The tile's facets through a BSP of their own, front to back.
void tile_bsp(const RenderContext& ctx, const Projection& pr, const std::vector<Item>& it, const BspOptions& bo,
              CoverageAccumulator& acc, TileStats& ts) {
    const Scene& scene = ctx.scene();
    std::vector<int> facets;
    for (const Item& x : it) facets.push_back(pr.facet[x.v]);
    std::sort(facets.begin(), facets.end());
    Scene sub;
    for (int f : facets) {
        Facet g;
        g.id = scene.facets[f].id;
        g.rings = scene.facets[f].rings;
        sub.facets.push_back(std::move(g));
    }
    auto tree = build_bsp(sub, bo);
    if (!tree) std::abort();  // unreachable: the scene's coordinates are finite and its counts small
    ++ts.local_bsp;
    ScreenFacet sf;
    for (uint32_t k : bsp_order(*tree, BspView::of(ctx.camera()), BspOrder::front_to_back)) {
        const BspFragment& fr = tree->fragments[k];
        const int f = facets[fr.facet];
        ++ts.bsp_fragments;
        if (project_facet(ctx.camera(), ctx.clip_rings(f, {fragment_ring(*tree, fr)}), f, scene.facets[f].id, sf))
            bsp::add_fragment(acc, sf, ctx.material(f).transparent());
        if (acc.all_closed()) break;
    }
}

// The side (pixels) of the windows that get a local BSP rather than a further cut: bunny00 at
// 1024^2 (2,133 undecided windows) spent the least CPU time with 4 among 1, 2, 4, 8 and 16.
constexpr int kBspWindow = 4;
// A window with more facets than this is cut in four before any ordering: the pair tests are
// quadratic in a window's facets (Warnock's subdivision by complexity).
constexpr size_t kWindowFacets = 64;

// The pixels [x0, x1) x [y0, y1) of the accumulator's tile: the facets of `cand` whose box meets
// them, sorted by nearest depth and ordered exactly, fed with the accumulator clipped to them. When
// no order is found the window is cut in four (a pair that no test orders in a window may not
// overlap in its quarters: Warnock's subdivision); a window of kBspWindow pixels gets a local BSP.
void run_window(const RenderContext& ctx, const Projection& pr, const std::vector<uint32_t>& cand, int x0, int y0, int x1,
                int y1, const BspOptions& bo, CoverageAccumulator& acc, TileStats& ts) {
    const Scene& scene = ctx.scene();
    const double X0 = x0, Y0 = y0, X1 = x1, Y1 = y1;
    std::vector<Item> items;
    for (uint32_t v : cand) {
        const FacetInfo& f = pr.info[v];
        if (!(f.x0 < X1 && f.x1 > X0 && f.y0 < Y1 && f.y1 > Y0)) continue;
        items.push_back({v, std::max(f.x0, X0), std::max(f.y0, Y0), std::min(f.x1, X1), std::min(f.y1, Y1), f.dmin, f.dmax});
    }
    if (items.empty()) return;
    const bool big = items.size() > kWindowFacets && (x1 - x0 > 1 || y1 - y0 > 1);
    if (!big) ts.facets += items.size();
    if (!big)
        std::sort(items.begin(), items.end(),
                  [](const Item& a, const Item& b) { return a.dmin != b.dmin ? a.dmin < b.dmin : a.v < b.v; });
    std::vector<uint32_t> order;
    if (!big && tile_order(scene, pr, items, ctx.camera(), order, ts)) {
        acc.set_clip(x0, y0, x1, y1);
        for (uint32_t pos : order) {
            const uint32_t v = items[pos].v;
            const FacetInfo& f = pr.info[v];
            const int facet = pr.facet[v];
            acc.add_convex_pieces(pr.pts.data(), &pr.start[f.piece_first], f.piece_count, facet, scene.facets[facet].id,
                                  ctx.material(facet).transparent());
            if (acc.all_closed()) break;
        }
        return;
    }
    if (!big && x1 - x0 <= kBspWindow && y1 - y0 <= kBspWindow) {
        acc.set_clip(x0, y0, x1, y1);
        tile_bsp(ctx, pr, items, bo, acc, ts);
        return;
    }
    ++(big ? ts.split_dense : ts.subdivided);
    std::vector<uint32_t> sub;
    for (const Item& it : items) sub.push_back(it.v);
    std::sort(sub.begin(), sub.end());
    const int xm = x1 - x0 > 1 ? (x0 + x1) / 2 : x1, ym = y1 - y0 > 1 ? (y0 + y1) / 2 : y1;
    for (int q = 0; q < 4; ++q) {
        const int a0 = q & 1 ? xm : x0, a1 = q & 1 ? x1 : xm, b0 = q & 2 ? ym : y0, b1 = q & 2 ? y1 : ym;
        if (a0 < a1 && b0 < b1) run_window(ctx, pr, sub, a0, b0, a1, b1, bo, acc, ts);
    }
}

// One tile of side T at (x0, y0): its map (tile-local pixels).
VisibleMap run_tile(const RenderContext& ctx, const Projection& pr, const uint32_t* bin, size_t count, int x0, int y0,
                    int T, const BspOptions& bo, CoverageAccumulator& acc, TileStats& ts) {
    const Camera& cam = ctx.camera();
    acc.set_window(x0, y0, T, T);
    const std::vector<uint32_t> cand(bin, bin + count);
    run_window(ctx, pr, cand, x0, y0, std::min(cam.width, x0 + T), std::min(cam.height, y0 + T), bo, acc, ts);
    ts.coverage = acc.stats();
    return acc.finish();
}

// Appends the regions of raster rows [y0, y1) from the band's tile maps to `map`.
void append_band(std::vector<VisibleMap>& maps, int y0, int y1, int T, VisibleMap& map) {
    std::vector<uint32_t> point0(maps.size()), layer0(maps.size());
    size_t points = 0, regions = 0;
    for (const VisibleMap& m : maps) points += m.points.size(), regions += m.regions.size();
    grow_huge(map.points, points);
    grow_huge(map.regions, regions);
    for (size_t c = 0; c < maps.size(); ++c) {
        point0[c] = uint32_t(map.points.size());
        layer0[c] = uint32_t(map.layers.size());
        map.points.insert(map.points.end(), maps[c].points.begin(), maps[c].points.end());
        map.layers.insert(map.layers.end(), maps[c].layers.begin(), maps[c].layers.end());
    }
    const int W = map.width;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t c = size_t(x / T);
            const VisibleMap& m = maps[c];
            const size_t p = size_t(y - y0) * m.width + (x - int(c) * T);
            map.pixel_first[size_t(y) * W + x] = uint32_t(map.regions.size());
            for (uint32_t r = m.pixel_first[p]; r < m.pixel_first[p + 1]; ++r) {
                VisibleRegion reg = m.regions[r];
                if (reg.count) reg.first += point0[c];
                reg.layer_first += layer0[c];
                map.regions.push_back(reg);
            }
        }
    for (VisibleMap& m : maps) m = {};
}

}  // namespace

VisibleMap tiles_exact_map(const RenderContext& ctx, Stats& stats, const TilesOptions& opt, const ClosedObjects* closed) {
    const Camera& cam = ctx.camera();
    const Scene& scene = ctx.scene();
    const int W = std::max(0, cam.width), H = std::max(0, cam.height), T = std::max(1, opt.tile);
    std::vector<uint8_t> back;
    size_t back_faces = 0;
    if (closed) {
        PhaseTimer t(stats, "back_faces");
        back = back_face_mask(*closed, scene, cam, &back_faces);
    }
    Projection pr;
    {
        PhaseTimer t(stats, "project");
        pr = project_all(ctx, back, opt.threads);
    }
    const int tx = (W + T - 1) / T, ty = (H + T - 1) / T;
    const size_t ntiles = size_t(tx) * ty;
    // Bins: the visible facets whose raster box meets each tile, in facet order.
    std::vector<uint32_t> bin_first(ntiles + 1, 0), bin;
    {
        PhaseTimer t(stats, "bin");
        auto range = [&](const FacetInfo& f, int& i0, int& i1, int& j0, int& j1) {
            if (!(f.x1 > 0 && f.y1 > 0 && f.x0 < W && f.y0 < H)) return false;
            i0 = int(std::floor(std::max(f.x0, 0.0))) / T, i1 = (int(std::ceil(std::min(f.x1, double(W)))) - 1) / T;
            j0 = int(std::floor(std::max(f.y0, 0.0))) / T, j1 = (int(std::ceil(std::min(f.y1, double(H)))) - 1) / T;
            i1 = std::min(i1, tx - 1), j1 = std::min(j1, ty - 1);
            return i0 <= i1 && j0 <= j1;
        };
        for (int pass = 0; pass < 2; ++pass) {
            std::vector<uint32_t> fill;
            if (pass == 1) {
                for (size_t k = 0; k < ntiles; ++k) bin_first[k + 1] += bin_first[k];
                bin.resize(bin_first[ntiles]);
                fill.assign(bin_first.begin(), bin_first.end() - 1);
            }
            for (uint32_t v = 0; v < pr.info.size(); ++v) {
                int i0, i1, j0, j1;
                if (!range(pr.info[v], i0, i1, j0, j1)) continue;
                for (int j = j0; j <= j1; ++j)
                    for (int i = i0; i <= i1; ++i) {
                        const size_t k = size_t(j) * tx + i;
                        if (pass == 0) ++bin_first[k + 1];
                        else bin[fill[k]++] = v;
                    }
            }
        }
    }

    // Tiles run in parallel one band (a row of tiles) at a time; each band's maps are then
    // appended to the raster's map row by row, so that only one band of tile maps is alive.
    VisibleMap map(W, H);
    reserve_huge(map.pixel_first, map.pixel_first.size());
    reserve_huge(map.regions, size_t(W) * H + 1024);
    reserve_huge(map.points, 4 * size_t(W) * H + 1024);
    std::vector<VisibleMap> maps(static_cast<size_t>(tx));
    TileStats total;
    std::vector<TileStats> tstats(static_cast<size_t>(tx));
    tbb::enumerable_thread_specific<CoverageAccumulator> accs([&] { return CoverageAccumulator(W, H); });
    double merge_s = 0;
    {
        PhaseTimer t(stats, "visibility");
        // One arena for all bands (a new one per band leaves its workers idle while they join).
        tbb::task_arena arena(opt.threads > 1 ? opt.threads : tbb::task_arena::automatic);
        arena.execute([&] {
        for (int band = 0; band < ty; ++band) {
            parallel_for_each(size_t(tx), opt.threads == 1 ? 1 : 0, [&](size_t col) {
                const size_t k = size_t(band) * tx + col;
                maps[col] = run_tile(ctx, pr, bin.data() + bin_first[k], bin_first[k + 1] - bin_first[k], int(col) * T,
                                     band * T, T, opt.bsp, accs.local(), tstats[col] = {});
            });
            const auto m0 = std::chrono::steady_clock::now();
            for (const TileStats& ts : tstats) total.add(ts);
            append_band(maps, band * T, std::min(H, band * T + T), T, map);
            merge_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
        }
        });
        map.pixel_first[size_t(W) * H] = uint32_t(map.regions.size());
    }
    stats["time"]["merge"] = merge_s;
    stats["algorithm"] = "tiles-exact";
    stats["tile"] = T;
    stats["tiles"] = ntiles;
    stats["facets_visible"] = pr.info.size();
    stats["facets_clipped_away"] = pr.clipped_away;
    stats["facets_empty"] = pr.empty;
    if (closed) stats["back_faces_culled"] = back_faces;
    stats["window_facets"] = total.facets;
    stats["pairs_overlapping"] = total.pairs;
    stats["pairs_tested_exactly"] = total.exact_tests;
    stats["constraints"] = total.constraints;
    stats["windows_sorted"] = total.sorted;
    stats["windows_reordered"] = total.reordered;
    stats["windows_subdivided"] = total.subdivided;
    stats["windows_split_dense"] = total.split_dense;
    stats["windows_local_bsp"] = total.local_bsp;
    stats["windows_undecided_pair"] = total.undecided;
    stats["windows_cycle"] = total.cycles;
    stats["local_bsp_fragments"] = total.bsp_fragments;
    total.coverage.write(stats["coverage"]);
    return map;
}

}  // namespace avis
