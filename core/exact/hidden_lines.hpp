// Exact hidden-line removal (`avis draw`): the visible (and, on request, hidden) parts of a
// scene's feature lines for one camera, in continuous image space.
//
// Feature lines: mesh boundaries (an edge of one facet), silhouettes (an edge of two facets whose
// planes have the eye on different sides, exact orient3d), creases (the angle between the two
// facets' normals above the crease angle: a choice of what to draw, not a visibility decision),
// edges of three or more facets, and the intersection lines of facets that pierce each other
// (every vertex of each strictly on both sides of the other's plane).
//
// Visibility (Appel's edge-against-face test made exact): a point P of a line is hidden when a
// facet not owning the line lies strictly between the eye and P: the ray from the eye through P
// passes strictly inside the facet (every wedge plane through the eye and a facet edge has P
// strictly on the facet's side) and P is strictly beyond the facet's plane. Along a segment
// A + t (B - A) every such condition is affine in t, so one occluder hides one open interval of t,
// whose ends are roots t = f(A) / (f(A) - f(B)) of plane functions f that are determinants of
// input doubles: the signs are exact orient3d, the roots are compared by interval arithmetic and,
// when the intervals overlap, exactly (CGAL::Mpzf). The visible parts are the complement of the
// union of those intervals, so visibility changes only at exact events. Degenerate cases follow
// the exact rules: a line exactly behind an edge shared by two facets that are not a silhouette
// there (or a diagonal of a facet's own triangulation) is hidden (the surface continues across
// that edge in projection); a line lying in an occluder's plane is hidden only by a coplanar
// facet earlier in the scene than every facet owning the line (core/depth_tie.hpp's rule for
// equal depths). Facets are occluders through their triangulation (core/triangulate.hpp),
// clipped by the near plane in a perspective view (the lines too): a clipped occluder keeps its
// input triangle's plane, the rounded cut points only bound its side wedges.
//
// Only the construction of points is rounded: a piece's ends are the roots rounded to doubles,
// intersection lines end at edge-plane crossings rounded to doubles (and are then lines between
// those points), image points are the camera's projection of the rounded 3D points.
#pragma once

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/scene.hpp"
#include "core/stats.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace avis {

enum class LineKind : uint8_t { boundary, silhouette, crease, nonmanifold, intersection };
const char* line_kind_name(LineKind k);

// A feature line: the segment a -> b of world space, the facets owning it (indices into
// Scene::facets: owners[first, first + count) of LineDrawing::owners).
struct FeatureLine {
    Vec3 a, b;
    int32_t node_a = -1, node_b = -1;  // endpoint ids (equal points, equal ids); -1: a clip point
    uint32_t owner_first = 0, owner_count = 0;
    LineKind kind = LineKind::boundary;
};

// A piece of a line between two consecutive visibility events: t in [t0, t1] of the line's
// segment (after the near-plane clip: FeatureLine::a, b are then the clipped points), visible or
// hidden. end0/end1: the piece starts at the line's endpoint a (t0 == 0) / ends at b (t1 == 1).
struct LinePiece {
    uint32_t line = 0;
    double t0 = 0, t1 = 1;
    bool visible = true;
    bool end0 = true, end1 = true;
};

// Pieces chained into polylines (raster space: x right, y down, one unit per pixel).
struct Stroke {
    std::vector<Vec2> points;
    std::vector<int> ids;  // facet ids of the lines drawn, in order, each once
    bool visible = true;
    double length = 0;
};

struct LineOptions {
    double crease_angle = 30;   // degrees: two facets meeting at a larger angle make a crease
    bool hidden = false;        // also keep the hidden pieces (LineDrawing: visible == false)
    bool intersections = true;  // the intersection lines of piercing facets
    int threads = 0;            // 0: all cores; the result does not depend on it
};

struct LineDrawing {
    int width = 0, height = 0;
    std::vector<FeatureLine> lines;
    std::vector<int32_t> owners;
    std::vector<LinePiece> pieces;  // line by line, increasing t
    std::vector<Stroke> strokes;    // the visible strokes in pen order, then the hidden ones
    size_t count[5] = {0, 0, 0, 0, 0};  // lines per LineKind
    size_t occluders = 0, pair_tests = 0, exact_compares = 0;
    size_t intersection_cells = 0;  // grid cell entries of the intersection search (linear in the triangles)
    double visible_length = 0, hidden_length = 0;  // px, of the strokes
    double travel = 0;                             // pen-up travel between the visible strokes (px)
};

// The whole drawing: lines, visibility, pieces, strokes. Stats: counts and phase times.
LineDrawing draw_lines(const Scene& scene, const Camera& cam, const LineOptions& opt, Stats* stats = nullptr);

// The raster point of a piece's parameter t (the rounded 3D point projected).
Vec2 line_point(const LineDrawing& d, const Camera& cam, const LinePiece& p, double t);

struct LineStyle {
    double stroke_width = 1;  // px (SVG user units; PDF points at 1 unit per pixel)
    int precision = -1;       // decimals of the coordinates; -1: the shortest that round-trips
};

// SVG: a layer (inkscape:groupmode="layer", vpype's convention) of visible strokes and, when the
// drawing has them, a dashed grey layer of hidden strokes; no fills; each path carries data-ids
// (the facet ids) and the layer its kind.
std::string encode_lines_svg(const LineDrawing& d, const LineStyle& style);
Status write_lines_svg(const std::string& path, const LineDrawing& d, const LineStyle& style);
// PDF through cairo (when the build has it: lines_pdf_available()).
bool lines_pdf_available();
Status write_lines_pdf(const std::string& path, const LineDrawing& d, const LineStyle& style);

}  // namespace avis
