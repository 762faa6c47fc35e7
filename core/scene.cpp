#include "core/scene.hpp"

#include <cstring>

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

namespace {

// One 64-bit word into the hash state (a multiply-xorshift mix, as in splitmix64).
inline uint64_t mix(uint64_t h, uint64_t w) {
    h ^= w + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xbf58476d1ce4e5b9ull;
    return h ^ (h >> 31);
}

inline uint64_t bits(double d) {
    uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return u;
}

}  // namespace

uint64_t geometry_hash(const Scene& scene) {
    uint64_t h = mix(0x61766973u, scene.facets.size());
    for (const Facet& f : scene.facets) {
        h = mix(h, f.rings.size());
        for (const Ring3& r : f.rings) {
            h = mix(h, r.size());
            for (const Vec3& p : r) h = mix(mix(mix(h, bits(p.x)), bits(p.y)), bits(p.z));
        }
    }
    return h;
}

}  // namespace avis
