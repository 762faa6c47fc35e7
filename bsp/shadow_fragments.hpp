// Object-space shadows (Chin & Feiner 1989, "Near real-time shadow generation using BSP trees"):
// for each light, every facet split exactly into lit and shadowed convex fragments, once per
// scene and light, independent of the view.
//
// Per light, a shadow-volume BSP tree (SVBSP) is built with the BSP's exact plane-based kernel
// (bsp/kernel.hpp, the cutter of bsp/internal/cutter.hpp): the light is one more input point, and
// the volume of a convex piece G (the points whose open segment to the light crosses G) is the
// intersection of the open half-spaces of its cone planes (through the light and an edge of G, an
// input segment) with the far side of G's plane. Inserting G filters G down the tree: at an "out"
// leaf its chain of cone planes and its plane is attached (the far side of the plane is an "in"
// leaf), an "in" leaf keeps nothing. Along a ray from the light no cone plane is crossed, and a
// polygon plane is crossed once, into its far side, which is an "in" leaf: so the part of G's volume
// inside a cell equals the volume of the part of G in that cell, and the tree is the union of
// every inserted volume whatever the order (pieces are inserted nearest the light first, Chin and
// Feiner's order, shuffled within blocks, which keeps the tree small and balanced). A fragment at an
// "in" leaf is shadowed for good (the tree only grows at "out" leaves); once every piece is in, each
// fragment left at an "out" leaf continues from that leaf's slot through what grew there, to an
// "in" (shadowed) or "out" (lit) leaf. Space is first cut into cells by planes through the light
// (a kd-tree at the median of the pieces' directions from it, LightPassOptions): no ray from the
// light crosses them, so each cell is the same problem on its own pieces' parts and gets a tree of
// its own, dropped when the cell is done (the tree's depth, and so the light pass per piece, does not
// grow with the scene; one tree for a million facets was 30x the BSP build). A split whose two sides
// end in the same state is undone, cell cuts included. Every plane is the plane of
// three input points (the light among them), every vertex an input point, an edge vertex or a
// triple vertex: the predicates are the BSP's, exact with filters, and no epsilon is used.
//
// Degenerate cases: a piece whose plane contains the light casts nothing (its volume is flat) but
// receives; a fragment on a cone plane or on a caster's plane is outside that volume (a point on a
// volume's boundary is not in it, as for the counter); the light inside a closed mesh or a
// non-manifold or open mesh need nothing special, since the volumes are per piece.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/scene.hpp"
#include "core/shadow.hpp"
#include "core/stats.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace avis {

class RenderContext;

// The lit and shadowed fragments of every facet for one light.
struct LightFragments {
    struct Fragment {
        int facet = 0;          // index into Scene::facets
        uint32_t first = 0;     // its ring: points[first, first + count), convex, in the facet's plane
        uint32_t count = 0;
        bool shadowed = false;
    };
    Light light;
    std::vector<Fragment> fragments;    // grouped by facet, in facet order
    std::vector<uint32_t> facet_first;  // facet f's fragments: [facet_first[f], facet_first[f + 1])
    std::vector<Vec3> points;           // the fragments' vertices (doubles rounded from the exact ones)
    size_t pieces = 0, casters = 0, cells = 0, nodes = 0, lit = 0, shadowed = 0, vertices = 0;
    size_t insert_visits = 0, visits = 0, cut_vertices = 0;  // node visits (insertion, both passes); vertices cut
    double seconds = 0;
};

// How the light pass partitions space: planes through the light (parallel to a directional
// light) cut it into cells of at most `cell_pieces` pieces (by their centroids), each cell a
// shadow-volume tree of its own. Any value gives the same lit and shadowed regions (the tests
// compare); it only changes how they are cut into fragments and the time.
struct LightPassOptions {
    size_t cell_pieces = 1024;
};

// Errors: non-finite coordinates, a zero direction.
Result<LightFragments> light_fragments(const Scene& scene, const Light& light, const LightPassOptions& opt = {});

// The fragments of each of `lights` (at most kMaxShadowLights).
struct ShadowFragments {
    std::vector<Light> lights;
    std::vector<LightFragments> per_light;
    double seconds = 0;
};
Result<std::shared_ptr<const ShadowFragments>> shadow_fragments(const Scene& scene, const std::vector<Light>& lights,
                                                                const LightPassOptions& opt = {});

// True when `f` was computed for these lights (same kinds, positions).
bool same_lights(const ShadowFragments& f, const std::vector<Light>& lights);

// The Shadows of a camera over precomputed fragments (ShadowMethod::object): split() cuts each
// opaque region of facet F by the projections of F's shadowed fragments (core's half-plane cutter,
// exact orient2d on the projected doubles); classify() gives a sample the mask of the fragment of
// its winning facet that holds the sample centre. No shadow-volume polygons (polygons() is empty).
// `frag` must be computed from ctx.scene() and ctx.lights(). Adds stats["shadows"].
ShadowsPtr make_fragment_shadows(const RenderContext& ctx, std::shared_ptr<const ShadowFragments> frag, Stats& stats);

// Lit and shadowed fragment counts and times as JSON (stats["shadows"]["fragments"]).
Stats fragment_stats(const ShadowFragments& f);

}  // namespace avis
