// Plain geometric value types shared by every module (double precision, GLM).
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace avis {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat4 = glm::dmat4;

// A closed polygon boundary; the last vertex connects back to the first.
using Ring3 = std::vector<Vec3>;
using Ring2 = std::vector<Vec2>;

// Axis-aligned bounding box; empty until a point is added.
struct Bounds {
    Vec3 lo{std::numeric_limits<double>::infinity()};
    Vec3 hi{-std::numeric_limits<double>::infinity()};

    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    void add(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void add(const Bounds& b) {
        if (!b.empty()) {
            add(b.lo);
            add(b.hi);
        }
    }
    Vec3 center() const { return (lo + hi) * 0.5; }
    Vec3 size() const { return empty() ? Vec3(0) : hi - lo; }
    double diagonal() const { return glm::length(size()); }
    Vec3 corner(int i) const { return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}; }
};

inline bool finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// Newell's normal of a ring (not normalised; length = 2 * area for a planar ring).
inline Vec3 newell_normal(const Ring3& r) {
    Vec3 n(0);
    for (size_t i = 0, k = r.size(); i < k; ++i) {
        const Vec3& a = r[i];
        const Vec3& b = r[(i + 1) % k];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

// Signed area of a 2D ring (counter-clockwise positive in a y-up frame).
inline double signed_area(const Ring2& r) {
    double a = 0;
    for (size_t i = 0, k = r.size(); i < k; ++i) {
        const Vec2& p = r[i];
        const Vec2& q = r[(i + 1) % k];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

std::string to_string(const Vec3& v);

}  // namespace avis
