#include "core/signed_volume.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>

namespace avis {

int volume_sign(const std::vector<std::span<const Vec3>>& polygons, const Vec3& ref) {
    using IA = CGAL::Interval_nt<false>;
    CGAL::Protect_FPU_rounding<true> guard;
    IA sum(0);
    for (const std::span<const Vec3>& p : polygons) {
        if (p.size() < 3) continue;
        const IA ax = IA(p[0].x) - ref.x, ay = IA(p[0].y) - ref.y, az = IA(p[0].z) - ref.z;
        for (size_t i = 1; i + 1 < p.size(); ++i) {
            const Vec3& b = p[i];
            const Vec3& d = p[i + 1];
            const IA bx = IA(b.x) - ref.x, by = IA(b.y) - ref.y, bz = IA(b.z) - ref.z;
            const IA dx = IA(d.x) - ref.x, dy = IA(d.y) - ref.y, dz = IA(d.z) - ref.z;
            sum += ax * (by * dz - bz * dy) - ay * (bx * dz - bz * dx) + az * (bx * dy - by * dx);
        }
    }
    if (sum.inf() > 0) return 1;
    if (sum.sup() < 0) return -1;
    return 0;
}

}  // namespace avis
