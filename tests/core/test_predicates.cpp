// The filtered plane side (exact::PlaneSide) against the exact orient3d: on random points, on
// points exactly on the plane, one ulp off it, and at large coordinates with small features,
// where the filter must hand over to the exact predicate.
#include "core/predicates.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>

using namespace avis;

namespace {

// Uniform in [-1, 1) from the generator's raw bits (independent of the library's distributions).
double unit(std::mt19937_64& g) { return double(int64_t(g() >> 11) - (int64_t(1) << 52)) / double(int64_t(1) << 52); }

Vec3 random_point(std::mt19937_64& g, double scale, const Vec3& at = Vec3(0)) {
    return at + Vec3(unit(g), unit(g), unit(g)) * scale;
}

}  // namespace

TEST_CASE("PlaneSide agrees with orient3d on random points", "[predicates]") {
    std::mt19937_64 g(12345);
    for (int k = 0; k < 20000; ++k) {
        const double scale = std::ldexp(1.0, int(g() % 60) - 30);
        const Vec3 a = random_point(g, scale), b = random_point(g, scale), c = random_point(g, scale);
        const exact::PlaneSide side(a, b, c);
        const Vec3 x = random_point(g, scale);
        REQUIRE(side(x) == exact::orient3d(a, b, c, x));
    }
}

TEST_CASE("PlaneSide is exact on and next to the plane", "[predicates]") {
    std::mt19937_64 g(777);
    int on = 0, off = 0;
    for (int k = 0; k < 5000; ++k) {
        // Small integers: a + s (b - a) + t (c - a) is exact in doubles, so x is on the plane.
        auto integer = [&] { return double(int64_t(g() % 2001) - 1000); };
        const Vec3 a(integer(), integer(), integer()), b(integer(), integer(), integer()), c(integer(), integer(), integer());
        if (exact::collinear(a, b, c)) continue;
        const exact::PlaneSide side(a, b, c);
        const double s = double(int64_t(g() % 7) - 3), t = double(int64_t(g() % 7) - 3);
        Vec3 x = a + (b - a) * s + (c - a) * t;
        REQUIRE(exact::orient3d(a, b, c, x) == 0);
        REQUIRE(side(x) == 0);
        ++on;
        // One ulp away in each coordinate in turn: a tiny nonzero determinant (or still zero).
        for (int axis = 0; axis < 3; ++axis) {
            Vec3 y = x;
            y[axis] = std::nextafter(y[axis], g() % 2 ? INFINITY : -INFINITY);
            const int o = exact::orient3d(a, b, c, y);
            REQUIRE(side(y) == o);
            off += o != 0;
        }
    }
    CHECK(on > 4000);
    CHECK(off > 4000);
}

TEST_CASE("PlaneSide on points rounded onto the plane", "[predicates]") {
    // x = a + s (b - a) + t (c - a) in doubles: within rounding of the plane, where the filtered
    // determinant's own rounding is as large as the determinant and the filter must defer.
    std::mt19937_64 g(4242);
    int deferred = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 a = random_point(g, 1), b = random_point(g, 1), c = random_point(g, 1);
        const exact::PlaneSide side(a, b, c);
        const Vec3 x = a + (b - a) * (2 * unit(g)) + (c - a) * (2 * unit(g));
        const int o = exact::orient3d(a, b, c, x);
        REQUIRE(side(x) == o);
        // The plain double determinant, for the count of cases it gets wrong.
        const Vec3 u = b - a, v = c - a, w = x - a;
        const double d = glm::dot(w, glm::cross(u, v));
        deferred += (d > 0) - (d < 0) != o;
    }
    CHECK(deferred > 100);  // the scene does stress the filter
}

TEST_CASE("PlaneSide at large coordinates with unit features", "[predicates]") {
    std::mt19937_64 g(99);
    for (int k = 0; k < 5000; ++k) {
        const Vec3 at(1e12, -3e12, 7e11);
        const Vec3 a = random_point(g, 1, at), b = random_point(g, 1, at), c = random_point(g, 1, at);
        const exact::PlaneSide side(a, b, c);
        const Vec3 x = random_point(g, 1, at);
        REQUIRE(side(x) == exact::orient3d(a, b, c, x));
    }
}
