// The exact visibility oracle of the tests, independent of every producer: exact rational
// arithmetic (CGAL Epeck, lazy exact) on the projected facets.
//   1. The arrangement of every ring edge, the pixel grid lines, and for every pair of facets the
//      projection of the line where their planes meet (clipped to the image): inside each face of
//      it the set of facets covering a point and their depth order are constant.
//   2. For each bounded face inside the image: an interior point (on a vertical line between two
//      vertex abscissae of the face, midway between two boundary crossings), the facets containing
//      it (even-odd), their exact depths on the plane through three projected vertices (x, y,
//      z_ndc): the nearest opaque one is seen, the transparent ones in front are its layers.
//   3. The exact area of the face (outer boundary minus holes): it lies in one pixel.
// Small scenes only: the cost grows with the square of the facet count.
// Compiled once in the test support library (tests/oracle.cpp): the arrangement code is the
// slowest thing to compile in the tests, so this header names no CGAL type.
#pragma once

#include "core/project.hpp"

#include <map>
#include <utility>
#include <vector>

namespace avis::oracle {

// One face of visibility inside one pixel.
struct Piece {
    size_t pixel = 0;
    int facet = -1;           // opaque facet seen (index into the input list's .facet), -1: none
    std::vector<int> layers;  // transparent facets in front, front to back (.facet)
    double area = 0;
};

// The visible pieces of `facets` in a width x height image. `transparent[k]` says whether
// facets[k] is transparent. Pieces are keyed by facets[k].facet.
std::vector<Piece> visible_pieces(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent,
                                  int width, int height);

// The exact shadowed area of each pixel (row-major, width x height) under one light, from the
// projected opaque facets and the projected shadow polygons (`caster[s]`: the facet index, as
// ScreenFacet::facet, of the facet casting shadow[s]; `sign[s]`: its +1 / -1 count), with the
// counter starting at c0 at the eye. The arrangement of the facets' edges, the shadow polygons'
// edges, the pixel grid, the lines where two facets' depth planes meet and the lines where a
// polygon's depth plane meets a facet's: in each face the visible facet and the counter are
// constant; at an interior point, C = c0 + the signs of the polygons (not cast by the visible
// facet) that contain it and are strictly nearer than the visible facet, and the face is
// shadowed when C > 0.
std::vector<double> shadowed_area(const std::vector<ScreenFacet>& facets, const std::vector<ScreenFacet>& shadow,
                                  const std::vector<int>& caster, const std::vector<int>& sign, int c0, int width,
                                  int height);

// Area per (pixel, opaque facet, layers).
using AreaKey = std::pair<size_t, std::vector<int>>;  // pixel, {facet, layers...}
std::map<AreaKey, double> by_key(const std::vector<Piece>& pieces);

}  // namespace avis::oracle
