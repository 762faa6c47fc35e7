// A brute-force, exact reference for cast shadows (what --shadow-mask means): a point p
// is in the shadow of a light when the open segment from p to the light (a ray for a directional
// light) crosses a facet. For tests and benchmarks: independent of the volumes, the counter and the
// rasterization (it shares only the orientation predicate used to skip facets p and the light are
// strictly on one side of).
#pragma once

#include "core/scene.hpp"

namespace avis::shadow {

enum class Occlusion {
    lit,     // the segment crosses no facet
    shadow,  // it crosses the interior of at least one facet
    tie,     // no clean crossing, but it touches a facet's boundary or lies in a facet's plane
};

// Exact (rational crossing point, even-odd point in polygon with holes). `exclude`: the index of
// the facet p lies on (-1: none), never counted.
Occlusion occlusion(const Scene& scene, const Light& light, const Vec3& p, int exclude = -1);

}  // namespace avis::shadow
