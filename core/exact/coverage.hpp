// Front-to-back exact coverage, per pixel: E. Catmull, "A hidden-surface algorithm with
// anti-aliasing", SIGGRAPH 1978 (a hidden-surface computation per pixel that stops once the pixel
// is covered), made exact.
//
// Every pixel keeps the part of it not yet covered as a list of convex "free" pieces (initially
// the pixel square). A polygon added behind everything so far splits each free piece of each
// pixel it touches by its edge lines: the part inside all of them is visible (a region of the
// VisibleMap), the parts outside stay free. A pixel closes when nothing of it is free; a coarse
// mask of closed tiles lets whole polygons be culled (occluded()).
//
// Exactness: the projected doubles are the exact input. Every decision (which side of an edge line
// a vertex lies on, whether a pixel corner is inside a polygon) is an exact orientation test.
// Constructed vertices are rounded, but each is a function of the two lines it lies on only (so the
// same vertex gets the same double wherever it is built), and a vertex built on a line is known to
// be on it: a polygon sharing an edge (same two endpoints) with an earlier one splits nothing along
// that edge. Free pieces below sliver_area() (rounding leftovers, far below the 1e-9 px^2 target)
// are dropped and counted.
#pragma once

#include "core/project.hpp"
#include "core/stats.hpp"
#include "core/exact/halfplane.hpp"
#include "core/exact/visible_map.hpp"

#include <cstdint>
#include <vector>

namespace avis {

struct CoverageStats {
    size_t polygons = 0;         // add() calls
    size_t culled = 0;           // polygons skipped whole by the closed-tile mask
    size_t convex_pieces = 0;    // convex pieces after decomposing concave polygons / holes
    size_t pixel_visits = 0;     // (piece, open pixel) pairs processed
    size_t free_tested = 0;      // free pieces of open pixels tested against a piece
    size_t line_splits = 0;      // free pieces split (or classified) by an edge line
    size_t full_closes = 0;      // pixels closed in one step (all four corners inside)
    size_t regions = 0;          // visible pieces recorded
    size_t slivers = 0;          // free pieces dropped below sliver_area()
    double sliver_area = 0;      // their total area (px^2)
    size_t pixels_closed = 0;

    CoverageStats& operator+=(const CoverageStats& o);
    void write(Stats& s) const;
};

class CoverageAccumulator {
public:
    // A raster of width x height pixels (pixel (i, j) = [i, i+1] x [j, j+1]), all of it the window.
    CoverageAccumulator(int width, int height);

    // Restricts the accumulator to the window of pixels [x0, x0 + w) x [y0, y0 + h) of its raster
    // (clamped to it) and empties it. Coordinates stay raster coordinates; what falls outside the
    // window is ignored and counts as closed. finish() then returns a w x h map whose pixel p is
    // raster pixel (x0 + p % w, y0 + p / w), its region vertices in raster coordinates. The rounding
    // rules (sliver_area()) are the raster's, so a window computes what the whole raster would for
    // its pixels from the same polygons in the same order.
    void set_window(int x0, int y0, int w, int h);
    // Only the pixels of [x0, x1) x [y0, y1) inside the window receive the polygons added from now
    // on (set_window clips to the whole window): a window's pixels may be fed in different orders,
    // each part of it in its own.
    void set_clip(int x0, int y0, int x1, int y1);

    // Adds `f` (raster-space rings, rings[0] outer, others holes, even-odd; any orientation,
    // concave allowed) behind everything added so far. Only p.x, p.y of the vertices are used.
    // Transparent polygons cover nothing: they are recorded in front of whatever is added later.
    void add(const ScreenFacet& f, bool transparent);
    // The same for one convex polygon (either orientation; collinear and repeated vertices allowed).
    void add_convex(const Vec2* v, size_t n, int facet, int id, bool transparent);
    // The same for disjoint convex pieces of one facet, piece k = pts[start[k], start[k + 1]),
    // k < count: one place in the front-to-back order, as add() gives a decomposed polygon.
    void add_convex_pieces(const Vec2* pts, const uint32_t* start, size_t count, int facet, int id, bool transparent);

    // True when every pixel meeting the raster box [x0, x1] x [y0, y1] is closed (the box may
    // extend past the raster; the part outside counts as closed). Conservative: may say false.
    bool occluded(double x0, double y0, double x1, double y1) const;
    // True when every pixel is closed (nothing added later can be seen).
    bool all_closed() const { return open_pixels_ == 0; }

    // Keep, per recorded vertex, the line of its outgoing edge (VisibleMap::lines); kept across
    // set_window. A map with transparent overlays gets none.
    void set_keep_lines(bool on) { keep_lines_ = on; }

    double sliver_area() const { return sliver_; }
    const CoverageStats& stats() const { return stats_; }

    // The VisibleMap of everything added. The accumulator is left empty.
    VisibleMap finish();

    // Internal types (public so the implementation's helpers can name them).
    using Vtx = halfplane::Vtx;    // a vertex and the tag of the line of its outgoing edge
    using Line = halfplane::Line;  // canonical: a < b lexicographically

private:
    struct FreeList {
        std::vector<Vtx> v;
        std::vector<uint16_t> n;
    };
    struct Scratch {
        std::vector<int> s;
        std::vector<Vtx> cur, in, out, sq;
        std::vector<Vtx> next_v;
        std::vector<uint16_t> next_n;
    };
    struct Raw {
        uint32_t pixel;
        int32_t facet, id;
        uint32_t seq;
        uint32_t first;
        uint32_t count;  // 0: the whole pixel
        bool transparent;
    };

    void add_piece(const Vec2* v, size_t n, int facet, int id, bool transparent);
    void visit_pixel(int i, int j, const Vec2* v, size_t n, uint32_t line0, int facet, int id, bool transparent);
    void record(size_t pixel, const Vtx* v, size_t n, int facet, int id, bool transparent);
    void close_pixel(size_t pixel);
    void reset();
    VisibleMap finish_opaque();

    int raster_w_, raster_h_;
    int x0_ = 0, y0_ = 0, width_, height_;  // the window
    int cx0_ = 0, cy0_ = 0, cx1_ = 0, cy1_ = 0;  // the clip rectangle inside it
    int tiles_x_, tiles_y_;
    double sliver_;
    size_t open_pixels_;
    uint32_t seq_ = 0, cur_seq_ = 0;
    bool any_transparent_ = false;
    std::vector<uint32_t> state_;       // per pixel: 0 untouched, 1 closed, k >= 2: free_[k - 2]
    std::vector<FreeList> free_;
    std::vector<uint32_t> free_slots_;  // recycled free_ indices
    std::vector<uint16_t> tile_open_;   // open pixels per tile
    std::vector<Line> lines_;
    std::vector<Raw> raw_;
    std::vector<Vec2> raw_pts_;
    std::vector<MapLine> raw_lines_;
    bool keep_lines_ = false;
    CoverageStats stats_;
    Scratch scratch_;
};

// Tile side (pixels) of the closed-tile mask.
constexpr int kCoverageTile = 8;

}  // namespace avis
