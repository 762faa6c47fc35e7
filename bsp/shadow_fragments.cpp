// The shadow-volume BSP of each light and the lit/shadowed fragments it gives every facet
// (bsp/shadow_fragments.hpp), and the Shadows of a camera over them.
#include "bsp/shadow_fragments.hpp"

#include "bsp/internal/cutter.hpp"
#include "bsp/kernel.hpp"
#include "bsp/prepare.hpp"
#include "core/project.hpp"
#include "core/render.hpp"
#include "core/shading.hpp"
#include "core/exact/halfplane.hpp"
#include "core/exact/visible_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_map>

namespace avis {
namespace {

using bsp::Cutter;
using bsp::Piece;
using bsp::Vertex;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr int32_t kOut = -1, kIn = -2;  // leaves of the shadow-volume tree

// A node: the open half-space of `plane` on side `in` (+1 front, -1 back) leads to child[0], the
// rest (the other side and the plane itself) to child[1].
struct SvNode {
    int32_t plane;
    int in;
    int32_t child[2];
};

// A piece's volume: its cone planes and its own plane, each with the side (+1 front, -1 back)
// that is inside.
struct Volume {
    const std::pair<int32_t, int>* planes = nullptr;
    uint32_t count = 0;
};

class ShadowTree {
public:
    // `light`: the light's input point, or for a directional light (`directional`) the input
    // "point" holding its direction towards the light.
    ShadowTree(BspTree& t, int32_t light, bool directional)
        : t_(t), light_(light), directional_(directional), cut_(t.points, t.planes, t.filters, t.vertices, t.vfilters) {}

    // The cone planes of piece p (through the light, or parallel to a directional light's
    // direction, and each edge, oriented with the piece inside) and its plane's far side; false
    // when the light is in the piece's plane (it casts nothing; no edge line then holds it).
    bool volume(const Piece& p, std::vector<std::pair<int32_t, int>>& planes) {
        planes.clear();
        const bsp::Kernel& k = cut_.kernel();
        const int sl = directional_ ? k.side_direction(t_.points[light_], p.plane) : k.side(t_.points[light_], p.plane);
        if (sl == 0) return false;
        const size_t n = p.ring.size();
        for (size_t i = 0; i < n; ++i) {
            const int32_t P = cone_plane(p.ring[i], p.ring[(i + 1) % n]);
            int in = 0;
            for (size_t q = 2; q < n && in == 0; ++q) in = k.side(t_.points[p.ring[(i + q) % n]], P);
            if (in == 0) return false;  // a flat piece
            planes.push_back({P, in});
        }
        planes.push_back({p.plane, -sl});
        return true;
    }

    // Room for the records and fragments of `pieces` pieces (measured on bumpy spheres: about 16
    // records, 60 fragment vertices and 9 cut vertices per piece), so that the large arrays are
    // not copied as they grow; beyond 2^20 pieces they grow as they fill.
    void reserve(size_t pieces) {
        pieces = std::min<size_t>(pieces, size_t(1) << 20);
        rec_.reserve(16 * pieces);
        cut_.frags.reserve(16 * pieces);
        cut_.fv.reserve(64 * pieces);
        cut_.fc.reserve(64 * pieces);
    }

    // The partition of space into cells (nodes whose planes hold the light or, for a directional
    // light, its direction; their leaves "out"): copied to the top of the tree.
    void set_partition(const std::vector<SvNode>& nodes, int32_t root) {
        nodes_ = nodes;
        root_ = root;
        partition_ = nodes_.size();
    }

    // Filters piece `p` down the partition: each fragment waits at the cell leaf it reaches (its
    // slot, state kPending). Returns the piece's root record.
    uint32_t add(const Piece& p) {
        const uint32_t r = uint32_t(rec_.size());
        const size_t v0 = visits_;
        rec_.push_back({cut_.add_piece(p), -1, -1, kPending, -1, 0});
        descend(r, -1, 0, nullptr, kPending);
        insert_visits_ += visits_ - v0;
        return r;
    }

    // The records waiting at a cell leaf, from record `from` on: (cell slot key, record).
    void pending(uint32_t from, std::vector<std::pair<int64_t, uint32_t>>& out) const {
        for (size_t r = from; r < rec_.size(); ++r)
            if (rec_[r].state == kPending) out.push_back({slot_key(rec_[r].node, rec_[r].side), uint32_t(r)});
    }

    // One cell: its waiting records in insertion order, each with its piece's volume (null: the
    // piece casts nothing). Pass 1: each caster's fragment filtered down the cell's tree from the
    // cell's slot, its volume attached at every "out" leaf it reaches; fragments at "in" leaves are
    // shadowed for good (the tree only grows at "out" leaves), those at "out" leaves keep their
    // slot. Pass 2: every fragment left at an "out" leaf continues from its slot (its cell is
    // unchanged, only the subtree grown there is new) to a final state. The cell's nodes are then
    // dropped (no other cell reaches them).
    void run_cell(const std::vector<uint32_t>& recs, const std::vector<const Volume*>& vol) {
        if (recs.empty()) return;
        const size_t first_node = nodes_.size(), v0 = visits_;
        const uint32_t first_rec = uint32_t(rec_.size());
        const int32_t node = rec_[recs[0]].node;
        const int side = rec_[recs[0]].side;
        for (size_t k = 0; k < recs.size(); ++k)
            if (vol[k]) descend(recs[k], rec_[recs[k]].node, rec_[recs[k]].side, vol[k], kPending);
        insert_visits_ += visits_ - v0;
        for (uint32_t r : recs)
            if (rec_[r].state == kPending) descend(r, rec_[r].node, rec_[r].side, nullptr, kLit);
        for (size_t r = first_rec; r < rec_.size(); ++r)
            if (rec_[r].state == kPending) descend(uint32_t(r), rec_[r].node, rec_[r].side, nullptr, kLit);
        total_nodes_ += nodes_.size() - first_node;
        nodes_.resize(first_node);
        if (node < 0) root_ = kOut;
        else nodes_[node].child[side] = kOut;
    }

    // Calls visit(fragment, in_shadow) for the fragments of the piece of root record `root` after
    // every cell, a split undone where both sides of it ended in the same state (a cut that
    // separates nothing adds no fragment).
    template <class Visit>
    void fragments(uint32_t root, Visit&& visit) {
        emit_.assign(1, root);
        while (!emit_.empty()) {
            const Rec x = rec_[emit_.back()];
            emit_.pop_back();
            if (x.state != kMixed) {
                visit(x.frag, x.state == kShadowed);
            } else {
                emit_.push_back(uint32_t(x.c1));
                emit_.push_back(uint32_t(x.c0));
            }
        }
    }

    // After every cell: the state of every split record from its children's (children come after
    // their parent, so backwards).
    void resolve() {
        for (size_t r = rec_.size(); r-- > 0;) {
            Rec& x = rec_[r];
            if (x.c0 < 0) continue;
            const int s0 = rec_[size_t(x.c0)].state, s1 = rec_[size_t(x.c1)].state;
            x.state = s0 == s1 ? s0 : kMixed;
        }
    }

    size_t visits() const { return visits_; }
    size_t insert_visits() const { return insert_visits_; }
    Cutter& cutter() { return cut_; }
    size_t nodes() const { return partition_ + total_nodes_; }
    static int64_t slot_key(int32_t node, int side) { return (int64_t(node) + 1) * 2 + side; }

private:
    static constexpr int kLit = 0, kShadowed = 1, kMixed = 2, kPending = 3;

    // Filters the fragment of record `rec` from slot (node, side) (node -1: the root); a
    // fragment at an "out" leaf gets state `out` (kPending keeps the slot).
    void descend(uint32_t rec, int32_t node, int side, const Volume* vol, int out) {
        stack_.clear();
        stack_.push_back({rec, node, side});
        while (!stack_.empty()) {
            const Item it = stack_.back();
            stack_.pop_back();
            const uint32_t frag = rec_[it.rec].frag;
            const int32_t at = it.node < 0 ? root_ : nodes_[it.node].child[it.side];
            ++visits_;
            if (at == kIn) {
                rec_[it.rec].state = kShadowed;
                continue;
            }
            if (at == kOut) {
                Rec& x = rec_[it.rec];
                x.state = out;
                x.node = it.node;
                x.side = it.side;
                if (vol) attach(it.node, it.side, *vol);
                continue;
            }
            const SvNode nd = nodes_[at];
            const int c = classify(frag, nd.plane, nd.in);
            if (c != 0) {
                stack_.push_back({it.rec, at, c > 0 ? 0 : 1});
                continue;
            }
            const auto [front, back] = cut_.split(frag, nd.plane);
            const int32_t in = int32_t(rec_.size()), o = in + 1;
            rec_[it.rec].c0 = in;
            rec_[it.rec].c1 = o;
            rec_[it.rec].state = kMixed;
            rec_.push_back({nd.in > 0 ? front : back, -1, -1, kMixed, -1, 0});
            rec_.push_back({nd.in > 0 ? back : front, -1, -1, kMixed, -1, 0});
            stack_.push_back({uint32_t(o), at, 1});
            stack_.push_back({uint32_t(in), at, 0});
        }
    }

    struct Item {
        uint32_t rec;
        int32_t node;  // parent node, -1: the root slot
        int side;
    };
    // A fragment of a piece: split into c0 (inside) and c1, or at a leaf (node, side: its slot).
    struct Rec {
        uint32_t frag;
        int32_t c0, c1;
        int state;
        int32_t node;
        int side;
    };

    // The cone plane of the edge (a, b), one per undirected edge: the pieces sharing an edge share
    // its plane (each orients it by its own `in`), so a vertex cut by it is on it for the kernel
    // without arithmetic (the two orientations as two planes needed an exact test per vertex).
    int32_t cone_plane(int32_t a, int32_t b) {
        if (a > b) std::swap(a, b);
        const uint64_t key = uint64_t(uint32_t(a)) << 32 | uint32_t(b);
        auto [it, fresh] = cone_.try_emplace(key, 0);
        if (fresh) it->second = directional_ ? add_plane(a, b, -1 - light_) : add_plane(light_, a, b);
        return it->second;
    }

    int32_t add_plane(int32_t a, int32_t b, int32_t c) {
        t_.planes.push_back({a, b, c});
        t_.filters.push_back(c >= 0 ? bsp::plane_filter(t_.points[a], t_.points[b], t_.points[c])
                                    : bsp::plane_filter_direction(t_.points[a], t_.points[b], t_.points[-1 - c]));
        return int32_t(t_.planes.size() - 1);
    }

    // +1: fragment f is in the open half-space (P, in); -1: it is not (on the plane included);
    // 0: P cuts it.
    int classify(uint32_t f, int32_t P, int in) {
        cut_.next_stamp();
        const Cutter::Frag& F = cut_.frags[f];
        bool pos = false, neg = false;
        for (uint32_t k = 0; k < F.count; ++k) {
            const int s = cut_.side(cut_.fv[F.first + k], P) * in;
            pos |= s > 0;
            neg |= s < 0;
        }
        if (pos && neg) return 0;
        return pos ? 1 : -1;
    }

    void attach(int32_t node, int side, const Volume& vol) {
        const int32_t first = int32_t(nodes_.size());
        for (uint32_t i = 0; i < vol.count; ++i) {
            const bool last = i + 1 == vol.count;
            nodes_.push_back({vol.planes[i].first, vol.planes[i].second, {last ? kIn : int32_t(nodes_.size() + 1), kOut}});
        }
        if (node < 0) root_ = first;
        else nodes_[node].child[side] = first;
    }

    BspTree& t_;
    int32_t light_;
    bool directional_;
    Cutter cut_;
    std::vector<SvNode> nodes_;
    int32_t root_ = kOut;
    std::vector<Item> stack_;
    std::vector<Rec> rec_;
    std::vector<uint32_t> emit_;
    std::unordered_map<uint64_t, int32_t> cone_;  // undirected edge -> its cone plane
    size_t visits_ = 0, insert_visits_ = 0, partition_ = 0, total_nodes_ = 0;
};

// The partition of space into cells for the shadow trees: a kd-tree of planes through the light
// (for a directional light, parallel to its direction), split at the median of the pieces'
// representatives (the centroid's direction from the light, or the centroid across the light's
// direction) until a cell has at most LightPassOptions::cell_pieces pieces. Along a ray from the light no such plane is
// crossed, so the part of a piece's volume in a cell is the volume of the piece's part in that
// cell: each cell is a shadow problem of its own, with a tree of its own size. The planes are a
// choice (their points are rounded doubles appended to the input points); the cut of the pieces by
// them is exact like every other.
class Partition {
public:
    Partition(BspTree& t, int32_t light, bool directional, size_t cell_pieces)
        : t_(t), light_(light), directional_(directional), cell_(std::max<size_t>(cell_pieces, 1)) {}

    // Builds the cells for `rep` (one representative per piece); returns the root (-1: one cell).
    int32_t build(const std::vector<Vec3>& rep, double scale) {
        s_ = scale;
        const Vec3 L = t_.points[light_];
        if (directional_) {
            // e2 and e1 across the direction, e1 = e2 x D.
            const Vec3 D = glm::normalize(L);
            const Vec3 a = std::abs(D.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
            e2_ = glm::normalize(glm::cross(D, a));
            e1_ = glm::normalize(glm::cross(e2_, D));
        }
        ids_.resize(rep.size());
        std::iota(ids_.begin(), ids_.end(), 0u);
        int32_t root = -1;
        struct Task {
            uint32_t b, e;
            int32_t parent;
            int side, level;
            int sign[3];
        };
        std::vector<Task> stack{{0, uint32_t(rep.size()), -1, 0, 0, {1, 1, 1}}};
        while (!stack.empty()) {
            const Task k = stack.back();
            stack.pop_back();
            if (k.e - k.b <= cell_ || k.level >= 48) continue;
            int axis = -1;
            const int32_t P = directional_ ? parallel_plane(rep, k.b, k.e) : k.level < 3 ? axis_plane(axis = k.level)
                                                                                        : cone_plane(rep, k.b, k.e, k.sign);
            if (P < 0) continue;
            const Vec3& A = t_.points[t_.planes[P].a];
            const Vec3 n = directional_ ? glm::cross(t_.points[t_.planes[P].b] - A, L)
                                        : glm::cross(t_.points[t_.planes[P].b] - A, t_.points[t_.planes[P].c] - A);
            const Vec3 o = directional_ ? A : Vec3(0);  // representatives of a point light are directions
            const auto mid = std::partition(ids_.begin() + k.b, ids_.begin() + k.e,
                                            [&](uint32_t i) { return glm::dot(n, rep[i] - o) > 0; });
            const uint32_t m = uint32_t(mid - ids_.begin());
            if (m == k.b || m == k.e) {
                if (axis >= 0) {  // every representative in one half: the next axis
                    Task next = k;
                    ++next.level;
                    if (m == k.b) next.sign[axis] = -1;
                    stack.push_back(next);
                }
                continue;
            }
            const int32_t node = int32_t(nodes.size());
            nodes.push_back({P, 1, {kOut, kOut}});
            if (k.parent < 0) root = node;
            else nodes[size_t(k.parent)].child[k.side] = node;
            Task front{k.b, m, node, 0, k.level + 1, {k.sign[0], k.sign[1], k.sign[2]}};
            Task back{m, k.e, node, 1, k.level + 1, {k.sign[0], k.sign[1], k.sign[2]}};
            if (axis >= 0) back.sign[axis] = -1;
            stack.push_back(back);
            stack.push_back(front);
        }
        return root;
    }

    std::vector<SvNode> nodes;

private:
    int32_t point(const Vec3& p) {
        t_.points.push_back(p);
        return int32_t(t_.points.size() - 1);
    }

    // The plane through a, b, c (c < 0: through a, b parallel to the direction -1 - c), or -1
    // when its filter cannot certify a normal (nearly degenerate points).
    int32_t plane(int32_t a, int32_t b, int32_t c) {
        const bsp::PlaneFilter f = c >= 0 ? bsp::plane_filter(t_.points[a], t_.points[b], t_.points[c])
                                          : bsp::plane_filter_direction(t_.points[a], t_.points[b], t_.points[-1 - c]);
        if (!(std::abs(f.n.x) > f.r.x || std::abs(f.n.y) > f.r.y || std::abs(f.n.z) > f.r.z)) return -1;
        t_.planes.push_back({a, b, c});
        t_.filters.push_back(f);
        return int32_t(t_.planes.size() - 1);
    }

    // The plane x_axis = L_axis, through the light and two points offset along the other axes
    // (front: the positive side).
    int32_t axis_plane(int axis) {
        if (axis_[axis] >= 0) return axis_[axis];
        const Vec3 L = t_.points[light_];
        Vec3 u(0), v(0);
        u[(axis + 1) % 3] = s_;
        v[(axis + 2) % 3] = s_;
        return axis_[axis] = plane(light_, point(L + u), point(L + v));
    }

    // Within an octant (signs `sg`): the planes through the light holding axis k, at the median of
    // t = |d_j| / (|d_i| + |d_j|) ((k, i, j) cyclic), the family with the widest spread of t.
    int32_t cone_plane(const std::vector<Vec3>& rep, uint32_t b, uint32_t e, const int sg[3]) {
        auto param = [&](const Vec3& d, int k) {
            const double x = std::abs(d[(k + 1) % 3]), y = std::abs(d[(k + 2) % 3]);
            return x + y > 0 ? y / (x + y) : 0.5;
        };
        int best = -1;
        double spread = 1e-12;
        for (int k = 0; k < 3; ++k) {
            double lo = 1, hi = 0;
            for (uint32_t q = b; q < e; ++q) {
                const double t = param(rep[ids_[q]], k);
                lo = std::min(lo, t), hi = std::max(hi, t);
            }
            if (hi - lo > spread) spread = hi - lo, best = k;
        }
        if (best < 0) return -1;
        const auto mid = ids_.begin() + (b + e) / 2;
        std::nth_element(ids_.begin() + b, mid, ids_.begin() + e,
                         [&](uint32_t x, uint32_t y) { return param(rep[x], best) < param(rep[y], best); });
        const double t = param(rep[*mid], best);
        const int i = (best + 1) % 3, j = (best + 2) % 3;
        const Vec3 L = t_.points[light_];
        Vec3 u(0), w(0);
        u[best] = s_;
        w[i] = s_ * sg[j] * (1 - t);
        w[j] = s_ * sg[i] * t;
        return plane(light_, point(L + u), point(L + w));  // normal (L + u - L) x w: t' > t in front
    }

    // A directional light: the plane parallel to it holding e2 (or e1) at the median of the
    // representatives' e1 (or e2) coordinate, the one with the widest spread.
    int32_t parallel_plane(const std::vector<Vec3>& rep, uint32_t b, uint32_t e) {
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        for (uint32_t q = b; q < e; ++q) {
            const double c[2] = {glm::dot(rep[ids_[q]], e1_), glm::dot(rep[ids_[q]], e2_)};
            for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
        }
        const int a = hi[1] - lo[1] > hi[0] - lo[0] ? 1 : 0;
        if (!(hi[a] > lo[a])) return -1;
        const Vec3 dir = a == 0 ? e1_ : e2_, along = a == 0 ? e2_ : e1_;
        const auto mid = ids_.begin() + (b + e) / 2;
        std::nth_element(ids_.begin() + b, mid, ids_.begin() + e,
                         [&](uint32_t x, uint32_t y) { return glm::dot(rep[x], dir) < glm::dot(rep[y], dir); });
        const Vec3 p0 = glm::dot(rep[*mid], dir) * dir;
        return plane(point(p0), point(p0 + s_ * along), -1 - light_);
    }

    BspTree& t_;
    int32_t light_;
    bool directional_;
    size_t cell_;
    double s_ = 1;
    Vec3 e1_{0}, e2_{0};
    int32_t axis_[3] = {-1, -1, -1};
    std::vector<uint32_t> ids_;
};

}  // namespace

Result<LightFragments> light_fragments(const Scene& scene, const Light& light, const LightPassOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    LightFragments out;
    out.light = light;
    const bool directional = light.kind == Light::Kind::directional;
    const Vec3& L = light.position;  // a directional light: the direction towards it
    if (!std::isfinite(L.x) || !std::isfinite(L.y) || !std::isfinite(L.z) || (directional && L == Vec3(0)))
        return Error{"", 0, "shadows: a light position or direction is not finite or zero"};
    BspTree t;
    std::vector<Piece> pieces;
    if (Status s = bsp::prepare_pieces(scene, t, pieces); !s) return s.error();
    const int32_t li = int32_t(t.points.size());
    t.points.push_back(L);
    out.pieces = pieces.size();

    // The cells (their planes' points are input points too, before the vertices are numbered).
    std::vector<Vec3> rep(pieces.size());
    Bounds box;
    for (size_t k = 0; k < pieces.size(); ++k) {
        Vec3 c(0);
        for (int32_t v : pieces[k].ring) c += t.points[v], box.add(t.points[v]);
        c /= double(pieces[k].ring.size());
        rep[k] = directional ? c : c - L;
    }
    Partition part(t, li, directional, opt.cell_pieces);
    const double scale = std::max({box.empty() ? 1.0 : box.diagonal(), directional ? 1.0 : glm::length(box.center() - L), 1e-300});
    const int32_t proot = part.build(rep, scale);
    t.vertices.reserve(t.points.size() + 10 * pieces.size());
    t.vfilters.reserve(t.points.size() + 10 * pieces.size());
    for (uint32_t i = 0; i < t.points.size(); ++i) {
        t.vertices.push_back({Vertex::input, int32_t(i), 0, 0});
        t.vfilters.push_back({t.points[i], Vec3(0)});
    }

    ShadowTree tree(t, li, directional);
    tree.reserve(pieces.size());
    tree.set_partition(part.nodes, proot < 0 ? kOut : proot);
    // The volumes (cone planes, then the piece's plane); a piece whose plane holds the light casts
    // nothing.
    std::vector<std::pair<int32_t, int>> planes, all;
    std::vector<Volume> vol(pieces.size());
    std::vector<uint32_t> vol_first(pieces.size(), 0);
    for (size_t k = 0; k < pieces.size(); ++k)
        if (tree.volume(pieces[k], planes)) {
            ++out.casters;
            vol_first[k] = uint32_t(all.size());
            vol[k].count = uint32_t(planes.size());
            all.insert(all.end(), planes.begin(), planes.end());
        }
    for (size_t k = 0; k < pieces.size(); ++k) vol[k].planes = all.data() + vol_first[k];

    // Insertion order: nearest the light first (squared distance of the nearest vertex, or for a
    // directional light the largest projection on its direction, then the piece index): any order
    // gives the same union, this one keeps the tree small.
    std::vector<double> dist(pieces.size(), std::numeric_limits<double>::infinity());
    for (size_t k = 0; k < pieces.size(); ++k)
        for (int32_t v : pieces[k].ring) {
            const Vec3 d = t.points[v] - L;
            dist[k] = std::min(dist[k], directional ? -glm::dot(t.points[v], L) : glm::dot(d, d));
        }
    std::vector<uint32_t> order(pieces.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return dist[a] < dist[b] || (dist[a] == dist[b] && a < b); });
    // Every piece down the partition, its fragments waiting at their cells.
    std::vector<uint32_t> root(pieces.size());
    std::vector<std::pair<int64_t, uint32_t>> wait;
    std::vector<uint32_t> wait_piece;
    for (uint32_t k : order) {
        root[k] = tree.add(pieces[k]);
        tree.pending(root[k], wait);
        wait_piece.resize(wait.size(), k);
    }
    // Cell by cell, in insertion order shuffled within consecutive blocks (a fixed seed): a sorted
    // insertion chains neighbouring pieces into a deep tree, a shuffled one balances it.
    std::vector<uint32_t> by_cell(wait.size());
    std::iota(by_cell.begin(), by_cell.end(), 0u);
    std::stable_sort(by_cell.begin(), by_cell.end(), [&](uint32_t a, uint32_t b) { return wait[a].first < wait[b].first; });
    std::mt19937_64 rng(1);
    constexpr size_t kBlock = 256;
    std::vector<uint32_t> recs;
    std::vector<const Volume*> vols;
    size_t cells = 0;
    for (size_t b = 0; b < by_cell.size();) {
        size_t e = b;
        while (e < by_cell.size() && wait[by_cell[e]].first == wait[by_cell[b]].first) ++e;
        for (size_t q = b; q < e; q += kBlock) std::shuffle(by_cell.begin() + q, by_cell.begin() + std::min(e, q + kBlock), rng);
        recs.clear();
        vols.clear();
        for (size_t q = b; q < e; ++q) {
            recs.push_back(wait[by_cell[q]].second);
            const Volume& v = vol[wait_piece[by_cell[q]]];
            vols.push_back(v.count ? &v : nullptr);
        }
        tree.run_cell(recs, vols);
        ++cells;
        b = e;
    }
    out.cells = cells;
    out.nodes = tree.nodes();
    out.insert_visits = tree.insert_visits();
    tree.resolve();

    struct Leaf {
        int facet;
        uint32_t frag;
        bool shadowed;
    };
    std::vector<Leaf> leaves;
    for (size_t k = 0; k < pieces.size(); ++k)
        tree.fragments(root[k], [&](uint32_t f, bool in) { leaves.push_back({pieces[k].facet, f, in}); });
    std::stable_sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) { return a.facet < b.facet; });

    // Doubles: the filter box's centre when it is narrow, else rounded from the exact value.
    Cutter& cut = tree.cutter();
    std::vector<int64_t> index(t.vertices.size(), -1);
    const bsp::Kernel& k = cut.kernel();
    out.facet_first.assign(scene.facets.size() + 1, 0);
    for (const Leaf& l : leaves) {
        const Cutter::Frag& F = cut.frags[l.frag];
        LightFragments::Fragment o{l.facet, uint32_t(out.points.size()), F.count, l.shadowed};
        for (uint32_t q = 0; q < F.count; ++q) {
            const uint32_t v = cut.fv[F.first + q];
            if (index[v] < 0) {
                const Vertex& vx = t.vertices[v];
                const bsp::VertexFilter& vf = t.vfilters[v];
                const double size = std::max({std::abs(vf.c.x), std::abs(vf.c.y), std::abs(vf.c.z), 1e-300});
                const bool narrow = vf.r.x < 1e300 && vf.r.y < 1e300 && vf.r.z < 1e300 &&
                                    std::max({vf.r.x, vf.r.y, vf.r.z}) <= 0x1p-44 * size;
                index[v] = int64_t(out.points.size());
                ++out.vertices;
                out.points.push_back(vx.kind == Vertex::input ? t.points[vx.a] : narrow ? vf.c : k.rounded(v));
            } else {
                out.points.push_back(out.points[size_t(index[v])]);  // the same double for the same vertex
            }
        }
        out.fragments.push_back(o);
        ++out.facet_first[size_t(l.facet) + 1];
        (l.shadowed ? out.shadowed : out.lit) += 1;
    }
    for (size_t f = 0; f < scene.facets.size(); ++f) out.facet_first[f + 1] += out.facet_first[f];
    out.visits = tree.visits();
    out.cut_vertices = t.vertices.size() - t.points.size();
    out.seconds = seconds_since(t0);
    return out;
}

Result<std::shared_ptr<const ShadowFragments>> shadow_fragments(const Scene& scene, const std::vector<Light>& lights,
                                                                const LightPassOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    auto f = std::make_shared<ShadowFragments>();
    f->lights = lights;
    const size_t n = std::min<size_t>(lights.size(), kMaxShadowLights);
    for (size_t j = 0; j < n; ++j) {
        auto l = light_fragments(scene, lights[j], opt);
        if (!l) return l.error();
        f->per_light.push_back(std::move(*l));
    }
    f->seconds = seconds_since(t0);
    return std::shared_ptr<const ShadowFragments>(f);
}

bool same_lights(const ShadowFragments& f, const std::vector<Light>& lights) {
    if (f.lights.size() != lights.size()) return false;
    for (size_t j = 0; j < lights.size(); ++j)
        if (f.lights[j].kind != lights[j].kind || f.lights[j].position != lights[j].position) return false;
    return true;
}

Stats fragment_stats(const ShadowFragments& f) {
    Stats s;
    size_t lit = 0, sh = 0, pieces = 0;
    for (const LightFragments& l : f.per_light) {
        Stats e;
        e["pieces"] = l.pieces;
        e["casters"] = l.casters;
        e["cells"] = l.cells;
        e["tree_nodes"] = l.nodes;
        e["node_visits_insert"] = l.insert_visits;
        e["node_visits"] = l.visits;
        e["cut_vertices"] = l.cut_vertices;
        e["lit_fragments"] = l.lit;
        e["shadowed_fragments"] = l.shadowed;
        e["fragments_per_piece"] = l.pieces ? double(l.lit + l.shadowed) / double(l.pieces) : 0.0;
        e["seconds"] = l.seconds;
        s["lights"].push_back(e);
        lit += l.lit, sh += l.shadowed, pieces += l.pieces;
    }
    s["lit_fragments"] = lit;
    s["shadowed_fragments"] = sh;
    s["fragments_per_piece"] = pieces ? double(lit + sh) / double(pieces) : 0.0;
    s["light_pass_seconds"] = f.seconds;
    return s;
}

}  // namespace avis
