// Internal to scanline/: exact depth order of two facet spans along a scanline (Watkins 1970:
// the depth of each facet is a line z(x) over the scanline; the visible facet changes only where
// two depth lines cross).
#pragma once

#include "scanline/sweep.hpp"

#include <cstdint>

namespace avis::scan {

// Sign of z_a(x) - z_b(x), exactly, where z_s is the line through the span's two crossings
// (L.x, L.z) and (R.x, R.z) taken as exact doubles. Requires L.x < R.x for both spans.
int compare_depth(const FacetSpan& a, const FacetSpan& b, double x);

// The tie rule: a hides b at x when it is nearer, or equally near and earlier in the scene.
inline bool hides(const FacetSpan& a, const FacetSpan& b, double x) {
    const int s = compare_depth(a, b, x);
    return s < 0 || (s == 0 && a.facet < b.facet);
}

// The first pixel p in [lo, hi] at whose centre g hides f, given that g hides f at hi (and, since
// z_g - z_f is linear, on a half-line of pixels ending at hi). A double estimate of where the
// depth lines cross, corrected by exact tests (binary search when the estimate is off).
int first_hiding(const FacetSpan& g, const FacetSpan& f, int lo, int hi, uint64_t& comparisons);

}  // namespace avis::scan
