#include "core/shadow.hpp"

#include "core/predicates.hpp"
#include "core/scene.hpp"

#include <cmath>

namespace avis {

Result<ShadowMethod> ShadowOptions::parse(const std::string& s) {
    if (s == "none") return ShadowMethod::none;
    if (s == "volume") return ShadowMethod::volume;
    if (s == "map") return ShadowMethod::map;
    if (s == "object") return ShadowMethod::object;
    return Error{"", 0, "--shadows '" + s + "': expected none, volume, map or object"};
}

bool shadow_counts(const Scene& scene, const ShadowPolygon& p, int receiver, double z, double depth) {
    if (receiver < 0 || receiver == p.caster || !(z < depth)) return false;
    if (!p.cap || p.ring.size() < 3) return true;
    if (depth - z > 1e-9 * (std::abs(z) + std::abs(depth))) return true;
    const Vec3 &a = p.ring[0], &b = p.ring[1], &c = p.ring[2];
    for (const Ring3& r : scene.facets[receiver].rings)
        for (const Vec3& q : r)
            if (exact::orient3d(a, b, c, q) != 0) return true;
    return false;  // the receiver lies in the cap's plane
}

}  // namespace avis
