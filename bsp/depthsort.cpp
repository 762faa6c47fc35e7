// Newell, Newell & Sancha's depth sort (bsp/depthsort.hpp).
#include "bsp/depthsort.hpp"

#include "bsp/internal/cutter.hpp"
#include "bsp/internal/painter.hpp"
#include "bsp/internal/view_depth.hpp"
#include "core/predicates.hpp"
#include "core/project.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <list>

namespace avis {

Result<DepthSortInput> prepare_depthsort(const Scene& scene) {
    DepthSortInput in;
    if (Status s = bsp::prepare_pieces(scene, in.base, in.pieces); !s) return s.error();
    for (uint32_t i = 0; i < in.base.points.size(); ++i) {
        in.base.vertices.push_back({bsp::Vertex::input, int32_t(i), 0, 0});
        in.base.vfilters.push_back({in.base.points[i], Vec3(0)});
    }
    return in;
}

namespace {

struct Counts {
    long long pairs = 0, failed = 0, swaps = 0, cycles = 0, splits = 0, unresolved = 0;
    std::array<long long, 5> passed{};
};

// A fragment as the sort sees it: its projection, the x and y extents of the projected doubles,
// and bounds on the exact view depths of its exact vertices: dlo <= the nearest <= near_hi,
// far_lo <= the farthest <= dhi.
struct Item {
    ScreenFacet sf;
    bool visible = false, marked = false;
    double xmin = 0, xmax = 0, ymin = 0, ymax = 0, dlo = 0, dhi = 0, near_hi = 0, far_lo = 0;
};

class DepthSort {
public:
    DepthSort(const DepthSortInput& in, const RenderContext& ctx)
        : in_(in), ctx_(ctx), verts_(in.base.vertices), vf_(in.base.vfilters),
          cut_(in.base.points, in.base.planes, in.base.filters, verts_, vf_), view_(BspView::of(ctx.camera())),
          depth_(ctx.camera()),
          eye_side_(in.base.planes.size(), 2) {
        for (const bsp::Piece& p : in.pieces) cut_.add_piece(p);
        budget_ = 8 * cut_.frags.size() + 4096;
    }

    std::vector<uint32_t> run(Counts& c, int threads) {
        items_.resize(cut_.frags.size());
        rounded_.resize(verts_.size());
        for (size_t v = 0; v < verts_.size(); ++v) rounded_[v] = in_.base.points[v];  // input points only here
        parallel_rows(int(items_.size()), threads, [&](int b, int e) {
            for (int f = b; f < e; ++f) project(uint32_t(f));
        });
        std::vector<uint32_t> start;
        for (uint32_t f = 0; f < items_.size(); ++f)
            if (items_[f].visible) start.push_back(f);
        std::sort(start.begin(), start.end(), [&](uint32_t a, uint32_t b) { return before(a, b); });
        // The fragments not drawn yet: the moved ones (marked, the last moved on top) and the
        // others in sort order. The head P is the top moved one, else the first of the others.
        std::list<uint32_t> L(start.begin(), start.end());
        std::vector<uint32_t> moved;
        std::vector<uint32_t> order;
        long long moves = 0;  // moves since the last fragment drawn or cut
        while (!L.empty() || !moved.empty()) {
            const bool p_moved = !moved.empty();
            const uint32_t P = p_moved ? moved.back() : L.front();
            // The first Q that P may obscure: the moved ones all tested (they are in no order),
            // then the others in sort order until test 1 passes on the bounds (it then passes for
            // every later one: they are sorted by the upper bound it compares).
            bool found = false, q_moved = false;
            size_t qi = 0;
            std::list<uint32_t>::iterator it = L.begin();
            auto fails = [&](uint32_t Q) {
                ++c.pairs;
                const int stage = obscures_not(P, Q);
                if (stage >= 0) {
                    ++c.passed[stage];
                    return false;
                }
                ++c.failed;
                return true;
            };
            for (size_t k = moved.size() - (p_moved ? 1 : 0); k-- > 0 && !found;) {
                if (depth_test(P, moved[k])) {
                    ++c.passed[0];
                    continue;
                }
                if (fails(moved[k])) found = q_moved = true, qi = k;
            }
            if (!found) {
                if (!p_moved) ++it;
                for (; it != L.end(); ++it) {
                    if (const int t = depth_test(P, *it)) {
                        ++c.passed[0];
                        if (t == 2) break;
                        continue;
                    }
                    if (fails(*it)) {
                        found = true;
                        break;
                    }
                }
            }
            auto erase_p = [&] {
                if (p_moved) moved.pop_back();
                else L.pop_front();
            };
            auto erase_q = [&] {
                if (q_moved) moved.erase(moved.begin() + std::ptrdiff_t(qi));
                else L.erase(it);
            };
            if (!found) {
                order.push_back(P);
                items_[P].marked = false;
                erase_p();
                moves = 0;
                continue;
            }
            const uint32_t Q = q_moved ? moved[qi] : *it;
            const int32_t pp = cut_.frags[P].plane, qp = cut_.frags[Q].plane;
            const bool q_first = wholly(Q, pp, -eye_side(pp)) || wholly(P, qp, eye_side(qp));
            const bool p_cut = cuts(P, qp), q_cut = !p_cut && cuts(Q, pp);
            if (q_first && items_[Q].marked) ++c.cycles;
            if (q_first && (!items_[Q].marked || (!p_cut && !q_cut && moves <= 2 * (long long)(L.size() + moved.size()) + 16))) {
                erase_q();
                moved.push_back(Q);
                items_[Q].marked = true;
                ++c.swaps;
                ++moves;
                continue;
            }
            moves = 0;
            if ((p_cut || q_cut) && cut_.frags.size() + 2 <= budget_) {
                ++c.splits;
                const uint32_t victim = p_cut ? P : Q;
                const auto [a, b] = split(victim, p_cut ? qp : pp);
                if (p_cut) erase_p();
                else erase_q();
                for (uint32_t piece : {a, b})
                    if (items_[piece].visible) insert(L, piece);
                continue;
            }
            ++c.unresolved;
            order.push_back(P);
            items_[P].marked = false;
            erase_p();
        }
        return order;
    }

    const std::vector<Item>& items() const { return items_; }
    size_t fragments() const { return cut_.frags.size(); }

private:
    // Test 1, Q nowhere farther than P's nearest point: 2 when the bounds show it (then for every
    // Q with a smaller upper bound too), 1 when exact comparisons of the vertices do (Q touches
    // P's nearest depth, e.g. at a shared vertex: the bounds overlap there; only input points
    // are compared, a split vertex there fails the test), 0 when it fails.
    int depth_test(uint32_t P, uint32_t Q) const {
        const Item& p = items_[P];
        const Item& q = items_[Q];
        if (q.dhi <= p.dlo) return 2;
        if (q.far_lo > p.near_hi) return 0;
        const bsp::Cutter::Frag& FP = cut_.frags[P];
        const bsp::Cutter::Frag& FQ = cut_.frags[Q];
        const double inf = std::numeric_limits<double>::infinity();
        for (uint32_t i = 0; i < FQ.count; ++i) {
            const bsp::VertexFilter& vq = vf_[cut_.fv[FQ.first + i]];
            double qlo = inf, qhi = -inf;
            depth_.range(vq, qlo, qhi);
            if (qhi <= p.dlo) continue;
            for (uint32_t j = 0; j < FP.count; ++j) {
                const bsp::VertexFilter& vp = vf_[cut_.fv[FP.first + j]];
                double plo = inf, phi = -inf;
                depth_.range(vp, plo, phi);
                if (qhi <= plo) continue;
                if (vq.r != Vec3(0) || vp.r != Vec3(0) || depth_.compare(vq.c, vp.c) > 0) return 0;
            }
        }
        return 1;
    }

    // Sort order: the upper bound of the farthest view depth first, then the fragment index.
    bool before(uint32_t a, uint32_t b) const {
        return items_[a].dhi != items_[b].dhi ? items_[a].dhi > items_[b].dhi : a < b;
    }

    // Into the sorted list.
    void insert(std::list<uint32_t>& L, uint32_t f) const {
        auto it = L.begin();
        while (it != L.end() && before(*it, f)) ++it;
        L.insert(it, f);
    }

    int eye_side(int32_t p) {
        int8_t& s = eye_side_[p];
        if (s == 2) s = int8_t(view_.parallel ? cut_.kernel().side_direction(view_.to_eye, p) : cut_.kernel().side(view_.eye, p));
        return s;
    }

    // No vertex of fragment f strictly on the side -want of plane p (want = 0: always true).
    bool wholly(uint32_t f, int32_t p, int want) const {
        const bsp::Cutter::Frag& F = cut_.frags[f];
        if (F.plane == p) return true;
        for (uint32_t i = 0; i < F.count; ++i)
            if (cut_.side_uncached(cut_.fv[F.first + i], p) * want < 0) return false;
        return true;
    }

    // Plane p has vertices of fragment f strictly on both sides.
    bool cuts(uint32_t f, int32_t p) const {
        const bsp::Cutter::Frag& F = cut_.frags[f];
        if (F.plane == p) return false;
        bool pos = false, neg = false;
        for (uint32_t i = 0; i < F.count && !(pos && neg); ++i) {
            const int s = cut_.side_uncached(cut_.fv[F.first + i], p);
            pos |= s > 0;
            neg |= s < 0;
        }
        return pos && neg;
    }

    // The first of tests 2..5 (index 1..4) showing that P, drawn before Q, hides nothing of Q;
    // -1 when none does.
    int obscures_not(uint32_t P, uint32_t Q) {
        const Item& a = items_[P];
        const Item& b = items_[Q];
        if (a.xmax <= b.xmin || b.xmax <= a.xmin || a.ymax <= b.ymin || b.ymax <= a.ymin) return 1;
        const int32_t pp = cut_.frags[P].plane, qp = cut_.frags[Q].plane;
        if (wholly(P, qp, -eye_side(qp))) return 2;
        if (wholly(Q, pp, eye_side(pp))) return 3;
        if (separated(a.sf, b.sf)) return 4;
        return -1;
    }

    // An edge line of either projection with the vertices of one on one closed side and the other
    // on the other: their interiors are disjoint (exact orient2d on the projected doubles).
    static bool separated(const ScreenFacet& a, const ScreenFacet& b) {
        auto by_edges_of = [](const ScreenFacet& e, const ScreenFacet& other) {
            for (const ScreenRing& r : e.rings)
                for (size_t i = 0, n = r.size(); i < n; ++i) {
                    const Vec2 p(r[i].p), q(r[(i + 1) % n].p);
                    if (p == q) continue;
                    int own = 0;
                    bool ok = true;
                    for (const ScreenRing& s : e.rings)
                        for (const ScreenVertex& v : s) {
                            const int o = exact::orient2d(p, q, Vec2(v.p));
                            if (o != 0) {
                                if (own == 0) own = o;
                                else if (o != own) ok = false;
                            }
                        }
                    if (!ok || own == 0) continue;
                    for (const ScreenRing& s : other.rings)
                        for (const ScreenVertex& v : s) {
                            const int o = exact::orient2d(p, q, Vec2(v.p));
                            if (o == own) ok = false;
                        }
                    if (ok) return true;
                }
            return false;
        };
        return by_edges_of(a, b) || by_edges_of(b, a);
    }

    const Vec3& rounded(uint32_t v) {
        if (v >= rounded_.size()) rounded_.resize(verts_.size(), Vec3(std::numeric_limits<double>::quiet_NaN()));
        if (std::isnan(rounded_[v].x)) rounded_[v] = cut_.kernel().rounded(v);
        return rounded_[v];
    }

    // Projects fragment f (its exact vertices rounded: equal points, equal doubles) into items_[f].
    void project(uint32_t f) {
        const bsp::Cutter::Frag& F = cut_.frags[f];
        Ring3 ring(F.count);
        for (uint32_t i = 0; i < F.count; ++i) ring[i] = rounded_[cut_.fv[F.first + i]];
        project_ring(f, ring);
    }
    void project_ring(uint32_t f, const Ring3& ring) {
        const bsp::Cutter::Frag& F = cut_.frags[f];
        Item& it = items_[f];
        const Scene& scene = ctx_.scene();
        const std::vector<ClipRing> rings = ctx_.clip_rings(F.facet, {ring});
        it.visible = project_facet(ctx_.camera(), rings, F.facet, scene.facets[F.facet].id, it.sf);
        if (!it.visible) return;
        const double inf = std::numeric_limits<double>::infinity();
        it.xmin = it.ymin = inf;
        it.xmax = it.ymax = -inf;
        for (const ScreenRing& r : it.sf.rings)
            for (const ScreenVertex& v : r) {
                it.xmin = std::min(it.xmin, v.p.x), it.xmax = std::max(it.xmax, v.p.x);
                it.ymin = std::min(it.ymin, v.p.y), it.ymax = std::max(it.ymax, v.p.y);
            }
        it.dlo = it.near_hi = inf, it.dhi = it.far_lo = -inf;
        for (uint32_t i = 0; i < F.count; ++i) {
            double lo = inf, hi = -inf;
            depth_.range(vf_[cut_.fv[F.first + i]], lo, hi);
            it.dlo = std::min(it.dlo, lo), it.near_hi = std::min(it.near_hi, hi);
            it.far_lo = std::max(it.far_lo, lo), it.dhi = std::max(it.dhi, hi);
        }
    }

    // Cuts fragment f by plane p (exact) and projects both pieces.
    std::pair<uint32_t, uint32_t> split(uint32_t f, int32_t p) {
        cut_.next_stamp();
        const auto ab = cut_.split(f, p);
        items_.resize(cut_.frags.size());
        for (uint32_t piece : {ab.first, ab.second}) {
            const bsp::Cutter::Frag& F = cut_.frags[piece];
            Ring3 ring(F.count);
            for (uint32_t i = 0; i < F.count; ++i) ring[i] = rounded(cut_.fv[F.first + i]);
            project_ring(piece, ring);
        }
        items_[f].visible = false;
        return ab;
    }

    const DepthSortInput& in_;
    const RenderContext& ctx_;
    std::vector<bsp::Vertex> verts_;
    std::vector<bsp::VertexFilter> vf_;
    bsp::Cutter cut_;
    BspView view_;
    bsp::ViewDepth depth_;
    std::vector<int8_t> eye_side_;
    std::vector<Item> items_;
    std::vector<Vec3> rounded_;
    size_t budget_ = 0;
};

}  // namespace

SampleImage render_depthsort(const DepthSortInput& in, const RenderContext& ctx, Stats& stats, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    SampleImage img(cam.width, cam.height, scene.background);
    Counts c;
    std::vector<ScreenFacet> screen;
    size_t fragments = 0;
    {
        PhaseTimer t(stats, "depthsort_sort");
        DepthSort sort(in, ctx);
        const std::vector<uint32_t> order = sort.run(c, threads);
        fragments = sort.fragments();
        screen.reserve(order.size());
        for (uint32_t f : order) screen.push_back(sort.items()[f].sf);
    }
    std::vector<int> y0(screen.size()), y1(screen.size());
    for (size_t i = 0; i < screen.size(); ++i) bsp::row_range(screen[i], cam.height, y0[i], y1[i]);
    {
        PhaseTimer t(stats, "depthsort_fill");
        bsp::paint_in_order(ctx, screen, y0, y1, img, stats, threads);
    }
    stats["algorithm"] = "depthsort";
    Stats& d = stats["depthsort"];
    d["pieces"] = in.pieces.size();
    d["fragments"] = fragments;
    d["fragments_drawn"] = screen.size();
    d["pairs_tested"] = c.pairs;
    d["passed"] = {{"depth_extents", c.passed[0]},
                   {"xy_extents", c.passed[1]},
                   {"p_behind_q_plane", c.passed[2]},
                   {"q_in_front_of_p_plane", c.passed[3]},
                   {"projections_disjoint", c.passed[4]}};
    d["failed_all"] = c.failed;
    d["swaps"] = c.swaps;
    d["cycles"] = c.cycles;
    d["splits"] = c.splits;
    d["splits_per_piece"] = in.pieces.empty() ? 0.0 : double(c.splits) / double(in.pieces.size());
    d["unresolved"] = c.unresolved;
    return img;
}

}  // namespace avis
