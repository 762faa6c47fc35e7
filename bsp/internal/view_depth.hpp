// The camera's depth along its view axis with a rigorous bound on its rounding, shared by the
// tiles producer (per facet depth ranges) and the depth sort (its first test, "Q nowhere farther
// than P's nearest point", and its sort key).
#pragma once

#include "core/camera.hpp"
#include "bsp/bsp.hpp"

#include <CGAL/Gmpq.h>

#include <cmath>
#include <limits>

namespace avis::bsp {

// -(view row 2) . (p, 1): an affine function (its coefficients are the view matrix's doubles) that
// grows along every ray from the eye through a visible point (its value at the eye is a rounding
// residue, far below the near distance), and along the view direction of a parallel camera.
struct ViewDepth {
    double a, b, c, t;
    explicit ViewDepth(const Camera& cam)
        : a(-cam.view[0][2]), b(-cam.view[1][2]), c(-cam.view[2][2]), t(-cam.view[3][2]) {}

    // Widens [lo, hi] to hold the exact value of the function at the double point p. Its double
    // evaluation (4 products, 3 sums) errs by at most 4 eps (1 + 4 eps) S, S the sum of the terms'
    // magnitudes; the bound e and the subtractions v - e, v + e add rounding of at most eps (S + e)
    // more, so 2e-15 S (+ an absolute floor for underflow) bounds the whole.
    void range(const Vec3& p, double& lo, double& hi) const {
        const double v = a * p.x + b * p.y + c * p.z + t;
        const double e = 2e-15 * (std::fabs(a * p.x) + std::fabs(b * p.y) + std::fabs(c * p.z) + std::fabs(t)) + 1e-300;
        lo = std::min(lo, v - e);
        hi = std::max(hi, v + e);
    }

    // The sign of depth(p) - depth(q) for double points, exact (rational arithmetic; the offset
    // cancels). For when their ranges overlap: equal points, or depths a few ulps apart.
    int compare(const Vec3& p, const Vec3& q) const {
        if (p == q) return 0;
        using Q = CGAL::Gmpq;
        const Q d = Q(a) * (Q(p.x) - Q(q.x)) + Q(b) * (Q(p.y) - Q(q.y)) + Q(c) * (Q(p.z) - Q(q.z));
        return CGAL::sign(d);
    }

    // The same for an exact point within r of c per coordinate (a vertex filter's box): the
    // function moves by at most m = |a| r.x + |b| r.y + |c| r.z from its value at c (m's double
    // sum raised by 2e-15 of itself, each end moved one double outwards for the rounding of the
    // last subtraction or sum); an unbounded box widens to everything.
    void range(const VertexFilter& f, double& lo, double& hi) const {
        if (f.r == Vec3(0)) return range(f.c, lo, hi);
        if (!std::isfinite(f.r.x) || !std::isfinite(f.r.y) || !std::isfinite(f.r.z)) {
            lo = -std::numeric_limits<double>::infinity();
            hi = std::numeric_limits<double>::infinity();
            return;
        }
        double l = std::numeric_limits<double>::infinity(), h = -l;
        range(f.c, l, h);
        const double m = (std::fabs(a) * f.r.x + std::fabs(b) * f.r.y + std::fabs(c) * f.r.z) * (1 + 2e-15);
        const double inf = std::numeric_limits<double>::infinity();
        lo = std::min(lo, std::nextafter(l - m, -inf));
        hi = std::max(hi, std::nextafter(h + m, inf));
    }
};

}  // namespace avis::bsp
