// The depth planes both Warnock variants compare: the tie rule's (core/depth_tie.hpp), through
// core/project's depth_triple, compared by interval arithmetic and exactly when that is uncertain.
#pragma once

#include "core/depth_tie.hpp"
#include "core/project.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>

namespace avis::warnock {

// A facet's depth plane: the three raster vertices of depth_triple, absent when it has no area.
struct DepthPlane {
    bool ok = false;
    Vec3 p0, p1, p2;
    explicit DepthPlane(const ScreenFacet& f) { ok = depth_triple(f, p0, p1, p2); }
    DepthPlane() = default;
};

using IA = CGAL::Interval_nt<false>;  // needs the rounding mode set upward (Protect_FPU_rounding)

inline IA plane_depth(const DepthPlane& P, const Vec2& s) {
    const IA ax = IA(P.p1.x) - P.p0.x, ay = IA(P.p1.y) - P.p0.y, az = IA(P.p1.z) - P.p0.z;
    const IA bx = IA(P.p2.x) - P.p0.x, by = IA(P.p2.y) - P.p0.y, bz = IA(P.p2.z) - P.p0.z;
    const IA nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    return IA(P.p0.z) - (nx * (IA(s.x) - P.p0.x) + ny * (IA(s.y) - P.p0.y)) / nz;
}

// The depth at s of plane P in doubles (a choice, never a decision).
inline double approx_depth(const DepthPlane& P, const Vec2& s) {
    CGAL::Protect_FPU_rounding<true> guard;
    return CGAL::to_double(plane_depth(P, s));
}

// -1: f nearer at s, +1: g nearer, 0: equal depth; both planes must exist. `exact` counts the
// comparisons the intervals could not decide.
inline int depth_order(const DepthPlane& pf, const DepthPlane& pg, const ScreenFacet& f, const ScreenFacet& g,
                       const Vec2& s, long long& exact) {
    {
        CGAL::Protect_FPU_rounding<true> guard;
        const IA d = plane_depth(pf, s) - plane_depth(pg, s);
        if (d.inf() > 0) return 1;
        if (d.sup() < 0) return -1;
    }
    ++exact;
    int o = 0;
    DepthTieRule::compare_depth(f, g, s, o);
    return o;
}

}  // namespace avis::warnock
