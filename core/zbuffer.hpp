// The z-buffer of the classic course (depth and intensity arrays, facets in any order): the
// reference renderer that every other algorithm is checked against at one sample per pixel.
// Opaque facets first with a depth test; then the transparent fragments in front of the opaque
// depth, sorted per sample from back to front and composited with I = Kt Ir + (1 - Kt) I_behind.
#pragma once

#include "core/render.hpp"

namespace avis {

SampleImage render_zbuffer(const RenderContext& ctx, Stats& stats, int threads = 0);

}  // namespace avis
