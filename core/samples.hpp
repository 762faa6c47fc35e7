// Shared stages of the sample-based algorithms (z-buffer, painter, scanline at N spp):
// projecting every facet once, and deferred shading of the visible samples, so that every
// algorithm that finds the same visible facet at a sample gives it the same colour.
#pragma once

#include "core/project.hpp"
#include "core/render.hpp"

#include <vector>

namespace avis {

struct ProjectedScene {
    std::vector<ScreenFacet> facets;  // indexed like Scene::facets; empty rings when culled
    std::vector<int> ylo, yhi;        // raster rows that may hold samples of the facet (inclusive)
    std::vector<int> opaque, transparent;  // facet indices in view, in scene order

    bool in_rows(int f, int y0, int y1) const { return yhi[f] >= y0 && ylo[f] < y1; }
};

// Clips and projects every facet (in parallel; the result does not depend on the thread count).
ProjectedScene project_scene(const RenderContext& ctx);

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
