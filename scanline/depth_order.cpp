// Exact depth order along a scanline: where two facets' depth lines cross (Watkins 1970; the
// course's scanline algorithm with facets that pierce each other). A floating-point filter with
// a forward error bound decides nearly every comparison; the rest are evaluated with exact
// rationals, so no decision depends on rounding.
#include "scanline/depth_order.hpp"

#include <CGAL/Exact_rational.h>

#include <cmath>

namespace avis::scan {

namespace {

int compare_depth_exact(const FacetSpan& a, const FacetSpan& b, double x) {
    using Q = CGAL::Exact_rational;
    const Q X(x);
    // Q is an expression-template type: name it, so no temporary outlives its expression.
    auto num = [&](const FacetSpan& s, Q& d) -> Q {
        d = Q(s.R->x) - Q(s.L->x);
        return Q(s.L->z) * d + (Q(s.R->z) - Q(s.L->z)) * (X - Q(s.L->x));
    };
    Q da, db;
    const Q na = num(a, da), nb = num(b, db);
    const Q v = na * db - nb * da;
    return CGAL::sign(v);
}

}  // namespace

int compare_depth(const FacetSpan& a, const FacetSpan& b, double x) {
    // z_s(x) = N_s / D_s with D_s = R.x - L.x > 0 and N_s = L.z D_s + (R.z - L.z)(x - L.x), so
    // sign(z_a - z_b) = sign(N_a D_b - N_b D_a): a polynomial of depth 5 in the inputs.
    const double da = a.R->x - a.L->x, db = b.R->x - b.L->x;
    const double ua = a.R->z - a.L->z, ub = b.R->z - b.L->z;
    const double va = x - a.L->x, vb = x - b.L->x;
    const double na = a.L->z * da + ua * va, nb = b.L->z * db + ub * vb;
    const double v = na * db - nb * da;
    const double ma = std::fabs(a.L->z) * da + std::fabs(ua) * std::fabs(va);
    const double mb = std::fabs(b.L->z) * db + std::fabs(ub) * std::fabs(vb);
    const double m = ma * db + mb * da;
    // Forward error of a depth-5 expression: below 5u m (u = 2^-53); 8u m leaves slack for the
    // rounding of m itself. Tiny m (possible underflow) or non-finite values go exact.
    const double bound = 8.0 * 0x1p-53 * m;
    if (m > 1e-280 && std::isfinite(m) && std::isfinite(v)) {
        if (v > bound) return 1;
        if (v < -bound) return -1;
    }
    return compare_depth_exact(a, b, x);
}

int first_hiding(const FacetSpan& g, const FacetSpan& f, int lo, int hi, uint64_t& comparisons) {
    if (lo >= hi) return hi;
    // Estimate: z_s(x) ~ z0_s + k_s x; the lines cross at x* = (z0_f - z0_g) / (k_g - k_f).
    const double kf = (f.R->z - f.L->z) / (f.R->x - f.L->x), kg = (g.R->z - g.L->z) / (g.R->x - g.L->x);
    const double zf = f.L->z - kf * f.L->x, zg = g.L->z - kg * g.L->x;
    const double xs = (zf - zg) / (kg - kf);
    int p = lo;
    if (std::isfinite(xs)) {
        const double c = std::ceil(xs - 0.5);
        p = c <= lo ? lo : c >= hi ? hi : int(c);
    }
    int a, b;  // search [a, b] for the first hiding pixel; b is known to hide
    ++comparisons;
    if (hides(g, f, p + 0.5)) {
        if (p == lo) return p;
        ++comparisons;
        if (!hides(g, f, p - 0.5)) return p;
        a = lo, b = p - 1;
    } else {
        a = p + 1, b = hi;
    }
    while (a < b) {
        const int m = a + (b - a) / 2;
        ++comparisons;
        if (hides(g, f, m + 0.5)) b = m;
        else a = m + 1;
    }
    return b;
}

}  // namespace avis::scan
