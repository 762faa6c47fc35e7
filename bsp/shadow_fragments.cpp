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

    // Pass 1: filters piece `p` down the tree from the root; with `planes` (its volume), attaches
    // them at the "out" leaves it reaches. Fragments at "in" leaves are shadowed for good (the tree
    // only grows at "out" leaves); those at "out" leaves keep their slot for pass 2. Returns the
    // piece's root record.
    uint32_t insert(const Piece& p, const std::vector<std::pair<int32_t, int>>* planes) {
        const uint32_t r = uint32_t(rec_.size());
        rec_.push_back({cut_.add_piece(p), -1, -1, kPending, -1, 0});
        descend(r, -1, 0, planes, kPending);
        return r;
    }

    // Pass 2, once every piece is inserted: every fragment left at an "out" leaf continues from its
    // slot (its cell is unchanged, only the subtree grown there is new), to a final state.
    void finish() {
        const size_t n = rec_.size();
        for (size_t r = 0; r < n; ++r)
            if (rec_[r].state == kPending) descend(uint32_t(r), rec_[r].node, rec_[r].side, nullptr, kLit);
    }

    // Calls visit(fragment, in_shadow) for the fragments of the piece of root record `root` after
    // finish(), a split undone where both sides of it ended in the same state (a cut that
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

    // After finish(): the state of every split record from its children's (children come after
    // their parent, so backwards).
    void resolve() {
        for (size_t r = rec_.size(); r-- > 0;) {
            Rec& x = rec_[r];
            if (x.c0 < 0) continue;
            const int s0 = rec_[size_t(x.c0)].state, s1 = rec_[size_t(x.c1)].state;
            x.state = s0 == s1 ? s0 : kMixed;
        }
    }

    // A piece that casts nothing, for pass 2 from the root.
    uint32_t add_receiver(const Piece& p) {
        rec_.push_back({cut_.add_piece(p), -1, -1, kPending, -1, 0});
        return uint32_t(rec_.size() - 1);
    }

    size_t visits() const { return visits_; }
    Cutter& cutter() { return cut_; }
    size_t nodes() const { return nodes_.size(); }

private:
    static constexpr int kLit = 0, kShadowed = 1, kMixed = 2, kPending = 3;

    // Filters the fragment of record `rec` from slot (node, side) (node -1: the root); a
    // fragment at an "out" leaf gets state `out` (kPending keeps the slot).
    void descend(uint32_t rec, int32_t node, int side, const std::vector<std::pair<int32_t, int>>* planes, int out) {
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
                if (planes) attach(it.node, it.side, *planes);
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

    void attach(int32_t node, int side, const std::vector<std::pair<int32_t, int>>& planes) {
        const int32_t first = int32_t(nodes_.size());
        for (size_t i = 0; i < planes.size(); ++i) {
            const bool last = i + 1 == planes.size();
            nodes_.push_back({planes[i].first, planes[i].second, {last ? kIn : int32_t(nodes_.size() + 1), kOut}});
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
    size_t visits_ = 0;
};

}  // namespace

Result<LightFragments> light_fragments(const Scene& scene, const Light& light) {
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
    for (uint32_t i = 0; i < t.points.size(); ++i) {
        t.vertices.push_back({Vertex::input, int32_t(i), 0, 0});
        t.vfilters.push_back({t.points[i], Vec3(0)});
    }
    out.pieces = pieces.size();

    ShadowTree tree(t, li, directional);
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
    // Shuffled within consecutive blocks (a fixed seed): a sorted insertion chains neighbouring
    // pieces into a deep tree, a shuffled one balances it (measured: 1.4x fewer node visits on a
    // 75k-facet mesh).
    std::mt19937_64 rng(1);
    constexpr size_t kBlock = 4096;
    for (size_t b = 0; b < order.size(); b += kBlock)
        std::shuffle(order.begin() + b, order.begin() + std::min(order.size(), b + kBlock), rng);
    std::vector<std::pair<int32_t, int>> planes;
    std::vector<uint32_t> root(pieces.size());
    for (uint32_t k : order)
        if (tree.volume(pieces[k], planes)) {
            ++out.casters;
            root[k] = tree.insert(pieces[k], &planes);
        } else {
            root[k] = tree.add_receiver(pieces[k]);
        }
    out.nodes = tree.nodes();
    out.insert_visits = tree.visits();
    tree.finish();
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

Result<std::shared_ptr<const ShadowFragments>> shadow_fragments(const Scene& scene, const std::vector<Light>& lights) {
    const auto t0 = std::chrono::steady_clock::now();
    auto f = std::make_shared<ShadowFragments>();
    f->lights = lights;
    const size_t n = std::min<size_t>(lights.size(), kMaxShadowLights);
    for (size_t j = 0; j < n; ++j) {
        auto l = light_fragments(scene, lights[j]);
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
