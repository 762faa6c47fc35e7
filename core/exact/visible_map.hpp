// The VisibleMap (docs/ARCHITECTURE.md, "Data flow"): exact visibility as disjoint screen-space regions.
// Each region is a convex polygon inside one pixel, in raster space (x right, y down, pixel (i, j)
// = [i, i+1] x [j, j+1]); convex up to the rounding of constructed vertices: a producer may leave
// a reflex turn of a few ulps where it rounds a crossing, so no consumer relies on convexity (area
// and centroid by the shoelace formula, contains() by the winding number, the shadow split by
// half-plane cuts, which keep the area of any ring). Each region is tagged with the opaque facet
// seen there (or none) and, front to back, the transparent facets in front of it. The regions of a pixel are disjoint and together cover
// exactly what the visible facets cover in that pixel; the rest of the pixel is background.
// Storing regions per pixel is what a per-pixel producer (Catmull 1978) gives naturally and what
// the box filter needs; a region-level producer splits its polygons at the pixel grid.
#pragma once

#include "core/geometry.hpp"

#include <cstdint>
#include <vector>

namespace avis {

// A transparent facet in front of a region.
struct VisibleLayer {
    int facet = -1;  // index into Scene::facets
    int id = -1;     // its facet id (pinned)
};

// One convex region inside one pixel.
struct VisibleRegion {
    int facet = -1;  // index into Scene::facets of the opaque facet seen, -1: none (layers over background)
    int id = -1;     // its facet id, -1 with facet
    uint32_t first = 0, count = 0;              // vertices in VisibleMap::points; count 0: the whole pixel
    uint32_t layer_first = 0, layer_count = 0;  // transparent facets in front, front to back
    uint32_t shadow = 0;  // bit j: the region is in the shadow of light j (core/shadow.hpp); set by
                          // Shadows::split, which cuts regions at shadow boundaries first
};

// The line of a region edge, through two points (canonical: a < b lexicographically); a pixel
// boundary x = k is (k, 0) (k, 1), y = k is (0, k) (1, k). Two edges lie on the same line when
// their MapLines are equal; NaN points: unknown.
struct MapLine {
    Vec2 a, b;
    bool operator==(const MapLine& o) const { return a == o.a && b == o.b; }
};

struct VisibleMap {
    int width = 0, height = 0;
    // Regions of pixel p = j * width + i are regions[pixel_first[p] .. pixel_first[p + 1]).
    std::vector<uint32_t> pixel_first;
    std::vector<VisibleRegion> regions;
    // Region vertices, counter-clockwise in raster space (positive signed_area with y down means
    // orient2d > 0 along the ring: every region is stored with orient2d(v[k], v[k+1], inside) > 0).
    std::vector<Vec2> points;
    std::vector<VisibleLayer> layers;
    // Empty, or one per point: the line of the edge leaving points[k] in its region, as the
    // producer cut it (the coverage accumulator keeps them when RenderContext::keep_edge_lines()).
    // SVG output merges the runs of a region boundary along one line with them (core/exact/svg.hpp).
    std::vector<MapLine> lines;

    VisibleMap() = default;
    VisibleMap(int w, int h) : width(w), height(h), pixel_first(size_t(w) * h + 1, 0) {}

    size_t pixel_count() const { return size_t(width) * height; }
    uint32_t begin(size_t pixel) const { return pixel_first[pixel]; }
    uint32_t end(size_t pixel) const { return pixel_first[pixel + 1]; }

    // The ring of region r (the pixel square, counter-clockwise, when count == 0).
    void ring(size_t pixel, const VisibleRegion& r, Ring2& out) const;
    // Exact-as-computed area (px^2) and centroid of region r of pixel `pixel`, evaluated relative
    // to the pixel corner so that rounding does not grow with the raster coordinates.
    double area(size_t pixel, const VisibleRegion& r) const;
    Vec2 centroid(size_t pixel, const VisibleRegion& r) const;
    // True when raster point q lies in region r (any simple ring), by exact orientation tests on the
    // stored doubles and a consistent boundary rule (symbolic perturbation of q towards +x, then +y): a point on
    // an edge shared by two regions belongs to exactly one of them.
    bool contains(size_t pixel, const VisibleRegion& r, const Vec2& q) const;
    // The region of `pixel` that contains its centre, or nullptr (background).
    const VisibleRegion* at_center(size_t pixel) const;
    // Covered area of the pixel: the sum of its region areas.
    double covered(size_t pixel) const;
    // Sum of region areas per facet index (opaque facet seen), for tests and statistics.
    std::vector<double> facet_areas(size_t facet_count) const;
};

// Consecutive row blocks of a map, in block order, as one W x H map with `layers`: each block
// holds per_pixel (the region count of each of its pixels, row by row), regions (their first
// relative to the block's own points) and points.
template <class Block>
VisibleMap concat_row_blocks(int W, int H, const std::vector<VisibleLayer>& layers, const std::vector<Block>& blocks) {
    VisibleMap res(W, H);
    res.layers = layers;
    size_t nreg = 0, npts = 0;
    for (const Block& b : blocks) nreg += b.regions.size(), npts += b.points.size();
    res.regions.reserve(nreg);
    res.points.reserve(npts);
    size_t pixel = 0;
    for (const Block& b : blocks) {
        const uint32_t base = uint32_t(res.points.size());
        for (uint32_t c : b.per_pixel) {
            res.pixel_first[pixel + 1] = res.pixel_first[pixel] + c;
            ++pixel;
        }
        for (VisibleRegion r : b.regions) {
            if (r.count > 0) r.first += base;
            res.regions.push_back(r);
        }
        res.points.insert(res.points.end(), b.points.begin(), b.points.end());
    }
    return res;
}

// Assembles a VisibleMap from regions given in any order (for producers other than the
// coverage accumulator, e.g. a scanline sweep's trapezoids). The caller guarantees that the regions
// it adds are disjoint.
class VisibleMapBuilder {
public:
    VisibleMapBuilder(int width, int height);
    // A convex region inside pixel (i, j) (either orientation; zero-area regions are ignored).
    // `layers`: the transparent facets in front of it, front to back.
    // `shadow`: the region's shadow mask (VisibleRegion::shadow).
    void add_piece(int i, int j, const Vec2* v, size_t n, int facet, int id,
                   const std::vector<VisibleLayer>& layers = {}, uint32_t shadow = 0);
    void add_full_pixel(int i, int j, int facet, int id, const std::vector<VisibleLayer>& layers = {},
                        uint32_t shadow = 0);
    // A convex polygon anywhere (either orientation): split at the pixel grid into per-pixel
    // pieces, clipped to the raster. Cut points lie exactly on the grid line that cuts them; pixels
    // wholly inside are stored as whole pixels.
    void add_convex_region(const Vec2* v, size_t n, int facet, int id, const std::vector<VisibleLayer>& layers = {},
                           uint32_t shadow = 0);
    VisibleMap finish();

private:
    struct Entry {
        uint32_t pixel;
        VisibleRegion region;
    };
    int width_, height_;
    std::vector<Entry> entries_;
    std::vector<Vec2> points_;
    std::vector<VisibleLayer> layers_;
};

// The pieces of a polygon clipped to one pixel are convex; these helpers work on any convex ring.
double ring_area_local(const Vec2* v, size_t n, const Vec2& origin);
Vec2 ring_centroid_local(const Vec2* v, size_t n, const Vec2& origin);

}  // namespace avis
