// Shared stages of the sample-based algorithms (z-buffer, painter, scanline at N spp):
// projecting every facet once, and deferred shading of the visible samples, so that every
// algorithm that finds the same visible facet at a sample gives it the same colour.
#pragma once

#include "core/fill.hpp"
#include "core/project.hpp"
#include "core/render.hpp"

#include <vector>

namespace avis {

struct ProjectedScene {
    std::vector<ScreenFacet> facets;  // indexed like Scene::facets; empty rings when culled (or compact)
    std::vector<int> ylo, yhi;        // raster rows that may hold samples of the facet (inclusive)
    std::vector<int> opaque, transparent;  // facet indices in view, in scene order
    // 3 per facet: the raster points (x, y, z) of a facet projected to one triangle (one ring of 3
    // vertices), in ring order; x is NaN for the other facets. A compact copy for the depth passes
    // (fill_depth, core/fill's fill_triangle_depth), which touch nothing else of the facet.
    std::vector<Vec3> tri;

    bool in_rows(int f, int y0, int y1) const { return yhi[f] >= y0 && ylo[f] < y1; }
};

// full: every facet in view has its rings with their attributes. compact: an opaque facet whose only
// ring is a triangle inside the view volume keeps no rings (ScreenFacet::facet and id are set): its
// raster points are in ProjectedScene::tri, its attributes come from RenderContext::project when
// needed (shade_visible does so); no allocation per facet.
enum class ProjectMode { full, compact };

// Clips and projects every facet (in parallel; the result does not depend on the thread count).
ProjectedScene project_scene(const RenderContext& ctx, ProjectMode mode = ProjectMode::full);

// fill(facet f, width, y0, y1, pixel, false) for facet f of `proj` (projected from ctx): through its
// triangle `p` (three raster points, from ProjectedScene::tri; null or NaN for other facets) when it
// has one, else its rings (a compact facet projected again). The same calls either way.
template <class PixelFn>
void fill_depth(const RenderContext& ctx, const ProjectedScene& proj, int f, const Vec3* p, int width, int y0, int y1,
                PixelFn&& pixel) {
    if (p && detail::fill_triangle_depth(p, width, y0, y1, pixel)) return;
    const ScreenFacet& sf = proj.facets[size_t(f)];
    if (!sf.rings.empty()) return fill(sf, width, y0, y1, pixel, false);
    thread_local ScreenFacet again;
    if (ctx.project(f, again)) fill(again, width, y0, y1, pixel, false);
}

// Deferred shading of the rows [img.row0, img.row0 + img.height) of the sample grid (img.row0 a
// multiple of kRowBlock), sample k of winner, depth and img being at row row0 + k / width.
// `winner[k]` is the facet index (into Scene::facets) of the opaque facet
// visible at sample k, or -1; `depth[k]` its ndc depth. Fills each opaque facet again with its
// attributes and shades the samples it won; then adds the transparent facets in front of the
// opaque depth, composited back to front per sample with I = Kt Ir + (1 - Kt) I_behind (equal
// depths: the facet first in the scene ends in front). Sets color, cover and id of `img`.
// Returns the number of transparent layers composited.
// Shadows: when ctx.shadows() is set, the opaque samples are shaded with the light masks its
// classify() gives (its statistics go to `stats`; img.shadow is set from light 0); `shadow`, when given, is a mask per
// sample computed by the algorithm itself (the scanline's own counter) and used instead.
long long shade_visible(const RenderContext& ctx, const ProjectedScene& proj, const std::vector<int>& winner,
                        const std::vector<double>& depth, SampleImage& img, int threads, Stats* stats = nullptr,
                        const std::vector<uint32_t>* shadow = nullptr);

}  // namespace avis
