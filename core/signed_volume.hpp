// The orientation of a closed surface: the sign of the volume its polygons enclose, certified by
// interval arithmetic (a filter: an undecided sign is reported as such, never guessed).
#pragma once

#include "core/geometry.hpp"

#include <span>
#include <vector>

namespace avis {

// Sign of the signed volume of `polygons` (each one the fan of triangles (p0, pi, pi+1) from its
// first vertex), computed relative to `ref` (a point near the surface keeps the terms small):
// +1 when the polygons wind outward (counter-clockwise seen from outside), -1 inward, 0 when the
// interval contains 0 (a flat surface, or too close to call).
int volume_sign(const std::vector<std::span<const Vec3>>& polygons, const Vec3& ref);

}  // namespace avis
