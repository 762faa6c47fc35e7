#include "core/fill.hpp"

namespace avis {

void build_edges(const ScreenFacet& f, int y0, int y1, std::vector<FillEdge>& edges) {
    edges.clear();
    for (const ScreenRing& r : f.rings) {
        const size_t n = r.size();
        for (size_t i = 0; i < n; ++i) {
            const ScreenVertex* a = &r[i];
            const ScreenVertex* b = &r[(i + 1) % n];
            // Canonical end first: smaller (y, x).
            if (b->p.y < a->p.y || (b->p.y == a->p.y && b->p.x < a->p.x)) std::swap(a, b);
            if (!(a->p.y < b->p.y)) continue;  // horizontal (or NaN): covers no scanline centre
            const int first = std::max(y0, (int)std::ceil(a->p.y - 0.5));
            const int end = std::min(y1, (int)std::ceil(b->p.y - 0.5));
            if (first >= end) continue;
            const double h = b->p.y - a->p.y;
            const double t = (first + 0.5 - a->p.y) / h, dt = 1.0 / h;
            FillEdge e;
            e.first = first;
            e.lines = end - first;
            e.dx = (b->p.x - a->p.x) * dt;
            e.x = a->p.x + (b->p.x - a->p.x) * t;
            e.dz = (b->p.z - a->p.z) * dt;
            e.z = a->p.z + (b->p.z - a->p.z) * t;
            e.diw = (b->inv_w - a->inv_w) * dt;
            e.iw = a->inv_w + (b->inv_w - a->inv_w) * t;
            e.da = (b->attr_w - a->attr_w) * dt;
            e.a = a->attr_w + (b->attr_w - a->attr_w) * t;
            edges.push_back(e);
        }
    }
}

}  // namespace avis
