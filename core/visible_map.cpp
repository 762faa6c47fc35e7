#include "core/visible_map.hpp"

#include "core/exact.hpp"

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
    for (size_t k = 0; k < n; ++k) {
        const Vec2& a = v[k];
        const Vec2& b = v[(k + 1) % n];
        if (a == b) continue;
        int s = exact::orient2d(a, b, q);
        if (s == 0) {
            // q + eps (1, delta): the sign of -(b - a).y, then of (b - a).x.
            const Vec2 d = b - a;
            s = d.y != 0 ? (d.y < 0 ? 1 : -1) : (d.x > 0 ? 1 : -1);
        }
        if (s < 0) return false;
    }
    return true;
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
