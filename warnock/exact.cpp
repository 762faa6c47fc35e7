// Warnock's subdivision down to polygons (--aa exact --algo warnock): the VisibleMap.
//
// Windows are subdivided as in the sampled variant (exact categories against the closed window
// rectangle) while only opaque facets meet them; a window is resolved whole when no facet meets
// it, when one opaque facet meets it (the window cut by that facet's convex pieces' edge lines,
// split at the pixel grid) or when an opaque facet surrounds it in front of every other facet
// meeting it (depth planes compared at the window's corners: planes are linear, so the order
// holds over the whole rectangle): whole pixels. Every other window is cut down to its pixels,
// and each pixel square is resolved as a polygon (Weiler & Atherton's clipping of a region by the
// front polygon, on convex pieces):
//   the pieces meeting the region (no separating edge line, exact orient2d); none: background
//   (or the transparent layers found so far); else the candidate F nearest at the region's
//   centre (a choice in doubles) cuts the region along its edge lines with core's half-plane
//   cutter, the parts outside F are resolved without F, and inside F every other piece G is
//   compared with F at the region's vertices, exactly (the tie rule's planes): G behind or tied
//   after F: nothing to do; G in front everywhere: the region is resolved again with G as the
//   candidate; both: the region is cut along the line where the two planes meet (in doubles) and
//   each half is resolved with the one nearer at its centre as the candidate. When F is in front
//   of all, the region is F's (opaque), or F is a transparent layer and the region is resolved
//   again behind it.
#include "warnock/warnock.hpp"

#include "core/exact/convex_pieces.hpp"
#include "core/exact/halfplane.hpp"
#include "core/predicates.hpp"
#include "warnock/internal/depth.hpp"

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace avis {

namespace {

using halfplane::Line;
using halfplane::Vtx;
using warnock::Category;
using warnock::DepthPlane;

struct ExactCounts {
    long long windows = 0, empty = 0, one_facet = 0, surrounding_in_front = 0, pixels = 0;
    long long regions = 0, pair_cuts = 0, candidate_changes = 0, guard = 0, exact_depth = 0;
    void add(const ExactCounts& o) {
        windows += o.windows, empty += o.empty, one_facet += o.one_facet, surrounding_in_front += o.surrounding_in_front;
        pixels += o.pixels, regions += o.regions, pair_cuts += o.pair_cuts, candidate_changes += o.candidate_changes;
        guard += o.guard, exact_depth += o.exact_depth;
    }
};

struct PieceRef {
    int facet, piece;
    bool operator==(const PieceRef&) const = default;
};

// What every window task reads: per facet in view, its box, depth plane and convex pieces.
struct Shared {
    Shared(const RenderContext& ctx, const ProjectedScene& proj)
        : ctx(ctx), proj(proj), box_(proj.facets.size()), plane_(proj.facets.size()), pieces_(proj.facets.size()),
          transparent_(proj.facets.size(), false) {
        for (const std::vector<int>* l : {&proj.opaque, &proj.transparent})
            for (int f : *l) {
                all.push_back(f);
                transparent_[f] = l == &proj.transparent;
                const ScreenFacet& sf = proj.facets[f];
                std::array<double, 4>& b = box_[f];
                b = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
                std::vector<Ring2> rings;
                for (const ScreenRing& r : sf.rings) {
                    Ring2 q;
                    for (const ScreenVertex& v : r) {
                        q.push_back(Vec2(v.p));
                        b[0] = std::min(b[0], v.p.x), b[1] = std::min(b[1], v.p.y);
                        b[2] = std::max(b[2], v.p.x), b[3] = std::max(b[3], v.p.y);
                    }
                    rings.push_back(q);
                }
                plane_[f] = DepthPlane(sf);
                if (plane_[f].ok) convex_pieces(rings, pieces_[f]);  // a facet without area covers nothing
            }
        std::sort(all.begin(), all.end());
    }
    const RenderContext& ctx;
    const ProjectedScene& proj;
    std::vector<int> all;
    std::vector<std::array<double, 4>> box_;
    std::vector<DepthPlane> plane_;
    std::vector<std::vector<Ring2>> pieces_;
    std::vector<bool> transparent_;
};

// The regions a window task found, in the order found; replayed into the VisibleMapBuilder in
// window order, so the map does not depend on the thread count.
struct Out {
    struct Rec {
        int kind;  // 0 whole pixel, 1 convex region anywhere, 2 piece of pixel (i, j)
        int i, j, facet, id;
        uint32_t first, count, layer_first, layer_count;
    };
    std::vector<Rec> recs;
    std::vector<Vec2> pts;
    std::vector<VisibleLayer> layers;

    void full(int i, int j, int facet, int id) { recs.push_back({0, i, j, facet, id, 0, 0, 0, 0}); }
    void region(int kind, int i, int j, const std::vector<Vec2>& p, int facet, int id,
                const std::vector<VisibleLayer>& l = {}) {
        recs.push_back({kind, i, j, facet, id, uint32_t(pts.size()), uint32_t(p.size()), uint32_t(layers.size()),
                        uint32_t(l.size())});
        pts.insert(pts.end(), p.begin(), p.end());
        layers.insert(layers.end(), l.begin(), l.end());
    }
    void append(const Out& o) {
        for (Rec r : o.recs) {
            r.first += uint32_t(pts.size());
            r.layer_first += uint32_t(layers.size());
            recs.push_back(r);
        }
        pts.insert(pts.end(), o.pts.begin(), o.pts.end());
        layers.insert(layers.end(), o.layers.begin(), o.layers.end());
    }
    void replay(VisibleMapBuilder& b) const {
        for (const Rec& r : recs) {
            if (r.kind == 0) b.add_full_pixel(r.i, r.j, r.facet, r.id);
            else if (r.kind == 1) b.add_convex_region(pts.data() + r.first, r.count, r.facet, r.id);
            else
                b.add_piece(r.i, r.j, pts.data() + r.first, r.count, r.facet, r.id,
                            std::vector<VisibleLayer>(layers.begin() + r.layer_first,
                                                      layers.begin() + r.layer_first + r.layer_count));
        }
    }
};

class ExactWarnock {
public:
    ExactWarnock(const Shared& sh, Out& out, ExactCounts& c)
        : sh_(sh), ctx_(sh.ctx), proj_(sh.proj), out_(out), c_(c), all_(sh.all), box_(sh.box_), plane_(sh.plane_),
          pieces_(sh.pieces_), transparent_(sh.transparent_) {}

    bool parallel = true;

    void run() { window(0, 0, ctx_.camera().width, ctx_.camera().height, all_); }

private:
    void window(int X0, int Y0, int X1, int Y1, const std::vector<int>& parent) {
        ++c_.windows;
        std::vector<int> list, around;
        bool any_transparent = false;
        for (int f : parent) {
            const Category k = warnock::classify(proj_.facets[f], box_[f].data(), X0, Y0, X1, Y1);
            if (k == Category::disjoint || pieces_[f].empty()) continue;
            list.push_back(f);
            any_transparent |= transparent_[f];
            if (k == Category::surrounding && !transparent_[f]) around.push_back(f);
        }
        if (list.empty()) {
            ++c_.empty;
            return;
        }
        if (list.size() == 1 && !any_transparent) {
            ++c_.one_facet;
            if (!around.empty()) full(list[0], X0, Y0, X1, Y1);
            else clip_to_window(list[0], X0, Y0, X1, Y1);
            return;
        }
        if (!around.empty()) {
            const Vec2 mid((X0 + X1) * 0.5, (Y0 + Y1) * 0.5);
            int f = around[0];
            for (int g : around)
                if (warnock::approx_depth(plane_[g], mid) < warnock::approx_depth(plane_[f], mid)) f = g;
            std::vector<int> kept;
            for (int g : list)
                if (g == f || !behind(f, g, X0, Y0, X1, Y1)) kept.push_back(g);
            if (kept.size() == 1) {
                ++c_.surrounding_in_front;
                full(f, X0, Y0, X1, Y1);
                return;
            }
            list.swap(kept);
        }
        if (X1 - X0 == 1 && Y1 - Y0 == 1) {
            ++c_.pixels;
            pixel(X0, Y0, list);
            return;
        }
        const int xm = X1 - X0 > 1 ? (X0 + X1) / 2 : X1, ym = Y1 - Y0 > 1 ? (Y0 + Y1) / 2 : Y1;
        const int quads[4][4] = {{X0, Y0, xm, ym}, {xm, Y0, X1, ym}, {X0, ym, xm, Y1}, {xm, ym, X1, Y1}};
        if (!(parallel && size_t(X1 - X0) * size_t(Y1 - Y0) >= 4096)) {
            for (const auto& w : quads)
                if (w[0] < w[2] && w[1] < w[3]) window(w[0], w[1], w[2], w[3], list);
            return;
        }
        // Large windows: the quarters in parallel, each into its own output, appended in order.
        Out outs[4];
        ExactCounts counts[4];
        auto child = [&](int q) {
            const int* w = quads[q];
            if (!(w[0] < w[2] && w[1] < w[3])) return;
            ExactWarnock sub(sh_, outs[q], counts[q]);
            sub.window(w[0], w[1], w[2], w[3], list);
        };
        tbb::parallel_invoke([&] { child(0); }, [&] { child(1); }, [&] { child(2); }, [&] { child(3); });
        for (int q = 0; q < 4; ++q) {
            out_.append(outs[q]);
            c_.add(counts[q]);
        }
    }

    int order(int f, int g, const Vec2& s) {
        return warnock::depth_order(plane_[f], plane_[g], proj_.facets[f], proj_.facets[g], s, c_.exact_depth);
    }

    // g nowhere in front of f over the closed window (f's plane nearer at its four corners,
    // strictly or tied with f first in the scene).
    bool behind(int f, int g, int X0, int Y0, int X1, int Y1) {
        if (!plane_[g].ok) return false;
        bool strict = true;
        for (const Vec2& s : {Vec2(X0, Y0), Vec2(X1, Y0), Vec2(X0, Y1), Vec2(X1, Y1)}) {
            const int o = order(f, g, s);
            if (o > 0) return false;
            if (o == 0) strict = false;
        }
        return strict || f < g;
    }

    void full(int f, int X0, int Y0, int X1, int Y1) {
        for (int j = Y0; j < Y1; ++j)
            for (int i = X0; i < X1; ++i) out_.full(i, j, f, proj_.facets[f].id);
    }

    // A ring for the closed rectangle, counter-clockwise (orient2d > 0 inside), edges on the grid.
    static std::vector<Vtx> rect(int X0, int Y0, int X1, int Y1) {
        return {{Vec2(X0, Y0), halfplane::tag_y(Y0)},
                {Vec2(X1, Y0), halfplane::tag_x(X1)},
                {Vec2(X1, Y1), halfplane::tag_y(Y1)},
                {Vec2(X0, Y1), halfplane::tag_x(X0)}};
    }

    int32_t line_tag(std::vector<Line>& lines, const Vec2& a, const Vec2& b) {
        lines.push_back(halfplane::canonical(a, b));
        return int32_t(lines.size() - 1);
    }

    // The window cut by each convex piece of f: f's part of the window, split at the pixel grid.
    void clip_to_window(int f, int X0, int Y0, int X1, int Y1) {
        std::vector<Line> lines;
        for (const Ring2& piece : pieces_[f]) {
            std::vector<Vtx> cur = rect(X0, Y0, X1, Y1), in, out;
            bool empty = false;
            for (size_t k = 0, n = piece.size(); k < n && !empty; ++k) {
                const Vec2 &a = piece[k], &b = piece[(k + 1) % n];
                const int32_t t = line_tag(lines, a, b);
                const int r = halfplane::split(lines, cur.data(), cur.size(), t, a, b, scratch_, in, out);
                if (r == halfplane::kAllOut) empty = true;
                else if (r == halfplane::kCut) {
                    if (in.empty()) empty = true;
                    else cur.swap(in);
                }
            }
            if (empty) continue;
            std::vector<Vec2> pts;
            for (const Vtx& v : cur) pts.push_back(v.p);
            out_.region(1, 0, 0, pts, f, proj_.facets[f].id);
        }
    }

    void pixel(int i, int j, const std::vector<int>& list) {
        std::vector<PieceRef> cands;
        for (int f : list)
            for (int p = 0; p < int(pieces_[f].size()); ++p) cands.push_back({f, p});
        lines_.clear();
        pair_tags_.clear();
        pi_ = i, pj_ = j;
        resolve(rect(i, j, i + 1, j + 1), cands, {}, nullptr, 0);
    }

    const Ring2& ring(const PieceRef& p) const { return pieces_[p.facet][p.piece]; }

    // True when an edge line of piece P, or a pixel-grid edge of region R, has the other wholly on
    // its closed outer side (exact orient2d on the doubles). R's other edges are not used: a cut
    // can leave two vertices a few ulps apart, whose line means nothing. A piece kept here that
    // does not meet R is dropped when cutting R by it finds nothing inside.
    static bool separated(const std::vector<Vtx>& R, const Ring2& P) {
        for (size_t k = 0, n = P.size(); k < n; ++k) {
            const Vec2 &a = P[k], &b = P[(k + 1) % n];
            bool out = true;
            for (const Vtx& v : R)
                if (halfplane::orient(a, b, v.p) > 0) {
                    out = false;
                    break;
                }
            if (out) return true;
        }
        for (size_t k = 0, n = R.size(); k < n; ++k) {
            const Vec2 &a = R[k].p, &b = R[(k + 1) % n].p;
            if (R[k].tag >= 0 || a == b) continue;
            bool out = true;
            for (const Vec2& v : P)
                if (halfplane::orient(a, b, v) > 0) {
                    out = false;
                    break;
                }
            if (out) return true;
        }
        return false;
    }

    static Vec2 centre(const std::vector<Vtx>& R) {
        Vec2 m(0);
        for (const Vtx& v : R) m += v.p;
        return m * (1.0 / double(R.size()));
    }

    void emit(const std::vector<Vtx>& R, int facet, const std::vector<VisibleLayer>& layers) {
        std::vector<Vec2> pts;
        for (const Vtx& v : R) pts.push_back(v.p);
        ++c_.regions;
        out_.region(2, pi_, pj_, pts, facet, facet < 0 ? -1 : proj_.facets[facet].id, layers);
    }

    static std::vector<PieceRef> without(const std::vector<PieceRef>& l, int facet) {
        std::vector<PieceRef> r;
        for (const PieceRef& p : l)
            if (p.facet != facet) r.push_back(p);
        return r;
    }
    static std::vector<PieceRef> without(const std::vector<PieceRef>& l, const PieceRef& x) {
        std::vector<PieceRef> r;
        for (const PieceRef& p : l)
            if (!(p == x)) r.push_back(p);
        return r;
    }

    // The tag of the line where the planes of facets f and g meet (in doubles, through the point
    // of it nearest m, 8 px long), made once per pixel; false when the planes do not meet in a line.
    bool pair_line(int f, int g, const Vec2& m, int32_t& tag, Vec2& a, Vec2& b) {
        const auto key = std::make_pair(f, g);
        auto it = pair_tags_.find(key);
        if (it != pair_tags_.end()) {
            tag = it->second;
            a = lines_[tag].a, b = lines_[tag].b;
            return true;
        }
        // z = A x + B y + C for each plane, from its depth triple.
        auto coeffs = [&](int h, double& A, double& B, double& C) {
            const DepthPlane& P = plane_[h];
            const Vec3 u = P.p1 - P.p0, v = P.p2 - P.p0;
            const Vec3 n(u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x);
            A = -n.x / n.z, B = -n.y / n.z, C = P.p0.z + (n.x * P.p0.x + n.y * P.p0.y) / n.z;
        };
        double af, bf, cf, ag, bg, cg;
        coeffs(f, af, bf, cf);
        coeffs(g, ag, bg, cg);
        const double da = af - ag, db = bf - bg, dc = cf - cg;  // zf - zg = da x + db y + dc
        const double nn = da * da + db * db;
        if (!(nn > 0) || !std::isfinite(nn)) return false;
        const double t = -(da * m.x + db * m.y + dc) / nn;
        const Vec2 p0(m.x + t * da, m.y + t * db);
        const double len = std::sqrt(nn);
        const Vec2 u(-db / len * 4, da / len * 4);
        a = p0 - u, b = p0 + u;
        if (!std::isfinite(a.x + a.y + b.x + b.y) || a == b) return false;
        tag = line_tag(lines_, a, b);
        pair_tags_[key] = tag;
        pair_tags_[std::make_pair(g, f)] = tag;
        return true;
    }

    // Resolves convex region R (inside pixel (pi_, pj_)) among `cands`, behind `layers`.
    // `forced`: the candidate (when it meets R); `hidden`: a piece known to be behind it wherever
    // the candidate covers R (dropped inside the candidate only).
    void resolve(const std::vector<Vtx>& R, const std::vector<PieceRef>& cands, const std::vector<VisibleLayer>& layers,
                 const PieceRef* forced, int depth, const PieceRef* hidden = nullptr) {
        if (R.size() < 3) return;
        std::vector<PieceRef> meet;
        for (const PieceRef& p : cands)
            if (!separated(R, ring(p))) meet.push_back(p);
        if (meet.empty()) {
            if (!layers.empty()) emit(R, -1, layers);
            return;
        }
        const Vec2 m = centre(R);
        PieceRef F = meet[0];
        if (forced && std::find(meet.begin(), meet.end(), *forced) != meet.end()) F = *forced;
        else {
            double best = warnock::approx_depth(plane_[F.facet], m);
            for (const PieceRef& p : meet) {
                const double z = warnock::approx_depth(plane_[p.facet], m);
                if (z < best) best = z, F = p;
            }
        }
        // Cut R by F's edge lines; what lies outside is resolved without F.
        std::vector<Vtx> cur = R, in, out;
        const Ring2& P = ring(F);
        for (size_t k = 0, n = P.size(); k < n; ++k) {
            const Vec2 &a = P[k], &b = P[(k + 1) % n];
            const int32_t t = line_tag(lines_, a, b);
            const int r = halfplane::split(lines_, cur.data(), cur.size(), t, a, b, scratch_, in, out);
            if (r == halfplane::kAllIn) continue;
            if (r == halfplane::kAllOut || (r == halfplane::kCut && in.empty())) {
                resolve(cur, without(meet, F), layers, nullptr, depth + 1);
                return;
            }
            if (!out.empty()) resolve(out, without(meet, F), layers, nullptr, depth + 1);
            cur.swap(in);
        }
        if (hidden && forced && F == *forced) meet = without(meet, *hidden);
        if (depth > 256) {  // a bound on the recursion that rounding cannot defeat
            ++c_.guard;
            finish(cur, F, meet, layers, depth);
            return;
        }
        // Inside F: F against every other facet's pieces.
        for (const PieceRef& G : meet) {
            if (G.facet == F.facet) continue;
            int32_t ptag = -1;
            {
                auto it = pair_tags_.find(std::make_pair(F.facet, G.facet));
                if (it != pair_tags_.end()) ptag = it->second;
            }
            bool f_near = false, g_near = false;
            for (size_t k = 0, n = cur.size(); k < n; ++k) {
                const Vtx& v = cur[k];
                if (ptag >= 0 && (v.tag == ptag || cur[k == 0 ? n - 1 : k - 1].tag == ptag)) continue;
                const int o = order(F.facet, G.facet, v.p);
                f_near |= o < 0;
                g_near |= o > 0;
            }
            if (!g_near && (f_near || F.facet < G.facet)) continue;  // G behind F, or tied after it
            // The nearer of the two over (part of) the region, and what it hides where it covers.
            const PieceRef Fc = F, Gc = G;
            auto prefer = [&](const std::vector<Vtx>& h, bool g_wins) {
                const PieceRef& w = g_wins ? Gc : Fc;
                const PieceRef& l = g_wins ? Fc : Gc;
                resolve(h, meet, layers, &w, depth + 1, transparent_[w.facet] ? nullptr : &l);
            };
            if (!f_near) {  // G in front over the whole region
                ++c_.candidate_changes;
                prefer(cur, true);
                return;
            }
            // The planes cross inside the region: cut along their line, each half to the nearer.
            int32_t t;
            Vec2 a, b;
            if (pair_line(F.facet, G.facet, centre(cur), t, a, b)) {
                const int r = halfplane::split(lines_, cur.data(), cur.size(), t, a, b, scratch_, in, out);
                if (r == halfplane::kCut && !in.empty() && !out.empty()) {
                    ++c_.pair_cuts;
                    const std::vector<Vtx> halves[2] = {in, out};
                    for (const std::vector<Vtx>& h : halves) prefer(h, order(F.facet, G.facet, centre(h)) > 0);
                    return;
                }
            }
            // No cut in doubles (the line passes within rounding of the region): the centre decides.
            ++c_.candidate_changes;
            prefer(cur, order(F.facet, G.facet, centre(cur)) > 0);
            return;
        }
        finish(cur, F, meet, layers, depth);
    }

    // F is in front of everything over region R: R is F's, or F is a layer over what lies behind.
    void finish(const std::vector<Vtx>& R, const PieceRef& F, const std::vector<PieceRef>& meet,
                const std::vector<VisibleLayer>& layers, int depth) {
        if (!transparent_[F.facet]) {
            emit(R, F.facet, layers);
            return;
        }
        std::vector<VisibleLayer> more = layers;
        more.push_back({F.facet, proj_.facets[F.facet].id});
        resolve(R, without(meet, F.facet), more, nullptr, depth + 1);
    }

    const Shared& sh_;
    const RenderContext& ctx_;
    const ProjectedScene& proj_;
    Out& out_;
    ExactCounts& c_;
    const std::vector<int>& all_;
    const std::vector<std::array<double, 4>>& box_;
    const std::vector<DepthPlane>& plane_;
    const std::vector<std::vector<Ring2>>& pieces_;
    const std::vector<bool>& transparent_;
    std::vector<Line> lines_;
    std::map<std::pair<int, int>, int32_t> pair_tags_;
    std::vector<int> scratch_;
    int pi_ = 0, pj_ = 0;
};

}  // namespace

VisibleMap warnock_exact_map(const RenderContext& ctx, Stats& stats, int threads) {
    const Camera& cam = ctx.camera();
    ProjectedScene proj;
    {
        PhaseTimer t(stats, "project");
        proj = project_scene(ctx);
    }
    ExactCounts c;
    Out out;
    {
        PhaseTimer t(stats, "warnock_exact");
        const Shared sh(ctx, proj);
        ExactWarnock w(sh, out, c);
        w.parallel = threads != 1;
        if (threads > 1) {
            tbb::task_arena arena(threads);
            arena.execute([&] { w.run(); });
        } else {
            w.run();
        }
    }
    VisibleMap map;
    {
        PhaseTimer t(stats, "warnock_exact_assemble");
        VisibleMapBuilder builder(cam.width, cam.height);
        out.replay(builder);
        map = builder.finish();
    }
    stats["warnock_exact"] = {{"windows", c.windows},
                              {"windows_per_pixel", double(c.windows) / std::max(1.0, double(cam.width) * cam.height)},
                              {"empty", c.empty},
                              {"one_facet", c.one_facet},
                              {"surrounding_in_front", c.surrounding_in_front},
                              {"pixels_resolved_as_polygons", c.pixels},
                              {"regions", c.regions},
                              {"pair_cuts", c.pair_cuts},
                              {"candidate_changes", c.candidate_changes},
                              {"recursion_bound_hit", c.guard},
                              {"depth_comparisons_exact", c.exact_depth}};
    return map;
}

}  // namespace avis
