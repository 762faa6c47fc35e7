// The BSP build of the classic course (Fuchs, Kedem & Naylor 1980; course notes, "Création du
// BSP", Créer_BSP): choose a partition polygon, cut the others by its plane into a front and a back
// list, keep the coplanar ones at the node, and repeat on both lists. Recursion is replaced by an
// explicit stack of tasks. Large nodes are cut by axis-aligned planes first (a plane through a
// big cell cuts the far side of the surface; a wall between halves of the cell cuts only the
// facets it crosses), small ones by their fragments' planes. Cutting follows the plane-based representation (Bernstein & Fussell
// 2009) of bsp/internal/cutter.hpp, shared with the depth sort.
#include "bsp/bsp.hpp"

#include "bsp/internal/cutter.hpp"
#include "bsp/kernel.hpp"
#include "bsp/prepare.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <unordered_map>

namespace avis {
namespace {

using bsp::Kernel;
using bsp::Vertex;

constexpr size_t kDefer = 128;
// Nodes of at least this many fragments classify them in parallel.
constexpr size_t kParallelClassify = 4096;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// bsp::filtered_side over columns of filter boxes: S[i] is 1 or -1 where the static filter
// decides the side of box i with respect to the plane (f, a), 0 where it cannot. Branch-free, so
// that it vectorizes (with AVX2 where the processor has it).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void filter_sides(const bsp::PlaneFilter& f, const Vec3& a, const double* __restrict X, const double* __restrict Y,
                  const double* __restrict Z, const double* __restrict RX, const double* __restrict RY,
                  const double* __restrict RZ, int64_t* __restrict S, size_t n) {
    for (size_t i = 0; i < n; ++i) {
        const double ux = X[i] - a.x, uy = Y[i] - a.y, uz = Z[i] - a.z;
        const double v = f.n.x * ux + f.n.y * uy + f.n.z * uz;
        const double B = f.w.x * std::abs(ux) + f.w.y * std::abs(uy) + f.w.z * std::abs(uz) + f.m.x * RX[i] +
                         f.m.y * RY[i] + f.m.z * RZ[i];
        const int64_t ok = B > 1e-250;
        S[i] = (ok & int64_t(v > B)) - (ok & int64_t(v < -B));
    }
}

// splitmix64: a deferred subtree's random stream from the seed and the subtree's node.
uint64_t mix(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// A subtree the top of the tree left for later: its node (allocated, empty) and its fragments
// (ids in the top builder's cutter); once built, its own vertices (first the copies of the tree
// vertices it uses, `global` their ids, then its new ones), nodes, fragments and ring, merged into
// the tree in the order the subtrees were left.
struct Subtree {
    int node;
    std::vector<uint32_t> list;
    std::vector<Vertex> vertices;
    std::vector<bsp::VertexFilter> vfilters;
    std::vector<uint32_t> global;
    std::vector<BspNode> nodes;
    std::vector<BspFragment> fragments;
    std::vector<uint32_t> ring;
    size_t splits = 0;
};

// Builds the top of the tree into the tree itself, leaving the subtrees of at most `defer`
// fragments (deferred_), or one such subtree into its own arrays. Subtrees share nothing mutable,
// so they are built in parallel; the output does not depend on the number of threads.
class Builder {
public:
    // The top of the tree.
    Builder(BspTree& t, const BspOptions& opt, size_t defer)
        : t_(t), vertices_(t.vertices), vfilters_(t.vfilters), nodes_(t.nodes), fragments_(t.fragments), ring_(t.ring),
          c_(t.points, t.planes, t.filters, t.vertices, t.vfilters), opt_(opt), rng_(opt.seed), defer_(defer) {}

    // Subtree s of the top builder `top`.
    Builder(BspTree& t, Subtree& s, const Builder& top, const BspOptions& opt)
        : t_(t), vertices_(s.vertices), vfilters_(s.vfilters), nodes_(s.nodes), fragments_(s.fragments), ring_(s.ring),
          c_(t.points, t.planes, t.filters, s.vertices, s.vfilters), opt_(opt), rng_(mix(opt.seed ^ mix(uint64_t(s.node)))),
          defer_(0) {
        c_.share_lines(top.c_);
        const bsp::Cutter& tc = top.c_;
        std::vector<uint32_t>& ids = s.global;
        for (uint32_t f : s.list)
            for (uint32_t i = 0; i < tc.frags[f].count; ++i) ids.push_back(tc.fv[tc.frags[f].first + i]);
        std::sort(ids.begin(), ids.end());
        ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
        for (uint32_t g : ids) vertices_.push_back(t.vertices[g]), vfilters_.push_back(t.vfilters[g]);
        std::vector<uint32_t> local;
        for (uint32_t f : s.list) {
            const Frag& F = tc.frags[f];
            local.clear();
            for (uint32_t i = 0; i < F.count; ++i)
                local.push_back(uint32_t(std::lower_bound(ids.begin(), ids.end(), tc.fv[F.first + i]) - ids.begin()));
            c_.add_fragment(F, local.data(), tc.fc.data() + F.first, tc.boxes[f]);
        }
    }

    void add_piece(const bsp::Piece& p) { c_.add_piece(p); }
    void reserve(size_t pieces, size_t corners) {
        c_.reserve(pieces, corners);
        nodes_.reserve(2 * pieces), fragments_.reserve(2 * pieces), ring_.reserve(2 * corners + 4 * pieces);
    }
    size_t splits() const { return splits_; }
    std::vector<Subtree> deferred_;

    // Builds from a root at depth `depth0`.
    void build(int depth0) {
        if (c_.frags.empty()) return;
        struct Task {
            int node;
            std::vector<uint32_t> list;
        };
        std::vector<Task> stack;
        std::vector<uint32_t> all(c_.frags.size());
        for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
        nodes_.push_back(BspNode{});
        nodes_.back().depth = depth0;
        stack.push_back({int(nodes_.size() - 1), std::move(all)});
        std::vector<uint32_t> front, back, same, opposite;
        while (!stack.empty()) {
            Task task = std::move(stack.back());
            stack.pop_back();
            if (defer_ > 0 && task.node != 0 && task.list.size() <= defer_) {
                Subtree& s = deferred_.emplace_back();
                s.node = task.node;
                s.list = std::move(task.list);
                continue;
            }
            using H = BspOptions::Heuristic;
            const bool axis = opt_.axis_above > 0 && task.list.size() > opt_.axis_above &&
                              opt_.heuristic != H::first && opt_.heuristic != H::random;
            int32_t P = axis ? axis_plane(task.list) : -1;
            scored_all_ = false;
            const uint32_t chosen = P >= 0 ? ~0u : task.list[choose(task.list)];
            if (P < 0) P = c_.frags[chosen].plane;
            front.clear(), back.clear(), same.clear(), opposite.clear();
            c_.next_stamp();
            // The chosen candidate was scored on every fragment of the list: its exact sides are known.
            if (scored_all_)
                for (size_t i = 0; i < g_.vid.size(); ++i) c_.set_side(g_.vid[i], int(best_sign_[i]));
            auto place = [&](uint32_t f, Place p) {
                switch (p) {
                    case Place::same: same.push_back(f); break;
                    case Place::opposite: opposite.push_back(f); break;
                    case Place::front: front.push_back(f); break;
                    case Place::back: back.push_back(f); break;
                    case Place::split: {
                        auto [a, b] = c_.split(f, P);
                        front.push_back(a);
                        back.push_back(b);
                        ++splits_;
                    }
                }
            };
            const size_t n = task.list.size();
            if (n >= kParallelClassify) {
                // Classified in parallel (without the per-vertex cache), placed and cut in order.
                places_.resize(n);
                tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
                    for (size_t i = r.begin(); i < r.end(); ++i) places_[i] = classify<false>(task.list[i], P, chosen);
                });
                for (size_t i = 0; i < n; ++i) place(task.list[i], places_[i]);
            } else {
                for (uint32_t f : task.list) place(f, classify<true>(f, P, chosen));
            }
            BspNode& node = nodes_[task.node];
            node.plane = P;
            node.first = uint32_t(fragments_.size());
            node.same = uint32_t(same.size());
            node.opposite = uint32_t(opposite.size());
            for (const auto* l : {&same, &opposite})
                for (uint32_t f : *l) emit(f, task.node);
            const int depth = node.depth;
            task.list.clear();
            task.list.shrink_to_fit();
            for (auto* l : {&back, &front}) {
                if (l->empty()) continue;
                const int child = int(nodes_.size());
                nodes_.push_back(BspNode{});
                nodes_[child].depth = depth + 1;
                (l == &front ? nodes_[task.node].front : nodes_[task.node].back) = child;
                stack.push_back({child, std::move(*l)});
            }
        }
    }

    // Appends the built subtrees to the tree (this is the top builder), in order: a subtree's root
    // becomes the node it was left at, its other nodes follow the tree's; its new vertices become
    // tree vertices, one per construction (two subtrees may construct the same vertex on the
    // plane between their cells).
    Status merge(std::vector<Subtree>& subs) {
        size_t nodes = 0, fragments = 0, ring = 0, vertices = 0;
        for (const Subtree& s : subs)
            nodes += s.nodes.size(), fragments += s.fragments.size(), ring += s.ring.size(),
                vertices += s.vertices.size() - s.global.size();
        t_.nodes.reserve(t_.nodes.size() + nodes), t_.fragments.reserve(t_.fragments.size() + fragments);
        t_.ring.reserve(t_.ring.size() + ring);
        t_.vertices.reserve(t_.vertices.size() + vertices), t_.vfilters.reserve(t_.vfilters.size() + vertices);
        std::vector<uint32_t> g;
        for (Subtree& s : subs) {
            g.resize(s.vertices.size());
            for (size_t v = 0; v < s.vertices.size(); ++v)
                g[v] = v < s.global.size() ? s.global[v] : c_.intern(s.vertices[v], s.vfilters[v]);
            if (t_.vertices.size() >= (size_t(1) << 31)) return Error{"", 0, "too many vertices for the BSP"};
            const int base = int(t_.nodes.size()) - 1;
            auto id = [&](int n) { return n < 0 ? n : n == 0 ? s.node : base + n; };
            const uint32_t fbase = uint32_t(t_.fragments.size()), rbase = uint32_t(t_.ring.size());
            for (size_t n = 0; n < s.nodes.size(); ++n) {
                BspNode x = s.nodes[n];
                x.front = id(x.front), x.back = id(x.back), x.first += fbase;
                if (n == 0) t_.nodes[s.node] = x;
                else t_.nodes.push_back(x);
            }
            for (BspFragment f : s.fragments) {
                f.first += rbase, f.node = id(f.node);
                t_.fragments.push_back(f);
            }
            for (uint32_t v : s.ring) t_.ring.push_back(g[v]);
            splits_ += s.splits;
            s = Subtree{};
        }
        return Ok{};
    }

private:
    using Frag = bsp::Cutter::Frag;

    // Where fragment f goes at a node of plane P (`chosen`: the partition fragment, or ~0u for an
    // axis plane): kept at the node facing like P or the other way, in front, behind, or cut.
    // Exact: the fragment's box, then each vertex (through the per-vertex cache when `cached`).
    enum class Place : uint8_t { same, opposite, front, back, split };
    template <bool cached>
    Place classify(uint32_t f, int32_t P, uint32_t chosen) {
        const Frag& F = c_.frags[f];
        if (f == chosen || F.plane == P) return Place::same;
        if (const int b = c_.box_side(f, P); b != 2) return b > 0 ? Place::front : Place::back;
        int pos = 0, neg = 0;
        for (uint32_t i = 0; i < F.count; ++i) {
            const uint32_t v = c_.fv[F.first + i];
            const int s = cached ? c_.side(v, P) : c_.side_uncached(v, P);
            pos += s > 0;
            neg += s < 0;
        }
        if (!pos && !neg) return c_.kernel().orientation(F.plane, P) > 0 ? Place::same : Place::opposite;
        return !neg ? Place::front : !pos ? Place::back : Place::split;
    }
    std::vector<Place> places_;
    // An axis-aligned plane x_axis = x0 for a large node: along the widest axis of the fragments'
    // vertices, the bin boundary (of 64) with the fewest fragments straddling it among those that
    // leave at least 30% on each side; x0 strictly between two coordinates of the fragments'
    // vertices. Its three points (x0, 0, 0), (x0, 1, 0), (x0, 0, 1) (for x; the others by
    // rotation) are exact doubles appended to the tree's points, its normal the exact unit axis:
    // the kernel decides every side exactly, as for a facet's plane. The doubles only choose the
    // plane. Returns -1 when no boundary qualifies (then a fragment's plane is chosen).
    int32_t axis_plane(const std::vector<uint32_t>& list) {
        boxes_.resize(list.size());
        auto boxes = [&](size_t i0, size_t i1) {
            for (size_t i = i0; i < i1; ++i) {
                const Frag& F = c_.frags[list[i]];
                Bounds b;
                for (uint32_t k = 0; k < F.count; ++k) b.add(vfilters_[c_.fv[F.first + k]].c);
                boxes_[i] = b;
            }
        };
        if (list.size() >= kParallelClassify)
            tbb::parallel_for(tbb::blocked_range<size_t>(0, list.size(), 1024),
                              [&](const tbb::blocked_range<size_t>& r) { boxes(r.begin(), r.end()); });
        else
            boxes(0, list.size());
        Bounds all;
        for (const Bounds& b : boxes_) all.add(b.lo), all.add(b.hi);
        const Vec3 ext = all.size();
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
        const double lo = all.lo[axis], w = ext[axis];
        if (!(w > 0) || !std::isfinite(w)) return -1;
        constexpr int B = 64;
        long starts[B + 1] = {}, ends[B + 1] = {};
        auto bin = [&](double x) { return std::clamp(int((x - lo) / w * B), 0, B - 1); };
        for (const Bounds& b : boxes_) ++starts[bin(b.lo[axis])], ++ends[bin(b.hi[axis])];
        // Boundary k (between bins k-1 and k): left = boxes ending before bin k, straddling = started
        // before k and not ended before k.
        long best = -1, best_cost = 0, begun = 0, ended = 0;
        const long n = long(list.size());
        for (int k = 1; k < B; ++k) {
            begun += starts[k - 1], ended += ends[k - 1];
            const long straddle = begun - ended, left = ended, right = n - begun;
            if (left < 3 * n / 10 || right < 3 * n / 10) continue;
            if (best < 0 || straddle < best_cost) best = k, best_cost = straddle;
        }
        if (best < 0) return -1;
        double x0 = lo + w * double(best) / B;
        // Strictly between two coordinates of the fragments' vertices.
        double below = -std::numeric_limits<double>::infinity(), above = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < list.size(); ++i) {
            // A box on one side gives its extreme coordinate there; a straddling one, its vertices'.
            if (boxes_[i].hi[axis] <= x0) {
                below = std::max(below, boxes_[i].hi[axis]);
                continue;
            }
            if (boxes_[i].lo[axis] > x0) {
                above = std::min(above, boxes_[i].lo[axis]);
                continue;
            }
            const Frag& F = c_.frags[list[i]];
            for (uint32_t k = 0; k < F.count; ++k) {
                const double x = vfilters_[c_.fv[F.first + k]].c[axis];
                if (x <= x0) below = std::max(below, x);
                else above = std::min(above, x);
            }
        }
        if (!std::isfinite(below) || !std::isfinite(above)) return -1;
        x0 = below + (above - below) / 2;
        if (!(x0 > below && x0 < above)) return -1;
        Vec3 a(0), b(0), c(0);
        a[axis] = b[axis] = c[axis] = x0;
        b[(axis + 1) % 3] = 1;
        c[(axis + 2) % 3] = 1;
        const int32_t ia = int32_t(t_.points.size());
        t_.points.push_back(a), t_.points.push_back(b), t_.points.push_back(c);
        t_.planes.push_back({ia, ia + 1, ia + 2});
        t_.filters.push_back(bsp::plane_filter(a, b, c));
        ++t_.stats.axis_planes;
        return int32_t(t_.planes.size() - 1);
    }
    std::vector<Bounds> boxes_;

    void emit(uint32_t f, int node) {
        const Frag& F = c_.frags[f];
        fragments_.push_back({F.facet, F.plane, uint32_t(ring_.size()), F.count, node});
        ring_.insert(ring_.end(), c_.fv.begin() + F.first, c_.fv.begin() + F.first + F.count);
    }

    struct Score {
        size_t splits = 0;
        long imbalance = 0;
    };

    // The fragments of `list` a candidate is scored on: all, or an evenly spaced sample.
    const std::vector<uint32_t>& sample(const std::vector<uint32_t>& list) {
        const size_t m = std::max(opt_.sample, size_t(opt_.sample_fraction * double(list.size())));
        if (list.size() <= m) return list;
        sample_.clear();
        const size_t n = list.size(), start = rng_() % n;
        for (size_t i = 0; i < m; ++i) sample_.push_back(list[(start + i * n / m) % n]);
        return sample_;
    }

    // The fragments a node's candidates are scored on, gathered once: their distinct vertices
    // (filter boxes in columns, so that the static filter of a plane runs over them in one
    // branch-free loop) and, per fragment, its plane and its vertices' positions in the columns.
    struct Gathered {
        std::vector<double> x, y, z, rx, ry, rz;
        std::vector<uint32_t> vid;             // tree vertex of each column entry
        std::vector<uint32_t> ref, begin;      // fragment j: columns ref[begin[j], begin[j + 1])
        std::vector<int32_t> plane;
    } g_;
    std::vector<uint64_t> where_;  // per tree vertex: gather stamp << 32 | column
    uint32_t gather_stamp_ = 0;

    void gather(const std::vector<uint32_t>& frags) {
        Gathered& g = g_;
        for (auto* v : {&g.x, &g.y, &g.z, &g.rx, &g.ry, &g.rz}) v->clear();
        g.vid.clear(), g.ref.clear(), g.begin.clear(), g.plane.clear();
        if (where_.size() < vertices_.size()) where_.resize(vertices_.size() + vertices_.size() / 2, 0);
        if (++gather_stamp_ == 0) std::fill(where_.begin(), where_.end(), 0), gather_stamp_ = 1;
        for (uint32_t f : frags) {
            const Frag& F = c_.frags[f];
            g.begin.push_back(uint32_t(g.ref.size()));
            g.plane.push_back(F.plane);
            for (uint32_t i = 0; i < F.count; ++i) {
                const uint32_t v = c_.fv[F.first + i];
                uint64_t& w = where_[v];
                if (uint32_t(w >> 32) != gather_stamp_) {
                    w = uint64_t(gather_stamp_) << 32 | uint32_t(g.vid.size());
                    const bsp::VertexFilter& vf = vfilters_[v];
                    g.x.push_back(vf.c.x), g.y.push_back(vf.c.y), g.z.push_back(vf.c.z);
                    g.rx.push_back(vf.r.x), g.ry.push_back(vf.r.y), g.rz.push_back(vf.r.z);
                    g.vid.push_back(v);
                }
                g.ref.push_back(uint32_t(w));
            }
        }
        g.begin.push_back(uint32_t(g.ref.size()));
    }

    // The exact side of every gathered vertex with respect to plane P (the static filter of
    // bsp::filtered_side over the columns, the kernel where it cannot decide), then the splits
    // and |front - back| of P over the gathered fragments (those on P itself not counted).
    Score score(int32_t P, std::vector<int64_t>& sg) {
        const bsp::PlaneFilter f = t_.filters[P];
        const Vec3 a = t_.points[t_.planes[P].a];
        const Gathered& g = g_;
        const size_t nv = g.vid.size();
        sg.resize(nv);
        int64_t* S = sg.data();
        filter_sides(f, a, g.x.data(), g.y.data(), g.z.data(), g.rx.data(), g.ry.data(), g.rz.data(), S, nv);
        for (size_t i = 0; i < nv; ++i)
            if (S[i] == 0) S[i] = c_.kernel().side(g.vid[i], P);
        // Per fragment (not on P itself): cut, in front or behind; branch-free (the outcomes are
        // unpredictable).
        Score s;
        long front = 0, back = 0;
        size_t splits = 0;
        const size_t nf = g.plane.size();
        const uint32_t* ref = g.ref.data();
        for (size_t j = 0; j < nf; ++j) {
            int64_t pos = 0, neg = 0;
            for (uint32_t k = g.begin[j], e = g.begin[j + 1]; k < e; ++k) {
                const int64_t x = S[ref[k]];
                pos |= x > 0, neg |= x < 0;
            }
            const int64_t counted = g.plane[j] != P;
            splits += size_t(counted & pos & neg);
            front += counted & pos & (neg ^ 1);
            back += counted & neg & (pos ^ 1);
        }
        s.splits = splits;
        s.imbalance = std::abs(front - back);
        return s;
    }
    std::vector<int64_t> sign_, best_sign_;
    bool scored_all_ = false;  // choose() scored the whole list: best_sign_ holds the chosen plane's sides

    // minsplit: fewest splits, then the smaller imbalance. balanced: the smallest
    // splits + weight |front - back| (balance, without paying for it with many fragments).
    bool better(const Score& a, const Score& b, bool by_splits) const {
        if (by_splits) return a.splits < b.splits || (a.splits == b.splits && a.imbalance < b.imbalance);
        const double sa = double(a.splits) + opt_.weight * double(a.imbalance);
        const double sb = double(b.splits) + opt_.weight * double(b.imbalance);
        return sa < sb || (sa == sb && a.splits < b.splits);
    }

    // Index in `list` of the partition fragment.
    size_t choose(const std::vector<uint32_t>& list) {
        const size_t n = list.size();
        using H = BspOptions::Heuristic;
        if (n == 1 || opt_.heuristic == H::first) return 0;
        if (opt_.heuristic == H::random) return rng_() % n;
        // A free split (Paterson & Yao 1990): a fragment bounded by ancestor planes only is the
        // whole cross-section of its cell, so its plane cuts no fragment that does not pierce it.
        for (size_t i = 0; i < n; ++i)
            if (c_.frags[list[i]].lines == 0) return i;
        const bool by_splits = opt_.heuristic == H::minsplit;
        const size_t k = std::min<size_t>(std::max(opt_.k, 1), n);
        std::vector<size_t> cand(k);
        for (size_t i = 0; i < k; ++i) cand[i] = k == n ? i : rng_() % n;
        const std::vector<uint32_t>& on = sample(list);
        gather(on);
        size_t best = cand[0];
        Score best_s{~size_t(0), 0};
        for (size_t c : cand) {
            const Score s = score(c_.frags[list[c]].plane, sign_);
            if (c == cand[0] || better(s, best_s, by_splits)) best = c, best_s = s, std::swap(sign_, best_sign_);
        }
        scored_all_ = &on == &list;
        return best;
    }

    BspTree& t_;  // points, planes and filters (the top builder adds axis planes); the top's output
    std::vector<Vertex>& vertices_;
    std::vector<bsp::VertexFilter>& vfilters_;
    std::vector<BspNode>& nodes_;
    std::vector<BspFragment>& fragments_;
    std::vector<uint32_t>& ring_;
    bsp::Cutter c_;
    BspOptions opt_;
    std::mt19937_64 rng_;
    size_t defer_;
    size_t splits_ = 0;
    std::vector<uint32_t> sample_;
};

// Lexicographic order of points.
bool lex(const Vec3& a, const Vec3& b) { return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z))); }

// The constructed vertices that must be rounded from their exact value: those whose filter box is
// unbounded or meets the box of another vertex (then two constructions may be one exact point).
// Input points are exact doubles and two of them never coincide (deduplicated).
std::vector<char> needs_exact(const BspTree& t) {
    const size_t n = t.vertices.size();
    std::vector<char> ex(n, 0);
    std::vector<uint32_t> cons, in;
    for (uint32_t v = 0; v < n; ++v) {
        if (t.vertices[v].kind == Vertex::input) {
            in.push_back(v);
            continue;
        }
        cons.push_back(v);
        const Vec3& r = t.vfilters[v].r;
        if (!(r.x < 1e300 && r.y < 1e300 && r.z < 1e300)) ex[v] = 1;  // unbounded (or NaN)
        // A wide box (an ill-conditioned construction: nearly parallel planes, a segment nearly in
        // the plane) has a centre far from the exact point: it is rounded exactly too.
        const Vec3& c = t.vfilters[v].c;
        const double size = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z), 1e-300});
        if (std::max({r.x, r.y, r.z}) > 0x1p-44 * size) ex[v] = 1;
    }
    auto lo = [&](uint32_t v) { return t.vfilters[v].c - t.vfilters[v].r; };
    auto hi = [&](uint32_t v) { return t.vfilters[v].c + t.vfilters[v].r; };
    const double inf = std::numeric_limits<double>::infinity();

    // Constructed against input points: a range search in the lexicographic order, group by group
    // (a box wider than 64 groups is rounded exactly).
    auto P = [&](uint32_t v) -> const Vec3& { return t.vfilters[v].c; };
    tbb::parallel_sort(in.begin(), in.end(), [&](uint32_t a, uint32_t b) { return lex(P(a), P(b)); });
    auto first_not_before = [&](size_t b, size_t e, const Vec3& key) {
        return size_t(std::lower_bound(in.begin() + b, in.begin() + e, key, [&](uint32_t v, const Vec3& k) { return lex(P(v), k); }) - in.begin());
    };
    auto first_after = [&](size_t b, size_t e, const Vec3& key) {
        return size_t(std::upper_bound(in.begin() + b, in.begin() + e, key, [&](const Vec3& k, uint32_t v) { return lex(k, P(v)); }) - in.begin());
    };
    // Each constructed vertex alone (it writes its own flag only): in parallel.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, cons.size(), 4096), [&](const tbb::blocked_range<size_t>& range) {
        for (size_t ci = range.begin(); ci < range.end(); ++ci) {
            const uint32_t c = cons[ci];
            if (ex[c]) continue;
            const Vec3 l = lo(c), h = hi(c);
            int groups = 0;
            for (size_t i = first_not_before(0, in.size(), {l.x, -inf, -inf}); i < in.size() && P(in[i]).x <= h.x && !ex[c];) {
                const double x = P(in[i]).x;
                const size_t xe = first_after(i, in.size(), {x, inf, inf});
                for (size_t j = first_not_before(i, xe, {x, l.y, -inf}); j < xe && P(in[j]).y <= h.y && !ex[c];) {
                    const double y = P(in[j]).y;
                    const size_t ye = first_after(j, xe, {x, y, inf});
                    const size_t k = first_not_before(j, ye, {x, y, l.z});
                    if ((k < ye && P(in[k]).z <= h.z) || ++groups > 64) ex[c] = 1;
                    j = ye;
                }
                if (++groups > 64) ex[c] = 1;
                i = xe;
            }
        }
    });

    // Constructed against constructed: a sweep along the axis where the boxes spread most; past a
    // budget of comparisons (many boxes in one slab), every constructed vertex is rounded exactly.
    int axis = 0;
    {
        Bounds b;
        for (uint32_t c : cons)
            if (t.vfilters[c].r.x < 1e300) b.add(t.vfilters[c].c);
        const Vec3 s = b.size();
        axis = s.x >= s.y && s.x >= s.z ? 0 : s.y >= s.z ? 1 : 2;
    }
    tbb::parallel_sort(cons.begin(), cons.end(), [&](uint32_t a, uint32_t b) { return lo(a)[axis] < lo(b)[axis] || (lo(a)[axis] == lo(b)[axis] && a < b); });
    size_t budget = 64 * cons.size() + 1000000;
    for (size_t i = 0; i < cons.size(); ++i) {
        const uint32_t a = cons[i];
        const Vec3 la = lo(a), ha = hi(a);
        for (size_t j = i + 1; j < cons.size() && lo(cons[j])[axis] <= ha[axis]; ++j) {
            if (budget-- == 0) {
                for (uint32_t c : cons) ex[c] = 1;
                return ex;
            }
            const Vec3 lb = lo(cons[j]), hb = hi(cons[j]);
            if (lb.x <= ha.x && la.x <= hb.x && lb.y <= ha.y && la.y <= hb.y && lb.z <= ha.z && la.z <= hb.z)
                ex[a] = ex[cons[j]] = 1;
        }
    }
    return ex;
}

}  // namespace

Result<BspTree> build_bsp(const Scene& scene, const BspOptions& options) {
    BspTree t;
    t.options = options;
    auto t0 = std::chrono::steady_clock::now();
    std::vector<bsp::Piece> pieces;
    if (Status s = bsp::prepare_pieces(scene, t, pieces); !s) return s.error();
    for (uint32_t i = 0; i < t.points.size(); ++i) {
        t.vertices.push_back({Vertex::input, int32_t(i), 0, 0});
        t.vfilters.push_back({t.points[i], Vec3(0)});
    }
    t.stats.time_prepare = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    {
        // Subtrees of at most this many fragments are built in parallel: never more than the
        // axis-plane threshold, so that only the top builder adds planes.
        const size_t defer = options.axis_above > 0 ? std::min<size_t>(options.axis_above, kDefer) : kDefer;
        Builder b(t, options, defer);
        size_t corners = 0;
        for (const bsp::Piece& p : pieces) corners += p.ring.size();
        b.reserve(pieces.size(), corners);
        for (const bsp::Piece& p : pieces) b.add_piece(p);
        pieces.clear();
        b.build(0);
        if (t.vertices.size() >= (size_t(1) << 31)) return Error{"", 0, "too many vertices for the BSP"};
        std::vector<Subtree> subs = std::move(b.deferred_);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, subs.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i < r.end(); ++i) {
                Builder sb(t, subs[i], b, options);
                sb.build(t.nodes[subs[i].node].depth);
                subs[i].splits = sb.splits();
            }
        });
        if (Status s = b.merge(subs); !s) return s.error();
        t.stats.splits += b.splits();
    }
    t.stats.time_build = seconds_since(t0);

    // Doubles for drawing. A vertex whose filter box meets no other vertex's box is the only
    // vertex at its exact point: the box centre is its double. Vertices whose boxes meet (possibly
    // one exact point reached by two constructions) are rounded from their exact rational value,
    // so equal points get equal doubles.
    t0 = std::chrono::steady_clock::now();
    t.rounded.resize(t.vertices.size());
    const std::vector<char> exact = needs_exact(t);
    const Kernel k(t);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, t.vertices.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t v = r.begin(); v < r.end(); ++v)
            t.rounded[v] = exact[v] ? k.rounded(uint32_t(v)) : t.vfilters[v].c;
    });
    t.stats.rounded_exactly = size_t(std::count(exact.begin(), exact.end(), char(1)));
    t.stats.time_round = seconds_since(t0);

    t.stats.vertices = t.vertices.size();
    double sum = 0;
    for (const BspNode& n : t.nodes) {
        t.stats.depth_max = std::max(t.stats.depth_max, n.depth);
        sum += n.depth;
    }
    t.stats.depth_mean = t.nodes.empty() ? 0 : sum / double(t.nodes.size());
    return t;
}

}  // namespace avis
