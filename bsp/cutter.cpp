// The exact cut of plane-based convex fragments (bsp/internal/cutter.hpp).
#include "bsp/internal/cutter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace avis::bsp {

uint32_t Cutter::add_piece(const Piece& p) {
    Frag f{p.facet, p.plane, uint32_t(fv.size()), uint32_t(p.ring.size()), uint32_t(p.ring.size())};
    for (size_t i = 0; i < p.ring.size(); ++i) {
        fv.push_back(uint32_t(p.ring[i]));  // input points are vertices with the same index
        fc.push_back(line(p.ring[i], p.ring[(i + 1) % p.ring.size()]));
    }
    frags.push_back(f);
    boxes.push_back(box_of(f.first, f.count));
    return uint32_t(frags.size() - 1);
}

// The centre is the middle of the vertices' centres; each half-width the larger distance from it
// to a centre, rounded up, plus the largest vertex radius, rounded up (an unbounded vertex makes
// the box unbounded, and the filter then decides nothing).
Cutter::Box Cutter::box_of(uint32_t first, uint32_t count) const {
    constexpr double inf = std::numeric_limits<double>::infinity(), big = std::numeric_limits<double>::max();
    Vec3 lo = vfilters_[fv[first]].c, hi = lo, R(0);
    bool bounded = true;
    for (uint32_t i = 0; i < count; ++i) {
        const VertexFilter& f = vfilters_[fv[first + i]];
        for (int k = 0; k < 3; ++k) {
            bounded = bounded && std::abs(f.c[k]) <= big && f.r[k] <= big;  // false for NaN
            lo[k] = std::min(lo[k], f.c[k]), hi[k] = std::max(hi[k], f.c[k]), R[k] = std::max(R[k], f.r[k]);
        }
    }
    Box b;
    for (int k = 0; k < 3; ++k) {
        const double c = lo[k] + (hi[k] - lo[k]) * 0.5;
        const double w = std::nextafter(std::max(hi[k] - c, c - lo[k]), inf);
        b.c[k] = bounded ? c : 0;
        b.r[k] = bounded ? std::nextafter(w + R[k], inf) : inf;
    }
    return b;
}

int32_t Cutter::line(int32_t a, int32_t b) {
    const uint64_t key = uint64_t(uint32_t(std::min(a, b))) << 32 | uint32_t(std::max(a, b));
    const auto [id, fresh] = line_ids_.try_emplace(key, int32_t(lines_.size()));
    if (fresh) lines_.push_back({a, b});
    return -1 - id;  // carriers: >= 0 a plane, < 0 a line
}

uint32_t Cutter::add_fragment(const Frag& F, const uint32_t* v, const int32_t* c, const Box& b) {
    Frag f = F;
    f.first = uint32_t(fv.size());
    fv.insert(fv.end(), v, v + F.count);
    fc.insert(fc.end(), c, c + F.count);
    frags.push_back(f);
    boxes.push_back(b);
    return uint32_t(frags.size() - 1);
}

// An edge vertex by its segment (either order) and plane; a triple vertex by the fragment's plane
// and the pair {carrier, cutting plane} (either order).
Cutter::VertexKey Cutter::key_of(const Vertex& v) {
    if (v.kind == Vertex::edge) return {Vertex::edge, std::min(v.a, v.b), std::max(v.a, v.b), v.c};
    return {Vertex::triple, v.a, std::min(v.b, v.c), std::max(v.b, v.c)};
}

uint32_t Cutter::intern(const Vertex& v, const VertexFilter& f) {
    const auto [id, fresh] = vertex_ids_.try_emplace(key_of(v), uint32_t(vertices_.size()));
    if (fresh) vertices_.push_back(v), vfilters_.push_back(f);
    return id;
}

uint32_t Cutter::cut_vertex(int32_t c, int32_t S, int32_t P) {
    Vertex v;
    if (c < 0) {
        const auto& l = lines()[-1 - c];
        v = {Vertex::edge, l[0], l[1], P};
    } else {
        v = {Vertex::triple, S, c, P};
    }
    const auto [id, fresh] = vertex_ids_.try_emplace(key_of(v), uint32_t(vertices_.size()));
    if (fresh) {
        vertices_.push_back(v);
        vfilters_.push_back(k_.box(v));
    }
    return id;
}

std::pair<uint32_t, uint32_t> Cutter::split(uint32_t f, int32_t P) {
    const Frag F = frags[f];
    const uint32_t n = F.count;
    V_.assign(fv.begin() + F.first, fv.begin() + F.first + n);
    C_.assign(fc.begin() + F.first, fc.begin() + F.first + n);
    S_.resize(n);
    for (uint32_t i = 0; i < n; ++i) S_[i] = side(V_[i], P);
    Frag out[2] = {{F.facet, F.plane, 0, 0}, {F.facet, F.plane, 0, 0}};
    std::vector<uint32_t>* rv = rv_;
    std::vector<int32_t>* rc = rc_;
    for (int s = 0; s < 2; ++s) rv[s].clear(), rc[s].clear();
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t j = (i + 1) % n;
        const int si = S_[i], sj = S_[j];
        if (si >= 0) rv[0].push_back(V_[i]), rc[0].push_back(si == 0 && sj < 0 ? P : C_[i]);
        if (si <= 0) rv[1].push_back(V_[i]), rc[1].push_back(si == 0 && sj > 0 ? P : C_[i]);
        if (si * sj < 0) {
            const uint32_t x = cut_vertex(C_[i], F.plane, P);
            const int exit = si > 0 ? 0 : 1;  // the side that leaves through x along P
            rv[exit].push_back(x), rc[exit].push_back(P);
            rv[1 - exit].push_back(x), rc[1 - exit].push_back(C_[i]);
        }
    }
    uint32_t ids[2];
    for (int s = 0; s < 2; ++s) {
        out[s].first = uint32_t(fv.size());
        out[s].count = uint32_t(rv[s].size());
        out[s].lines = uint32_t(std::count_if(rc[s].begin(), rc[s].end(), [](int32_t c) { return c < 0; }));
        fv.insert(fv.end(), rv[s].begin(), rv[s].end());
        fc.insert(fc.end(), rc[s].begin(), rc[s].end());
        ids[s] = uint32_t(frags.size());
        frags.push_back(out[s]);
        boxes.push_back(box_of(out[s].first, out[s].count));
    }
    return {ids[0], ids[1]};
}

}  // namespace avis::bsp
