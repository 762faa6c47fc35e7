// Convex fragments in the plane-based representation and their exact cut by a plane, shared by
// the BSP build and the depth sort (bsp/depthsort.cpp): a fragment is its supporting plane plus,
// per edge, the carrier of the edge (an input segment's line, or the line where a cutting plane
// meets the supporting plane); a cut adds the cutting plane as a carrier and creates vertices only
// from carriers and planes (an edge vertex: a line meets a plane; a triple vertex: three planes),
// never from other constructed vertices, deduplicated by construction key so that the fragments
// on both sides of a cut share their vertex objects.
#pragma once

#include "bsp/internal/flat_map.hpp"
#include "bsp/kernel.hpp"
#include "bsp/prepare.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace avis::bsp {

class Cutter {
public:
    // A box around every vertex of a fragment: its exact vertices lie within c +- r (r rounded
    // up), so the static filter of one box decides the side of the whole fragment when the
    // plane does not come near it.
    struct Box {
        Vec3 c, r;
    };
    struct Frag {
        int facet;
        int32_t plane;
        uint32_t first, count;
        uint32_t lines = 0;  // edges carried by input segments; 0: every edge is on a cutting plane
    };

    // The points, planes and filters are read; vertices and their filters grow with every cut
    // (input point i must be vertex i).
    Cutter(const std::vector<Vec3>& points, const std::vector<Plane>& planes, const std::vector<PlaneFilter>& filters,
           std::vector<Vertex>& vertices, std::vector<VertexFilter>& vfilters)
        : points_(points), planes_(planes), filters_(filters), vertices_(vertices), vfilters_(vfilters),
          k_(points, planes, filters, vertices, vfilters) {}

    // Room for about `pieces` input pieces of `corners` vertices in all, and what cutting them
    // usually adds (about as many fragments and cut vertices again).
    void reserve(size_t pieces, size_t corners) {
        frags.reserve(2 * pieces), boxes.reserve(2 * pieces), fv.reserve(2 * corners + 4 * pieces), fc.reserve(2 * corners + 4 * pieces);
        lines_.reserve(corners), line_ids_.reserve(corners), vertex_ids_.reserve(pieces);
        vertices_.reserve(vertices_.size() + pieces), vfilters_.reserve(vfilters_.size() + pieces);
    }
    // A convex piece of input points as a fragment; returns its index.
    uint32_t add_piece(const Piece& p);
    // A fragment of another cutter with vertices v (ids in this cutter's vertices), carriers c and
    // box b; the carriers' lines must be this cutter's (share_lines).
    uint32_t add_fragment(const Frag& F, const uint32_t* v, const int32_t* c, const Box& b);
    // Cuts read the input segments (lines) of `from`, which must outlive this cutter and add no
    // line meanwhile.
    void share_lines(const Cutter& from) { shared_lines_ = &from.lines(); }
    // The vertex constructed as v (by its construction key): an existing one, or v added.
    uint32_t intern(const Vertex& v, const VertexFilter& f);

    // The side of vertex v with respect to plane P (exact: the static filter, then the kernel),
    // cached per vertex until next_stamp(): within one stamp, P must be the same plane.
    int side(uint32_t v, int32_t P) {
        if (v >= cache_.size()) cache_.resize(vertices_.size() + vertices_.size() / 2, 0);
        uint32_t& c = cache_[v];
        if ((c >> 2) == stamp_) return int(c & 3) - 1;
        const int s = side_uncached(v, P);
        c = stamp_ << 2 | uint32_t(s + 1);
        return s;
    }
    // Records the exact side s of vertex v with respect to this stamp's plane (known already).
    void set_side(uint32_t v, int s) {
        if (v >= cache_.size()) cache_.resize(vertices_.size() + vertices_.size() / 2, 0);
        cache_[v] = stamp_ << 2 | uint32_t(s + 1);
    }
    int side_uncached(uint32_t v, int32_t P) const {
        const VertexFilter& vf = vfilters_[v];
        const int s = filtered_side(filters_[P], points_[planes_[P].a], vf.c, vf.r);
        return s == 2 ? k_.side(v, P) : s;
    }
    // The stamp keeps 30 bits in the cache: when they run out, the cache is cleared.
    void next_stamp() {
        if (++stamp_ == (1u << 30)) {
            std::fill(cache_.begin(), cache_.end(), 0u);
            stamp_ = 1;
        }
    }

    // The side of the whole fragment f with respect to plane P when its box certifies it (1 or
    // -1: every vertex strictly on that side), else 2 (decide vertex by vertex).
    int box_side(uint32_t f, int32_t P) const {
        const Box& b = boxes[f];
        return filtered_side(filters_[P], points_[planes_[P].a], b.c, b.r);
    }

    // Sutherland-Hodgman on convex fragment f with exact signs against plane P (which must cut
    // it: vertices strictly on both sides); returns (front, back), new fragments of f's facet.
    std::pair<uint32_t, uint32_t> split(uint32_t f, int32_t P);

    const Kernel& kernel() const { return k_; }

    std::vector<Frag> frags;
    std::vector<Box> boxes;    // per fragment
    std::vector<uint32_t> fv;  // fragments' vertices
    std::vector<int32_t> fc;   // carrier of the edge from each vertex to the next (>= 0 a plane, < 0 a line)

private:
    struct VertexKey {
        int32_t kind, a, b, c;
        bool operator==(const VertexKey&) const = default;
    };
    struct VertexKeyHash {
        size_t operator()(const VertexKey& k) const {
            uint64_t h = (uint64_t(uint32_t(k.a)) << 32 | uint32_t(k.b)) * 0x9E3779B97F4A7C15ull;
            h ^= (uint64_t(uint32_t(k.c)) << 2 | uint32_t(k.kind)) * 0xBF58476D1CE4E5B9ull + (h >> 29);
            return size_t(h ^ (h >> 32));
        }
    };

    Box box_of(uint32_t first, uint32_t count) const;
    const std::vector<std::array<int32_t, 2>>& lines() const { return shared_lines_ ? *shared_lines_ : lines_; }
    static VertexKey key_of(const Vertex& v);
    int32_t line(int32_t a, int32_t b);
    // The vertex where the edge with carrier c of a fragment on plane S meets plane P.
    uint32_t cut_vertex(int32_t c, int32_t S, int32_t P);

    const std::vector<Vec3>& points_;
    const std::vector<Plane>& planes_;
    const std::vector<PlaneFilter>& filters_;
    std::vector<Vertex>& vertices_;
    std::vector<VertexFilter>& vfilters_;
    Kernel k_;
    std::vector<std::array<int32_t, 2>> lines_;
    const std::vector<std::array<int32_t, 2>>* shared_lines_ = nullptr;
    struct LineHash {
        size_t operator()(uint64_t k) const {
            k *= 0x9E3779B97F4A7C15ull;
            return size_t(k ^ (k >> 29));
        }
    };
    FlatMap<uint64_t, int32_t, LineHash> line_ids_;
    FlatMap<VertexKey, uint32_t, VertexKeyHash> vertex_ids_;
    std::vector<uint32_t> cache_;  // per vertex: stamp << 2 | (side + 1)
    uint32_t stamp_ = 0;
    std::vector<uint32_t> V_, rv_[2];
    std::vector<int32_t> C_, rc_[2];
    std::vector<int> S_;
};

}  // namespace avis::bsp
