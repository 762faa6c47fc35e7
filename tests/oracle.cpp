#include "oracle.hpp"

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>

namespace avis::oracle {

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = EK::FT;
using EP = EK::Point_2;
using Traits = CGAL::Arr_segment_traits_2<EK>;
using Arr = CGAL::Arrangement_2<Traits>;

// Exact depth plane z = a x + b y + c of a projected facet.
struct DepthPlane {
    FT a, b, c;
    bool ok = false;
};

// The plane through three of the facet's projected vertices: the
// first, the one farthest from it, and the one farthest from the line of those two (the choice of
// scanline/exact_sweep.cpp: a triple that is collinear in world space projects to a sliver whose
// plane extrapolates the depth wildly, so "the first non-collinear triple" is not enough).
DepthPlane depth_plane(const ScreenFacet& f) {
    std::vector<Vec3> pts;
    for (const ScreenRing& r : f.rings)
        for (const ScreenVertex& v : r) pts.push_back(v.p);
    DepthPlane d;
    if (pts.size() < 3) return d;
    size_t qi = 0, ri = 0;
    double best = -1;
    for (size_t k = 1; k < pts.size(); ++k) {
        const double dd = (pts[k].x - pts[0].x) * (pts[k].x - pts[0].x) + (pts[k].y - pts[0].y) * (pts[k].y - pts[0].y);
        if (dd > best) best = dd, qi = k;
    }
    best = -1;
    for (size_t k = 1; k < pts.size(); ++k) {
        const double c = std::fabs((pts[qi].x - pts[0].x) * (pts[k].y - pts[0].y) - (pts[qi].y - pts[0].y) * (pts[k].x - pts[0].x));
        if (c > best) best = c, ri = k;
    }
    const Vec3 &p = pts[0], &q = pts[qi], &r = pts[ri];
    if (CGAL::collinear(EP(p.x, p.y), EP(q.x, q.y), EP(r.x, r.y))) return d;
    EK::Plane_3 pl(EK::Point_3(p.x, p.y, p.z), EK::Point_3(q.x, q.y, q.z), EK::Point_3(r.x, r.y, r.z));
    // A x + B y + C z + D = 0, C != 0 since the projection is not degenerate.
    d.a = -pl.a() / pl.c();
    d.b = -pl.b() / pl.c();
    d.c = -pl.d() / pl.c();
    d.ok = true;
    return d;
}

// Even-odd containment of a point that lies on no ring edge.
bool inside(const ScreenFacet& f, const EP& p) {
    bool in = false;
    for (const ScreenRing& r : f.rings)
        for (size_t k = 0; k < r.size(); ++k) {
            EP a(r[k].p.x, r[k].p.y), b(r[(k + 1) % r.size()].p.x, r[(k + 1) % r.size()].p.y);
            if ((a.y() > p.y()) == (b.y() > p.y())) continue;
            // Crossing of the horizontal through p: is it to the right of p?
            const CGAL::Orientation o = CGAL::orientation(a, b, p);
            if ((b.y() > a.y()) == (o == CGAL::LEFT_TURN)) in = !in;
        }
    return in;
}

// A closed axis-aligned box of raster space (doubles: bounds of input coordinates, exact).
struct Box {
    double x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    bool empty() const { return x0 > x1 || y0 > y1; }
    Box operator&(const Box& o) const {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
};

// The bounding box of a projected facet's vertices.
Box bounds(const ScreenFacet& f) {
    Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const ScreenRing& r : f.rings)
        for (const ScreenVertex& v : r) {
            b.x0 = std::min(b.x0, v.p.x), b.y0 = std::min(b.y0, v.p.y);
            b.x1 = std::max(b.x1, v.p.x), b.y1 = std::max(b.y1, v.p.y);
        }
    return b;
}

// The segments of an arrangement of visibility, in the order they are added.
struct Segments {
    std::vector<Traits::X_monotone_curve_2> segs;
    void add(const EP& a, const EP& b) {
        if (a != b) segs.emplace_back(a, b);
    }
    // Every ring edge of f.
    void edges(const ScreenFacet& f) {
        for (const ScreenRing& r : f.rings)
            for (size_t k = 0; k < r.size(); ++k)
                add(EP(r[k].p.x, r[k].p.y), EP(r[(k + 1) % r.size()].p.x, r[(k + 1) % r.size()].p.y));
    }
    // The pixel grid lines of a width x height image.
    void grid(int width, int height) {
        for (int i = 0; i <= width; ++i) add(EP(i, 0), EP(i, height));
        for (int j = 0; j <= height; ++j) add(EP(0, j), EP(width, j));
    }
    // The line where two depth planes meet, clipped to `box` (none if either is missing, they are
    // parallel, or the box is empty). Their depth order can only matter where both facets cover
    // a point, so the box is the intersection of their bounding boxes with the image.
    void meet(const DepthPlane& p, const DepthPlane& q, const Box& box) {
        if (!p.ok || !q.ok || box.empty()) return;
        const FT a = p.a - q.a, b = p.b - q.b, c = p.c - q.c;
        if (a == 0 && b == 0) return;
        const EK::Line_2 line(a, b, c);
        const EK::Iso_rectangle_2 rect(EP(box.x0, box.y0), EP(box.x1, box.y1));
        if (auto x = CGAL::intersection(line, rect))
            if (const EK::Segment_2* s = boost::get<EK::Segment_2>(&*x)) add(s->source(), s->target());
    }
    Arr arrangement() const {
        Arr arr;
        CGAL::insert(arr, segs.begin(), segs.end());
        return arr;
    }
};

// A bounded face of an arrangement that lies in one pixel of a width x height image: an interior
// point, the pixel holding it and the exact area.
struct FaceSample {
    EP pt;
    size_t pixel = 0;
    FT area = 0;
};

// The sample of a bounded face: false for a degenerate face or one outside the image. The interior
// point is on a vertical line between the two smallest vertex abscissae, midway between two
// boundary crossings.
bool face_sample(Arr::Face_const_handle face, int width, int height, FaceSample& s) {
    // Boundary: the outer ccb and the holes.
    std::vector<Arr::Ccb_halfedge_const_circulator> ccbs{face->outer_ccb()};
    for (auto h = face->holes_begin(); h != face->holes_end(); ++h) ccbs.push_back(*h);
    FT xmin = face->outer_ccb()->source()->point().x();
    std::vector<FT> xs;
    FT area = 0;
    for (size_t c = 0; c < ccbs.size(); ++c) {
        auto e = ccbs[c];
        FT a = 0;
        do {
            const EP& p = e->source()->point();
            const EP& q = e->target()->point();
            a += p.x() * q.y() - q.x() * p.y();
            xs.push_back(p.x());
            if (c == 0 && p.x() < xmin) xmin = p.x();
        } while (++e != ccbs[c]);
        area += c == 0 ? CGAL::abs(a) / 2 : -CGAL::abs(a) / 2;
    }
    FT xnext = xmin;
    bool have = false;
    for (const FT& x : xs)
        if (x > xmin && (!have || x < xnext)) xnext = x, have = true;
    if (!have) return false;  // degenerate face
    const FT x0 = (xmin + xnext) / 2;
    std::vector<FT> ys;
    for (size_t c = 0; c < ccbs.size(); ++c) {
        auto e = ccbs[c];
        do {
            const EP& p = e->source()->point();
            const EP& q = e->target()->point();
            if ((p.x() < x0) != (q.x() < x0)) ys.push_back(p.y() + (q.y() - p.y()) * (x0 - p.x()) / (q.x() - p.x()));
        } while (++e != ccbs[c]);
    }
    std::sort(ys.begin(), ys.end());
    // Each edge is seen once per side of the face: an edge with the face on both sides (an
    // antenna) gives a repeated crossing. The first interval between distinct crossings that is
    // inside by the even-odd count holds an interior point.
    bool found = false;
    EP pt;
    for (size_t k = 0; k + 1 < ys.size(); k += 2)
        if (ys[k] < ys[k + 1]) {
            pt = EP(x0, (ys[k] + ys[k + 1]) / 2);
            found = true;
            break;
        }
    if (!found) return false;
    if (pt.x() < 0 || pt.y() < 0 || pt.x() > width || pt.y() > height) return false;
    int i = int(std::floor(CGAL::to_double(pt.x()))), j = int(std::floor(CGAL::to_double(pt.y())));
    while (FT(i) > pt.x()) --i;
    while (FT(i + 1) < pt.x()) ++i;
    while (FT(j) > pt.y()) --j;
    while (FT(j + 1) < pt.y()) ++j;
    if (i < 0 || j < 0 || i >= width || j >= height) return false;
    s.pt = pt;
    s.pixel = size_t(j) * width + i;
    s.area = area;
    return true;
}

}  // namespace

std::vector<Piece> visible_pieces(const std::vector<ScreenFacet>& facets, const std::vector<bool>& transparent,
                                  int width, int height) {
    Segments segs;
    for (const ScreenFacet& f : facets) segs.edges(f);
    segs.grid(width, height);
    std::vector<DepthPlane> planes;
    std::vector<Box> boxes;
    const Box image{0, 0, double(width), double(height)};
    for (const ScreenFacet& f : facets) planes.push_back(depth_plane(f)), boxes.push_back(bounds(f) & image);
    for (size_t f = 0; f < facets.size(); ++f)
        for (size_t g = f + 1; g < facets.size(); ++g) segs.meet(planes[f], planes[g], boxes[f] & boxes[g]);
    const Arr arr = segs.arrangement();

    std::vector<Piece> out;
    for (auto fit = arr.faces_begin(); fit != arr.faces_end(); ++fit) {
        FaceSample s;
        if (fit->is_unbounded() || !face_sample(fit, width, height, s)) continue;
        std::vector<std::pair<FT, size_t>> cover;
        for (size_t f = 0; f < facets.size(); ++f)
            if (planes[f].ok && inside(facets[f], s.pt))
                cover.emplace_back(planes[f].a * s.pt.x() + planes[f].b * s.pt.y() + planes[f].c, f);
        std::sort(cover.begin(), cover.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
        Piece piece;
        piece.pixel = s.pixel;
        for (const auto& [z, f] : cover) {
            if (transparent[f]) {
                piece.layers.push_back(facets[f].facet);
            } else {
                piece.facet = facets[f].facet;
                break;
            }
        }
        if (piece.facet < 0 && piece.layers.empty()) continue;
        piece.area = CGAL::to_double(s.area);
        out.push_back(std::move(piece));
    }
    return out;
}


std::vector<double> shadowed_area(const std::vector<ScreenFacet>& facets, const std::vector<ScreenFacet>& shadow,
                                  const std::vector<int>& caster, const std::vector<int>& sign, int c0, int W, int H) {
    Segments segs;
    for (const ScreenFacet& f : facets) segs.edges(f);
    for (const ScreenFacet& f : shadow) segs.edges(f);
    segs.grid(W, H);
    std::vector<DepthPlane> fp, sp;
    std::vector<Box> fb, sb;
    const Box image{0, 0, double(W), double(H)};
    for (const ScreenFacet& f : facets) fp.push_back(depth_plane(f)), fb.push_back(bounds(f) & image);
    for (const ScreenFacet& f : shadow) sp.push_back(depth_plane(f)), sb.push_back(bounds(f) & image);
    for (size_t f = 0; f < facets.size(); ++f) {
        for (size_t g = f + 1; g < facets.size(); ++g) segs.meet(fp[f], fp[g], fb[f] & fb[g]);
        for (size_t s = 0; s < shadow.size(); ++s) segs.meet(fp[f], sp[s], fb[f] & sb[s]);
    }
    const Arr arr = segs.arrangement();
    std::vector<double> out(size_t(W) * H, 0.0);
    for (auto fit = arr.faces_begin(); fit != arr.faces_end(); ++fit) {
        FaceSample face;
        if (fit->is_unbounded() || !face_sample(fit, W, H, face)) continue;
        const EP& pt = face.pt;
        // The visible facet: the nearest opaque one containing pt.
        int seen = -1;
        FT zseen = 0;
        for (size_t f = 0; f < facets.size(); ++f) {
            if (!fp[f].ok || !inside(facets[f], pt)) continue;
            const FT z = fp[f].a * pt.x() + fp[f].b * pt.y() + fp[f].c;
            if (seen < 0 || z < zseen) seen = int(f), zseen = z;
        }
        if (seen < 0) continue;
        int C = c0;
        for (size_t s = 0; s < shadow.size(); ++s) {
            if (caster[s] == facets[seen].facet || !sp[s].ok || !inside(shadow[s], pt)) continue;
            const FT z = sp[s].a * pt.x() + sp[s].b * pt.y() + sp[s].c;
            if (z < zseen) C += sign[s];
        }
        if (C > 0) out[face.pixel] += CGAL::to_double(face.area);
    }
    return out;
}

std::map<AreaKey, double> by_key(const std::vector<Piece>& pieces) {
    std::map<AreaKey, double> m;
    for (const Piece& p : pieces) {
        std::vector<int> k{p.facet};
        k.insert(k.end(), p.layers.begin(), p.layers.end());
        m[{p.pixel, k}] += p.area;
    }
    return m;
}


}  // namespace avis::oracle
