// Internal to scanline/: the shadow-volume counter inside the scanline (the course's "ombres
// portées", volumes d'ombre: "C initialisé avec le nombre de VO contenant l'observateur, +1 à un PO
// visible, -1 à un PO non visible, C incrémenté par la valeur des PO entre l'observateur et P").
// The shadow polygons are projected once, join the edge table and the active edge list as
// invisible polygons, and along each scanline every span of a shadow polygon adds its sign to the
// samples whose visible point lies strictly behind it.
#pragma once

#include "core/shading.hpp"
#include "scanline/sweep.hpp"

#include <cstdint>
#include <vector>

namespace avis::scan {

// The shadow polygons of a volume method, clipped and projected with core's clip/project.
struct ShadowSpans {
    const Shadows* shadows = nullptr;
    const Scene* scene = nullptr;
    int lights = 0;
    std::vector<ScreenFacet> polys;  // in view; .facet = index into shadows->polygons()
    std::vector<int> ylo, yhi;       // rows that may hold samples of polys[k] (inclusive)
    std::vector<std::vector<int>> by_block;  // per block of kRowBlock rows: polys meeting it
    bool active() const { return shadows != nullptr; }
};

// Empty (inactive) unless ctx.shadows() is a volume method with polygons.
ShadowSpans project_shadow_polygons(const RenderContext& ctx);

// The edges of the shadow polygons of `block` (rows [y0, y1)), set up exactly as the facets'
// (edge_table.cpp), with ScanEdge::facet = offset + k for polys[k].
void shadow_edges(const ShadowSpans& sh, int block, int offset, int y0, int y1, std::vector<ScanEdge>& out);

// For every span of a shadow polygon on `line` (facet >= line.scene_facets, polygon facet -
// scene_facets), adds its sign to count[light * width + i] at each pixel centre i it covers where
// the visible point is on an opaque facet other than the polygon's caster and strictly behind the
// polygon: the polygon's depth there, interpolated as core fill does (from the span's first pixel
// centre, incrementally), is below line.depth[i].
void count_shadow_spans(const Line& line, const ShadowSpans& sh, std::vector<int>& count, Counters& c);

// The mask of row y from the counts: bit j set where start_count(j, x, y) + count > 0.
void shadow_masks(const Line& line, const ShadowSpans& sh, int y, const std::vector<int>& count, uint32_t* mask);

}  // namespace avis::scan
