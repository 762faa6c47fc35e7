#include "core/fill.hpp"

namespace avis {

void build_edges(const ScreenFacet& f, int y0, int y1, std::vector<FillEdge>& edges) {
    edges.clear();
    // 1/w and attr/w set up like x and z: from the canonical end, with the same t and dt.
    // (Inlined by force: this is the hot path of every rasterizer, and GCC would call it per edge.)
    const auto attributes = [&](const DepthEdge& d, const ScreenVertex& a, const ScreenVertex& b, double t,
                                double dt) __attribute__((always_inline)) {
        FillEdge e;
        static_cast<DepthEdge&>(e) = d;
        e.diw = (b.inv_w - a.inv_w) * dt;
        e.iw = a.inv_w + (b.inv_w - a.inv_w) * t;
        e.da = (b.attr_w - a.attr_w) * dt;
        e.a = a.attr_w + (b.attr_w - a.attr_w) * t;
        edges.push_back(e);
    };
    for_each_edge(f, y0, y1, attributes);
}

}  // namespace avis
