// Warnock's area subdivision over the projected opaque facets (warnock/warnock.hpp), then core's
// deferred shading of the winners.
#include "warnock/warnock.hpp"

#include "core/depth_tie.hpp"
#include "core/fill.hpp"
#include "core/predicates.hpp"
#include "warnock/internal/depth.hpp"

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace avis {

namespace warnock {

namespace {

// True when the closed segment ab meets the closed rectangle: the boxes overlap and the corners
// are not all strictly on one side of the line ab (separating axes of two convex sets).
bool segment_meets(const Vec2& a, const Vec2& b, double x0, double y0, double x1, double y1) {
    if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 || std::min(a.y, b.y) > y1)
        return false;
    const int s0 = exact::orient2d(a, b, Vec2(x0, y0)), s1 = exact::orient2d(a, b, Vec2(x1, y0));
    const int s2 = exact::orient2d(a, b, Vec2(x1, y1)), s3 = exact::orient2d(a, b, Vec2(x0, y1));
    return !((s0 > 0 && s1 > 0 && s2 > 0 && s3 > 0) || (s0 < 0 && s1 < 0 && s2 < 0 && s3 < 0));
}

// core/fill's crossings of row j (x and ndc z at the row's centre, by x), from the row block's
// first line as the z-buffer fills it.
void row_crossings(const ScreenFacet& f, int j, std::vector<std::pair<double, double>>& xs) {
    xs.clear();
    const int y0 = j / kRowBlock * kRowBlock;
    for_each_edge(f, y0, j + 1, [&](const DepthEdge& d, const ScreenVertex&, const ScreenVertex&, double, double) {
        if (d.first + d.lines <= j) return;
        double x = d.x, z = d.z;
        for (int r = d.first; r < j; ++r) x += d.dx, z += d.dz;
        xs.push_back({x, z});
    });
    std::stable_sort(xs.begin(), xs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

}  // namespace

Category classify(const ScreenFacet& f, const double fb[4], double x0, double y0, double x1, double y1) {
    if (fb[2] < x0 || fb[0] > x1 || fb[3] < y0 || fb[1] > y1) return Category::disjoint;
    if (fb[0] >= x0 && fb[2] <= x1 && fb[1] >= y0 && fb[3] <= y1) return Category::contained;
    for (const ScreenRing& r : f.rings)
        for (size_t i = 0, n = r.size(); i < n; ++i)
            if (segment_meets(Vec2(r[i].p), Vec2(r[(i + 1) % n].p), x0, y0, x1, y1)) return Category::intersecting;
    // No edge meets the rectangle: it is wholly inside or wholly outside; a corner decides.
    return DepthTieRule::covers(f, Vec2(x0, y0)) ? Category::surrounding : Category::disjoint;
}

bool fill_sample(const ScreenFacet& f, int width, int i, int j, double& z) {
    thread_local std::vector<std::pair<double, double>> xs;
    row_crossings(f, j, xs);
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
        const auto& L = xs[k];
        const auto& R = xs[k + 1];
        const int i0 = std::max(0, (int)std::ceil(L.first - 0.5));
        const int i1 = std::min(width, (int)std::ceil(R.first - 0.5));
        if (i0 >= i1 || i < i0 || i >= i1) continue;
        const double span = R.first - L.first;
        const double t0 = (i0 + 0.5 - L.first) / span, dt = 1.0 / span;
        double d = L.second + (R.second - L.second) * t0;
        const double dd = (R.second - L.second) * dt;
        for (int m = i0; m < i; ++m) d += dd;
        z = d;
        return true;
    }
    return false;
}

}  // namespace warnock

namespace {

using warnock::Category;
using warnock::DepthPlane;

struct Counts {
    std::array<long long, 64> by_depth{};
    long long empty = 0, one_facet = 0, surrounding_in_front = 0, pixel = 0, subdivided = 0;
    long long disjoint = 0, surrounding = 0, intersecting = 0, contained = 0;
    long long exact_depth = 0, depth_tests = 0;
    void add(const Counts& o) {
        for (size_t d = 0; d < by_depth.size(); ++d) by_depth[d] += o.by_depth[d];
        empty += o.empty, one_facet += o.one_facet, surrounding_in_front += o.surrounding_in_front;
        pixel += o.pixel, subdivided += o.subdivided;
        disjoint += o.disjoint, surrounding += o.surrounding, intersecting += o.intersecting, contained += o.contained;
        exact_depth += o.exact_depth, depth_tests += o.depth_tests;
    }
};

class Subdivision {
public:
    Subdivision(const ProjectedScene& proj, int W, std::vector<int>& winner)
        : proj_(proj), W_(W), winner_(winner), box_(proj.facets.size()), plane_(proj.facets.size()) {
        for (int f : proj.opaque) {
            double b[4] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
            for (const ScreenRing& r : proj.facets[f].rings)
                for (const ScreenVertex& v : r)
                    b[0] = std::min(b[0], v.p.x), b[1] = std::min(b[1], v.p.y), b[2] = std::max(b[2], v.p.x),
                    b[3] = std::max(b[3], v.p.y);
            std::copy(b, b + 4, box_[f].begin());
            plane_[f] = DepthPlane(proj.facets[f]);
        }
    }

    // Resolves the window [X0, X1) x [Y0, Y1) of pixels, given the facets that meet its parent.
    void window(int X0, int Y0, int X1, int Y1, const std::vector<int>& parent, int depth, Counts& c) const {
        ++c.by_depth[std::min<size_t>(depth, c.by_depth.size() - 1)];
        std::vector<int> list;
        std::vector<int> around;
        list.reserve(parent.size());
        for (int f : parent) {
            switch (warnock::classify(proj_.facets[f], box_[f].data(), X0, Y0, X1, Y1)) {
                case Category::disjoint: ++c.disjoint; continue;
                case Category::surrounding: ++c.surrounding; around.push_back(f); break;
                case Category::intersecting: ++c.intersecting; break;
                case Category::contained: ++c.contained; break;
            }
            list.push_back(f);
        }
        if (list.empty()) {
            ++c.empty;
            return;
        }
        if (list.size() == 1) {
            ++c.one_facet;
            paint(list[0], !around.empty(), X0, Y0, X1, Y1);
            return;
        }
        if (!around.empty()) {
            // The surrounding facet nearest at the window's centre in doubles (only the choice of
            // which one to test); every facet it is in front of over the whole window is dropped.
            const Vec2 mid((X0 + X1) * 0.5, (Y0 + Y1) * 0.5);
            int f = -1;
            double best = std::numeric_limits<double>::infinity();
            for (int g : around) {
                if (!plane_[g].ok) continue;
                const double z = warnock::approx_depth(plane_[g], mid);
                if (f < 0 || z < best) f = g, best = z;
            }
            if (f >= 0) {
                std::vector<int> kept;
                for (int g : list)
                    if (g == f || !behind(f, g, X0, Y0, X1, Y1, c)) kept.push_back(g);
                if (kept.size() == 1) {
                    ++c.surrounding_in_front;
                    paint(f, true, X0, Y0, X1, Y1);
                    return;
                }
                list.swap(kept);
            }
        }
        if (X1 - X0 == 1 && Y1 - Y0 == 1) {
            ++c.pixel;
            leaf(X0, Y0, list, c);
            return;
        }
        ++c.subdivided;
        const int xm = X1 - X0 > 1 ? (X0 + X1) / 2 : X1, ym = Y1 - Y0 > 1 ? (Y0 + Y1) / 2 : Y1;
        const int quads[4][4] = {{X0, Y0, xm, ym}, {xm, Y0, X1, ym}, {X0, ym, xm, Y1}, {xm, ym, X1, Y1}};
        Counts cc[4];
        auto child = [&](int q) {
            const int* w = quads[q];
            if (w[0] < w[2] && w[1] < w[3]) window(w[0], w[1], w[2], w[3], list, depth + 1, cc[q]);
        };
        if (size_t(X1 - X0) * size_t(Y1 - Y0) >= 4096 && parallel_)
            tbb::parallel_invoke([&] { child(0); }, [&] { child(1); }, [&] { child(2); }, [&] { child(3); });
        else
            for (int q = 0; q < 4; ++q) child(q);
        for (const Counts& k : cc) c.add(k);
    }

    bool parallel_ = true;

private:
    // -1: f nearer at s, +1: g nearer, 0: equal; the tie rule's planes, exact.
    int order(int f, int g, const Vec2& s, Counts& c) const {
        ++c.depth_tests;
        return warnock::depth_order(plane_[f], plane_[g], proj_.facets[f], proj_.facets[g], s, c.exact_depth);
    }

    // True when g is nowhere in front of f at the window's samples: f's plane is nearer at the
    // four corner centres (strictly, or not farther when f comes first in the scene, which wins
    // ties like the z-buffer's first drawn facet).
    bool behind(int f, int g, int X0, int Y0, int X1, int Y1, Counts& c) const {
        if (!plane_[g].ok) return false;
        bool strict = true;
        for (const Vec2& s : {Vec2(X0 + 0.5, Y0 + 0.5), Vec2(X1 - 0.5, Y0 + 0.5), Vec2(X0 + 0.5, Y1 - 0.5),
                              Vec2(X1 - 0.5, Y1 - 0.5)}) {
            const int o = order(f, g, s, c);
            if (o > 0) return false;
            if (o == 0) strict = false;
        }
        return strict || f < g;
    }

    // f wherever core/fill covers the window's samples (all of them when f surrounds it).
    void paint(int f, bool surrounding, int X0, int Y0, int X1, int Y1) const {
        if (surrounding) {
            for (int j = Y0; j < Y1; ++j) std::fill(winner_.begin() + size_t(j) * W_ + X0, winner_.begin() + size_t(j) * W_ + X1, f);
            return;
        }
        thread_local std::vector<std::pair<double, double>> xs;
        for (int j = Y0; j < Y1; ++j) {
            warnock::row_crossings(proj_.facets[f], j, xs);
            for (size_t k = 0; k + 1 < xs.size(); k += 2) {
                const int i0 = std::max(X0, (int)std::ceil(xs[k].first - 0.5));
                const int i1 = std::min(X1, (int)std::ceil(xs[k + 1].first - 0.5));
                for (int i = i0; i < i1; ++i) winner_[size_t(j) * W_ + i] = f;
            }
        }
    }

    // The nearest facet covering the centre of pixel (x, y): exact plane order, core fill's
    // doubles for a facet without area (a sliver the projection's rounding left), ties to the
    // facet first in the scene.
    void leaf(int x, int y, const std::vector<int>& list, Counts& c) const {
        const Vec2 s(x + 0.5, y + 0.5);
        int best = -1;
        double zbest = 0;
        for (int g : list) {
            double z;
            if (!warnock::fill_sample(proj_.facets[g], W_, x, y, z)) continue;
            bool nearer;
            if (best < 0) nearer = true;
            else if (plane_[g].ok && plane_[best].ok) nearer = order(g, best, s, c) < 0;
            else nearer = z < zbest;
            if (nearer) best = g, zbest = z;
        }
        winner_[size_t(y) * W_ + x] = best;
    }

    const ProjectedScene& proj_;
    int W_;
    std::vector<int>& winner_;
    std::vector<std::array<double, 4>> box_;
    std::vector<DepthPlane> plane_;
};

}  // namespace

SampleImage render_warnock(const RenderContext& ctx, Stats& stats, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    const int W = cam.width, H = cam.height;
    SampleImage img(W, H, scene.background);

    ProjectedScene proj;
    {
        PhaseTimer t(stats, "project");
        proj = project_scene(ctx);
    }
    std::vector<int> winner(size_t(W) * H, -1);
    std::vector<double> depth(size_t(W) * H, std::numeric_limits<double>::infinity());
    Counts c;
    {
        PhaseTimer t(stats, "subdivision");
        Subdivision sub(proj, W, winner);
        sub.parallel_ = threads != 1;
        auto run = [&] { sub.window(0, 0, W, H, proj.opaque, 0, c); };
        if (threads > 1) {
            tbb::task_arena arena(threads);
            arena.execute(run);
        } else {
            run();
        }
    }
    // The winners' depths (core fill's, the z-buffer's doubles) where something reads them: the
    // transparent layers in front and the shadows' visible points.
    if (!proj.transparent.empty() || ctx.shadows()) {
        PhaseTimer t(stats, "depth");
        parallel_rows(H, threads, [&](int y0, int y1) {
            for (int f : proj.opaque) {
                if (!proj.in_rows(f, y0, y1)) continue;
                fill(
                    proj.facets[f], W, y0, y1,
                    [&](int i, int j, double z, const Attr&) {
                        const size_t k = size_t(j) * W + i;
                        if (winner[k] == f) depth[k] = z;
                    },
                    false);
            }
        });
    }
    long long layers;
    {
        PhaseTimer t(stats, "shading");
        layers = shade_visible(ctx, proj, winner, depth, img, threads, &stats);
    }
    long long windows = 0;
    size_t deepest = 0;
    for (size_t d = 0; d < c.by_depth.size(); ++d)
        if (c.by_depth[d]) windows += c.by_depth[d], deepest = d;
    stats["algorithm"] = "warnock";
    stats["facets_in_view"] = proj.opaque.size() + proj.transparent.size();
    stats["facets_culled"] = scene.facets.size() - (proj.opaque.size() + proj.transparent.size());
    stats["transparent_facets"] = proj.transparent.size();
    stats["transparent_layers"] = layers;
    Stats& w = stats["warnock"];
    w["windows"] = windows;
    w["windows_per_pixel"] = W * H > 0 ? double(windows) / (double(W) * H) : 0.0;
    w["windows_by_depth"] = std::vector<long long>(c.by_depth.begin(), c.by_depth.begin() + deepest + 1);
    w["windows_by_outcome"] = {{"empty", c.empty},
                               {"one_facet", c.one_facet},
                               {"surrounding_in_front", c.surrounding_in_front},
                               {"pixel", c.pixel},
                               {"subdivided", c.subdivided}};
    w["facet_tests"] = {{"disjoint", c.disjoint},
                        {"surrounding", c.surrounding},
                        {"intersecting", c.intersecting},
                        {"contained", c.contained}};
    w["depth_comparisons"] = c.depth_tests;
    w["depth_comparisons_exact"] = c.exact_depth;
    return img;
}

}  // namespace avis
