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
#include "core/exact/halfplane.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdlib>

namespace avis {

namespace {

// What a tile needs of a visible facet.
struct FacetInfo {
    double x0, y0, x1, y1;  // raster box of its pieces
    double dmin, dmax;      // its depth range along the view axis, widened by the rounding bound
    uint32_t piece_first, piece_count;  // its convex pieces in its block's start
    uint32_t b, c;          // its plane: outer ring vertices 0, b, c (not collinear)
    int8_t eye;             // the eye's side of that plane (+1, -1); 0: seen edge-on
};

// The visible facets of a block of at most 2^16 consecutive scene facets, in facet order.
struct Block {
    std::vector<int> facet;            // local index -> Scene::facets index
    std::vector<FacetInfo> info;       // per local index
    std::vector<uint32_t> start{0};    // piece k: pts[start[k], start[k + 1]), positively oriented
    std::vector<Vec2> pts;
    size_t culled = 0, clipped_away = 0, empty = 0;
};

// Every visible facet of the view, by blocks (kept as they were built: merging them copied and
// first-touched every page twice). Visible index v: block v >> 16, local index v & 0xffff, so the
// visible indices follow the facet order.
struct Projection {
    std::vector<Block> blocks;
    size_t visible = 0, culled = 0, clipped_away = 0, empty = 0;

    const Block& block(uint32_t v) const { return blocks[v >> 16]; }
    const FacetInfo& info(uint32_t v) const { return blocks[v >> 16].info[v & 0xffff]; }
    int facet(uint32_t v) const { return blocks[v >> 16].facet[v & 0xffff]; }
};

// Projects facets [f0, f1) into `out` (a block of a parallel loop).
void project_block(const RenderContext& ctx, const std::vector<uint8_t>& back, size_t f0, size_t f1, Block& out) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    const bsp::ViewDepth depth(cam);
    const bool parallel = cam.ortho();
    const Vec3 to_eye = cam.to_eye(cam.eye);
    std::vector<Ring2> rings, pieces;
    out.facet.reserve(f1 - f0);
    reserve_huge(out.info, f1 - f0);
    out.start.reserve(f1 - f0 + 1);
    reserve_huge(out.pts, 4 * (f1 - f0));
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
        if (!project_rings_xy(cam, F.rings, rings)) {
            ++out.clipped_away;
            continue;
        }
        // Its convex pieces: a triangle is its own (positively oriented), other facets are cut.
        const Ring2* piece = &rings[0];
        size_t count = 1;
        if (rings.size() == 1 && rings[0].size() == 3) {
            Ring2& t = rings[0];
            clean_ring(t);
            if (t.size() < 3) count = 0;
            else if (halfplane::orient(t[0], t[1], t[2]) < 0) std::swap(t[1], t[2]);
        } else {
            pieces.clear();
            convex_pieces(rings, pieces);
            piece = pieces.data(), count = pieces.size();
        }
        if (count == 0) {
            ++out.empty;
            continue;
        }
        FacetInfo fi{};
        fi.x0 = fi.y0 = INFINITY;
        fi.x1 = fi.y1 = -INFINITY;
        fi.piece_first = uint32_t(out.start.size() - 1);
        fi.piece_count = uint32_t(count);
        for (size_t k = 0; k < count; ++k) {
            for (const Vec2& q : piece[k]) {
                fi.x0 = std::min(fi.x0, q.x), fi.x1 = std::max(fi.x1, q.x);
                fi.y0 = std::min(fi.y0, q.y), fi.y1 = std::max(fi.y1, q.y);
            }
            out.pts.insert(out.pts.end(), piece[k].begin(), piece[k].end());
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
    // Blocks large enough for their arrays to take huge pages (first-touch faults of 4 KiB pages
    // dominated the phase at 1M facets), small enough to balance the threads.
    const size_t n = ctx.scene().facets.size(), block = std::clamp<size_t>(n / 16, 2048, size_t(1) << 16);
    Projection pr;
    pr.blocks.resize((n + block - 1) / block);
    parallel_for_each(pr.blocks.size(), threads, [&](size_t k) {
        project_block(ctx, back, k * block, std::min(n, (k + 1) * block), pr.blocks[k]);
    });
    for (const Block& b : pr.blocks)
        pr.visible += b.info.size(), pr.culled += b.culled, pr.clipped_away += b.clipped_away, pr.empty += b.empty;
    return pr;
}

struct Item {
    uint32_t v;              // visible index
    double x0, y0, x1, y1;   // its box inside the tile
    double dmin, dmax;
    const Ring3* ring;       // its outer ring (world space)
    exact::PlaneSide plane;  // its plane
    int eye;                 // the eye's side of it
};

// Side of every outer-ring vertex of `q` with respect to the plane of `p`, seen from the eye:
// whether all are on the eye's side or on it (front), and whether all are on the far side or on it
// (back). Exact orient3d on input points.
void sides(const Item& p, const Item& q, bool& front, bool& back) {
    const Vec3 &a = p.plane.a(), &b = p.plane.b(), &c = p.plane.c();
    front = back = true;
    for (const Vec3& x : *q.ring) {
        if (x == a || x == b || x == c) continue;  // on the plane (a shared vertex: no exact zero test)
        const int s = p.plane(x) * p.eye;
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
            for (size_t k = 0; k < nv && all; ++k) all = halfplane::orient(p, q, v[k]) <= 0;
            if (all) return true;
        }
        return false;
    };
    return outside(a, na, b, nb) || outside(b, nb, a, na);
}

bool projections_disjoint(const Projection& pr, uint32_t p, uint32_t q) {
    const FacetInfo &P = pr.info(p), &Q = pr.info(q);
    const Block &bp = pr.block(p), &bq = pr.block(q);
    for (uint32_t i = P.piece_first; i < P.piece_first + P.piece_count; ++i)
        for (uint32_t j = Q.piece_first; j < Q.piece_first + Q.piece_count; ++j)
            if (!separated(&bp.pts[bp.start[i]], bp.start[i + 1] - bp.start[i], &bq.pts[bq.start[j]],
                           bq.start[j + 1] - bq.start[j]))
                return false;
    return true;
}

// The order of two disjoint convex facets from a separating plane through an edge of one parallel
// to an edge of the other (with the two facet planes, which order_pair tries first, these are the
// candidate separating planes of two convex polygons): +1 p first, -1 q first, 0 either (the eye
// on that plane: no ray meets both), 2 none found (the facets meet). Exact determinants of input
// point differences.
int separating_order(const Item& p, const Item& q, const Camera& cam, const Vec3& to_eye) {
    const Ring3& P = *p.ring;
    const Ring3& Q = *q.ring;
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
int order_pair(const Projection& pr, const Item& p, const Item& q, const Camera& cam, const Vec3& to_eye,
               size_t& exact_tests) {
    if (p.eye == 0 || q.eye == 0) return 0;  // an edge-on facet covers nothing
    ++exact_tests;
    bool qf, qb, pf, pb;
    sides(p, q, qf, qb);
    if (qf && qb) return pr.facet(p.v) < pr.facet(q.v) ? 1 : -1;  // coplanar: the first drawn is seen
    sides(q, p, pf, pb);
    const bool q_cannot_hide_p = qb || pf, p_cannot_hide_q = pb || qf;
    if (q_cannot_hide_p && p_cannot_hide_q) return 0;
    // A constraint between facets whose projections do not overlap would only restrict the order
    // (and could close a false cycle).
    if (projections_disjoint(pr, p.v, q.v)) return 0;
    if (q_cannot_hide_p) return 1;
    if (p_cannot_hide_q) return -1;
    return separating_order(p, q, cam, to_eye);
}

struct TileStats {
    size_t facets = 0, pairs = 0, exact_tests = 0, constraints = 0;
    size_t dropped = 0, sorted = 0, reordered = 0, local_bsp = 0, bsp_fragments = 0, undecided = 0, cycles = 0, subdivided = 0, split_dense = 0;
    CoverageStats coverage;

    void add(const TileStats& o) {
        facets += o.facets, pairs += o.pairs, exact_tests += o.exact_tests, constraints += o.constraints;
        dropped += o.dropped, sorted += o.sorted, reordered += o.reordered, local_bsp += o.local_bsp, bsp_fragments += o.bsp_fragments;
        undecided += o.undecided, cycles += o.cycles, subdivided += o.subdivided, split_dense += o.split_dense;
        coverage += o.coverage;
    }
};

bool boxes_overlap(const Item& a, const Item& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

constexpr int8_t kUntested = 3;

// Emits a window's items (sorted by nearest depth) front to back into `acc`, each next facet chosen
// lazily as in Newell, Newell and Sancha's depth sort: the first item not yet emitted, unless an
// item not yet emitted must come before it (order_pair on a pair whose boxes and depth ranges
// overlap), then that one, and so on along the chain. An item whose box lies on closed pixels only
// is dropped untested (nothing of it can be seen), and the window stops once all its pixels are
// closed, so the facets behind a closed surface cost no pair test. False when a pair that no test
// orders, or a cycle, stops it: `done` then marks the items emitted or dropped, a prefix of a
// front-to-back order of the whole window (every item emitted went before every item left).
bool emit_lazy(const RenderContext& ctx, const Projection& pr, const std::vector<Item>& it, CoverageAccumulator& acc,
               std::vector<uint8_t>& done, TileStats& ts) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    const Vec3 to_eye = cam.to_eye(cam.eye);
    const size_t n = it.size();
    thread_local std::vector<int8_t> memo;  // memo[i * n + j]: order_pair of items i, j
    thread_local std::vector<uint8_t> in_chain;
    thread_local std::vector<uint32_t> chain;
    memo.assign(n * n, kUntested);
    in_chain.assign(n, 0);
    done.assign(n, 0);
    bool moved = false;
    for (size_t head = 0;;) {
        while (head < n && done[head]) ++head;
        if (head == n) break;
        uint32_t c = uint32_t(head);
        chain.assign(1, c);
        in_chain[c] = 1;
        for (;;) {
            const Item& P = it[c];
            if (acc.occluded(P.x0, P.y0, P.x1, P.y1)) {
                done[c] = 1;
                ++ts.dropped;
                break;
            }
            uint32_t before = uint32_t(n);  // an item that must precede P
            for (uint32_t j = uint32_t(head); j < n; ++j) {  // every item before head is done
                if (j == c || done[j]) continue;
                if (j > c && it[j].dmin > P.dmax) break;  // sorted: the rest lie wholly behind P
                if (!boxes_overlap(P, it[j])) continue;
                int8_t& r = memo[size_t(c) * n + j];
                if (r == kUntested) {
                    ++ts.pairs;
                    r = int8_t(order_pair(pr, P, it[j], cam, to_eye, ts.exact_tests));
                    memo[size_t(j) * n + c] = r == 1 || r == -1 ? int8_t(-r) : r;
                }
                if (r == 2) {
                    ++ts.undecided;
                    for (uint32_t k : chain) in_chain[k] = 0;
                    return false;
                }
                if (r == -1) {
                    before = j;
                    break;
                }
            }
            if (before == n) {
                const int facet = pr.facet(P.v);
                const FacetInfo& f = pr.info(P.v);
                const Block& b = pr.block(P.v);
                acc.add_convex_pieces(b.pts.data(), &b.start[f.piece_first], f.piece_count, facet,
                                      scene.facets[facet].id, ctx.material(facet).transparent());
                done[c] = 1;
                break;
            }
            ++ts.constraints;
            moved = true;
            if (in_chain[before]) {
                ++ts.cycles;
                for (uint32_t k : chain) in_chain[k] = 0;
                return false;
            }
            in_chain[before] = 1;
            chain.push_back(before);
            c = before;
        }
        for (uint32_t k : chain) in_chain[k] = 0;
        if (acc.all_closed()) break;
    }
    ++(moved ? ts.reordered : ts.sorted);
    return true;
}

// The tile's facets through a BSP of their own, front to back.
void tile_bsp(const RenderContext& ctx, const Projection& pr, const std::vector<Item>& it, const BspOptions& bo,
              CoverageAccumulator& acc, TileStats& ts) {
    const Scene& scene = ctx.scene();
    std::vector<int> facets;
    for (const Item& x : it) facets.push_back(pr.facet(x.v));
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
// A window with more facets than this is cut in four before any ordering: choosing each next
// facet scans the window's facets left (Warnock's subdivision by complexity). Among 64, 128, 256,
// 512 and no limit, 256 and 512 were fastest on bunny00 and on a 1M-facet sphere at 1024^2 (no
// limit: 2.3x slower on the sphere).
constexpr size_t kWindowFacets = 256;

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
        const FacetInfo& f = pr.info(v);
        if (!(f.x0 < X1 && f.x1 > X0 && f.y0 < Y1 && f.y1 > Y0)) continue;
        const Ring3& r = scene.facets[pr.facet(v)].rings[0];
        items.push_back({v, std::max(f.x0, X0), std::max(f.y0, Y0), std::min(f.x1, X1), std::min(f.y1, Y1), f.dmin, f.dmax,
                         &r, exact::PlaneSide(r[0], r[f.b], r[f.c]), f.eye});
    }
    if (items.empty()) return;
    const bool big = items.size() > kWindowFacets && (x1 - x0 > 1 || y1 - y0 > 1);
    if (!big) ts.facets += items.size();
    if (!big)
        std::sort(items.begin(), items.end(),
                  [](const Item& a, const Item& b) { return a.dmin != b.dmin ? a.dmin < b.dmin : a.v < b.v; });
    std::vector<uint8_t> done;
    if (!big) {
        acc.set_clip(x0, y0, x1, y1);
        if (emit_lazy(ctx, pr, items, acc, done, ts)) return;
        // What is left goes on, behind what was emitted.
        size_t k = 0;
        for (size_t i = 0; i < items.size(); ++i)
            if (!done[i]) items[k++] = items[i];
        items.resize(k);
    }
    if (!big && x1 - x0 <= kBspWindow && y1 - y0 <= kBspWindow) {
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
    acc.set_keep_lines(ctx.keep_edge_lines());
    const std::vector<uint32_t> cand(bin, bin + count);
    run_window(ctx, pr, cand, x0, y0, std::min(cam.width, x0 + T), std::min(cam.height, y0 + T), bo, acc, ts);
    ts.coverage = acc.stats();
    return acc.finish();
}

// Appends the regions of raster rows [y0, y1) from the band's tile maps to `map`: the offsets of
// every (row, tile) first, then the tiles copied in parallel, each to its own ranges.
void append_band(std::vector<VisibleMap>& maps, int y0, int y1, int T, int threads, VisibleMap& map) {
    const size_t nt = maps.size(), rows = size_t(y1 - y0);
    std::vector<uint32_t> point0(nt), layer0(nt), region0(rows * nt);
    size_t points = map.points.size(), layers = map.layers.size(), regions = map.regions.size();
    for (size_t c = 0; c < nt; ++c) {
        point0[c] = uint32_t(points), layer0[c] = uint32_t(layers);
        points += maps[c].points.size(), layers += maps[c].layers.size();
    }
    for (size_t r = 0; r < rows; ++r)
        for (size_t c = 0; c < nt; ++c) {
            const VisibleMap& m = maps[c];
            region0[r * nt + c] = uint32_t(regions);
            regions += m.pixel_first[(r + 1) * m.width] - m.pixel_first[r * m.width];
        }
    grow_huge(map.points, points - map.points.size());
    grow_huge(map.regions, regions - map.regions.size());
    map.points.resize(points);
    bool lines = !map.lines.empty();
    for (const VisibleMap& m : maps) lines |= !m.lines.empty();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (lines) map.lines.resize(points, MapLine{{nan, nan}, {nan, nan}});  // a tile without lines: unknown
    map.layers.resize(layers);
    map.regions.resize(regions);
    const int W = map.width;
    parallel_for_each(nt, threads, [&](size_t c) {
        VisibleMap& m = maps[c];
        std::copy(m.points.begin(), m.points.end(), map.points.begin() + point0[c]);
        if (lines && m.lines.size() == m.points.size())
            std::copy(m.lines.begin(), m.lines.end(), map.lines.begin() + point0[c]);
        std::copy(m.layers.begin(), m.layers.end(), map.layers.begin() + layer0[c]);
        const int x0 = int(c) * T;
        for (size_t r = 0; r < rows; ++r) {
            uint32_t out = region0[r * nt + c];
            for (int i = 0; i < m.width; ++i) {
                const size_t p = r * m.width + i;
                map.pixel_first[(size_t(y0) + r) * W + x0 + i] = out;
                for (uint32_t k = m.pixel_first[p]; k < m.pixel_first[p + 1]; ++k) {
                    VisibleRegion reg = m.regions[k];
                    if (reg.count) reg.first += point0[c];
                    reg.layer_first += layer0[c];
                    map.regions[out++] = reg;
                }
            }
        }
        m = {};
    });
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
            for (uint32_t b = 0; b < pr.blocks.size(); ++b)
            for (uint32_t k = 0; k < pr.blocks[b].info.size(); ++k) {
                const uint32_t v = b << 16 | k;
                int i0, i1, j0, j1;
                if (!range(pr.blocks[b].info[k], i0, i1, j0, j1)) continue;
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
    // Address space only (pages are touched as the bands fill them): room for a few regions per
    // pixel and per visible facet, so that the arrays rarely move (a move copies and touches all).
    reserve_huge(map.regions, size_t(W) * H + 4 * pr.visible + 1024);
    reserve_huge(map.points, 4 * size_t(W) * H + 16 * pr.visible + 1024);
    std::vector<VisibleMap> maps(static_cast<size_t>(tx));
    TileStats total;
    std::vector<TileStats> tstats(static_cast<size_t>(tx));
    tbb::enumerable_thread_specific<CoverageAccumulator> accs([&] { return CoverageAccumulator(W, H); });
    // The bands of tiles that hold the rows asked for (RenderContext::set_rows; all by default).
    const int band0 = std::clamp(ctx.row_begin(), 0, H) / T, band1 = (std::clamp(ctx.row_end(), 0, H) + T - 1) / T;
    double merge_s = 0;
    {
        PhaseTimer t(stats, "visibility");
        // One arena for all bands (a new one per band leaves its workers idle while they join).
        tbb::task_arena arena(opt.threads > 1 ? opt.threads : tbb::task_arena::automatic);
        arena.execute([&] {
        for (int band = band0; band < band1; ++band) {
            parallel_for_each(size_t(tx), opt.threads == 1 ? 1 : 0, [&](size_t col) {
                const size_t k = size_t(band) * tx + col;
                maps[col] = run_tile(ctx, pr, bin.data() + bin_first[k], bin_first[k + 1] - bin_first[k], int(col) * T,
                                     band * T, T, opt.bsp, accs.local(), tstats[col] = {});
            });
            const auto m0 = std::chrono::steady_clock::now();
            for (const TileStats& ts : tstats) total.add(ts);
            append_band(maps, band * T, std::min(H, band * T + T), T, opt.threads == 1 ? 1 : 0, map);
            merge_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
        }
        });
        // The rows after the bands rendered hold no region.
        std::fill(map.pixel_first.begin() + std::ptrdiff_t(size_t(std::min(H, band1 * T)) * W), map.pixel_first.end(),
                  uint32_t(map.regions.size()));
    }
    stats["time"]["merge"] = merge_s;
    stats["algorithm"] = "tiles-exact";
    stats["tile"] = T;
    stats["tiles"] = ntiles;
    stats["facets_visible"] = pr.visible;
    stats["facets_clipped_away"] = pr.clipped_away;
    stats["facets_empty"] = pr.empty;
    if (closed) stats["back_faces_culled"] = back_faces;
    stats["window_facets"] = total.facets;
    stats["pairs_overlapping"] = total.pairs;
    stats["pairs_tested_exactly"] = total.exact_tests;
    stats["constraints"] = total.constraints;
    stats["facets_dropped_occluded"] = total.dropped;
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
