#include "core/scene.hpp"

namespace avis {

size_t Facet::vertex_count() const {
    size_t n = 0;
    for (const Ring3& r : rings) n += r.size();
    return n;
}

Bounds Scene::bounds() const {
    Bounds b;
    for (const Facet& f : facets)
        for (const Ring3& r : f.rings)
            for (const Vec3& p : r) b.add(p);
    return b;
}

int Scene::max_id() const {
    int m = -1;
    for (const Facet& f : facets) m = std::max(m, f.id);
    return m;
}

}  // namespace avis
