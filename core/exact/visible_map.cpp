#include "core/exact/visible_map.hpp"

#include "core/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace avis {

double ring_area_local(const Vec2* v, size_t n, const Vec2& o) {
    double a = 0;
    for (size_t k = 0; k < n; ++k) {
        const Vec2 p = v[k] - o, q = v[(k + 1) % n] - o;
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

Vec2 ring_centroid_local(const Vec2* v, size_t n, const Vec2& o) {
    double a = 0, cx = 0, cy = 0;
    for (size_t k = 0; k < n; ++k) {
        const Vec2 p = v[k] - o, q = v[(k + 1) % n] - o;
        const double c = p.x * q.y - q.x * p.y;
        a += c;
        cx += (p.x + q.x) * c;
        cy += (p.y + q.y) * c;
    }
    if (a == 0) {  // degenerate: the vertex mean
        Vec2 m(0);
        for (size_t k = 0; k < n; ++k) m += v[k] - o;
        return o + m / double(n ? n : 1);
    }
    return o + Vec2(cx, cy) / (3.0 * a);
}

namespace {
Vec2 pixel_origin(const VisibleMap& m, size_t pixel) {
    return {double(pixel % size_t(m.width)), double(pixel / size_t(m.width))};
}
}  // namespace

void VisibleMap::ring(size_t pixel, const VisibleRegion& r, Ring2& out) const {
    out.clear();
    if (r.count == 0) {
        const Vec2 o = pixel_origin(*this, pixel);
        out = {o, o + Vec2(1, 0), o + Vec2(1, 1), o + Vec2(0, 1)};
        return;
    }
    out.assign(points.begin() + r.first, points.begin() + r.first + r.count);
}

double VisibleMap::area(size_t pixel, const VisibleRegion& r) const {
    if (r.count == 0) return 1.0;
    return ring_area_local(&points[r.first], r.count, pixel_origin(*this, pixel));
}

Vec2 VisibleMap::centroid(size_t pixel, const VisibleRegion& r) const {
    const Vec2 o = pixel_origin(*this, pixel);
    if (r.count == 0) return o + Vec2(0.5);
    return ring_centroid_local(&points[r.first], r.count, o);
}

bool VisibleMap::contains(size_t pixel, const VisibleRegion& r, const Vec2& q) const {
    Ring2 tmp;
    const Vec2* v;
    size_t n;
    if (r.count == 0) {
        ring(pixel, r, tmp);
        v = tmp.data();
        n = 4;
    } else {
        v = &points[r.first];
        n = r.count;
    }
    // The winding number of q' = q + eps (1, delta) (0 < delta << 1, eps -> 0), which is on no edge:
    // a ray from q' towards +x, edges crossing its line counted with their direction. Exact for any
    // ring, so a region left a reflex turn by rounding is handled like a convex one.
    int winding = 0;
    for (size_t k = 0; k < n; ++k) {
        const Vec2& a = v[k];
        const Vec2& b = v[(k + 1) % n];
        const bool a_above = a.y > q.y, b_above = b.y > q.y;  // y == q.y is below q'
        if (a_above == b_above) continue;
        int s = exact::orient2d(a, b, q);
        if (s == 0) s = b.y > a.y ? -1 : 1;  // q' is right of the edge: the sign of -(b - a).y
        if (b_above && s > 0) ++winding;       // upward, q' on its left: the crossing is right of q'
        else if (a_above && s < 0) --winding;  // downward, q' on its right
    }
    return winding != 0;
}

const VisibleRegion* VisibleMap::at_center(size_t pixel) const {
    const Vec2 c = pixel_origin(*this, pixel) + Vec2(0.5);
    for (uint32_t k = begin(pixel); k < end(pixel); ++k)
        if (contains(pixel, regions[k], c)) return &regions[k];
    return nullptr;
}

double VisibleMap::covered(size_t pixel) const {
    double a = 0;
    for (uint32_t k = begin(pixel); k < end(pixel); ++k) a += area(pixel, regions[k]);
    return a;
}

std::vector<double> VisibleMap::facet_areas(size_t facet_count) const {
    std::vector<double> out(facet_count, 0.0);
    for (size_t p = 0; p < pixel_count(); ++p)
        for (uint32_t k = begin(p); k < end(p); ++k) {
            const VisibleRegion& r = regions[k];
            if (r.facet >= 0 && size_t(r.facet) < facet_count) out[r.facet] += area(p, r);
        }
    return out;
}

}  // namespace avis

namespace avis {

VisibleMapBuilder::VisibleMapBuilder(int width, int height) : width_(std::max(0, width)), height_(std::max(0, height)) {}

void VisibleMapBuilder::add_piece(int i, int j, const Vec2* v, size_t n, int facet, int id,
                                  const std::vector<VisibleLayer>& layers, uint32_t shadow) {
    if (i < 0 || j < 0 || i >= width_ || j >= height_ || n < 3) return;
    const double a = ring_area_local(v, n, Vec2(i, j));
    if (a == 0 || !std::isfinite(a)) return;
    Entry e{uint32_t(size_t(j) * width_ + i), {}};
    e.region.facet = facet;
    e.region.id = id;
    e.region.first = uint32_t(points_.size());
    e.region.count = uint32_t(n);
    e.region.shadow = shadow;
    if (a > 0) points_.insert(points_.end(), v, v + n);
    else points_.insert(points_.end(), std::make_reverse_iterator(v + n), std::make_reverse_iterator(v));
    e.region.layer_first = uint32_t(layers_.size());
    e.region.layer_count = uint32_t(layers.size());
    layers_.insert(layers_.end(), layers.begin(), layers.end());
    entries_.push_back(e);
}

void VisibleMapBuilder::add_full_pixel(int i, int j, int facet, int id, const std::vector<VisibleLayer>& layers,
                                       uint32_t shadow) {
    if (i < 0 || j < 0 || i >= width_ || j >= height_) return;
    Entry e{uint32_t(size_t(j) * width_ + i), {}};
    e.region.facet = facet;
    e.region.id = id;
    e.region.shadow = shadow;
    e.region.layer_first = uint32_t(layers_.size());
    e.region.layer_count = uint32_t(layers.size());
    layers_.insert(layers_.end(), layers.begin(), layers.end());
    entries_.push_back(e);
}

namespace {
// Keeps the part of convex ring `in` with coordinate `axis` >= c (keep_above) or <= c. Cut points
// get exactly c in that coordinate.
void clip_axis(const Ring2& in, int axis, double c, bool keep_above, Ring2& out) {
    out.clear();
    const size_t n = in.size();
    for (size_t k = 0; k < n; ++k) {
        const Vec2& p = in[k];
        const Vec2& q = in[(k + 1) % n];
        const bool pin = keep_above ? p[axis] >= c : p[axis] <= c;
        const bool qin = keep_above ? q[axis] >= c : q[axis] <= c;
        if (pin) out.push_back(p);
        if (pin != qin && p[axis] != c && q[axis] != c) {
            const double t = (c - p[axis]) / (q[axis] - p[axis]);
            Vec2 x = p + (q - p) * t;
            x[axis] = c;
            const int o = 1 - axis;
            x[o] = std::clamp(x[o], std::min(p[o], q[o]), std::max(p[o], q[o]));
            out.push_back(x);
        }
    }
    if (out.size() < 3) out.clear();
}
}  // namespace

void VisibleMapBuilder::add_convex_region(const Vec2* v, size_t n, int facet, int id,
                                          const std::vector<VisibleLayer>& layers, uint32_t shadow) {
    if (n < 3) return;
    Ring2 poly(v, v + n);
    if (signed_area(poly) < 0) std::reverse(poly.begin(), poly.end());
    double x0 = poly[0].x, x1 = x0, y0 = poly[0].y, y1 = y0;
    for (const Vec2& p : poly) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    const int j0 = std::max(0, int(std::floor(y0))), j1 = std::min(height_ - 1, int(std::ceil(y1)) - 1);
    Ring2 strip, tmp, cell;
    for (int j = j0; j <= j1; ++j) {
        clip_axis(poly, 1, j, true, tmp);
        clip_axis(tmp, 1, j + 1, false, strip);
        if (strip.empty()) continue;
        double sx0 = strip[0].x, sx1 = sx0;
        for (const Vec2& p : strip) sx0 = std::min(sx0, p.x), sx1 = std::max(sx1, p.x);
        const int i0 = std::max(0, int(std::floor(sx0))), i1 = std::min(width_ - 1, int(std::ceil(sx1)) - 1);
        for (int i = i0; i <= i1; ++i) {
            clip_axis(strip, 0, i, true, tmp);
            clip_axis(tmp, 0, i + 1, false, cell);
            if (cell.empty()) continue;
            if (ring_area_local(cell.data(), cell.size(), Vec2(i, j)) == 1.0) add_full_pixel(i, j, facet, id, layers, shadow);
            else add_piece(i, j, cell.data(), cell.size(), facet, id, layers, shadow);
        }
    }
}

VisibleMap VisibleMapBuilder::finish() {
    VisibleMap map(width_, height_);
    const size_t np = map.pixel_count();
    std::vector<uint32_t> start(np + 1, 0);
    for (const Entry& e : entries_) ++start[e.pixel + 1];
    for (size_t p = 0; p < np; ++p) start[p + 1] += start[p];
    map.regions.resize(entries_.size());
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (const Entry& e : entries_) map.regions[fill[e.pixel]++] = e.region;
    map.pixel_first = std::move(start);
    map.points = std::move(points_);
    map.layers = std::move(layers_);
    entries_.clear();
    return map;
}

}  // namespace avis
