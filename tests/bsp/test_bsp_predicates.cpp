// The BSP kernel's filtered predicates against an independent rational oracle (CGAL::Gmpq), on
// random, exactly degenerate (points and cut vertices exactly on planes) and one-ulp-perturbed
// input, for the three kinds of vertices (the style of CGAL's Filtered_kernel/test/Static_filters).
#include "bsp_testing.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avis;
using namespace avis::test;

namespace {

struct QPlane {
    QPoint n;
    Q d;  // n . x + d
};
QPlane qplane(const BspTree& t, int32_t p) {
    const bsp::Plane& P = t.planes[p];
    const QPoint a = qpoint(t.points[P.a]), b = qpoint(t.points[P.b]), c = qpoint(t.points[P.c]);
    const Q u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2], v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
    QPlane r{{u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0}, 0};
    r.d = -(r.n[0] * a[0] + r.n[1] * a[1] + r.n[2] * a[2]);
    return r;
}
Q value(const QPlane& p, const QPoint& x) { return p.n[0] * x[0] + p.n[1] * x[1] + p.n[2] * x[2] + p.d; }

// The exact point of a vertex, computed here independently of the kernel.
QPoint qvertex(const BspTree& t, const bsp::Vertex& v) {
    if (v.kind == bsp::Vertex::input) return qpoint(t.points[v.a]);
    if (v.kind == bsp::Vertex::edge) {
        const QPoint a = qpoint(t.points[v.a]), b = qpoint(t.points[v.b]);
        const QPlane P = qplane(t, v.c);
        const Q s = value(P, a) / (value(P, a) - value(P, b));
        return {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])};
    }
    const QPlane A = qplane(t, v.a), B = qplane(t, v.b), C = qplane(t, v.c);
    auto det = [](const QPoint& r0, const QPoint& r1, const QPoint& r2) {
        return r0[0] * (r1[1] * r2[2] - r1[2] * r2[1]) - r0[1] * (r1[0] * r2[2] - r1[2] * r2[0]) +
               r0[2] * (r1[0] * r2[1] - r1[1] * r2[0]);
    };
    const Q D = det(A.n, B.n, C.n);
    const QPoint rhs{-A.d, -B.d, -C.d};
    QPoint x;
    for (int i = 0; i < 3; ++i) {
        QPoint r0 = A.n, r1 = B.n, r2 = C.n;
        r0[i] = rhs[0], r1[i] = rhs[1], r2[i] = rhs[2];
        x[i] = det(r0, r1, r2) / D;
    }
    return x;
}

}  // namespace

TEST_CASE("filtered side predicates agree with rationals on degenerate and perturbed input", "[bsp][exact]") {
    std::mt19937_64 rng(42);
    std::uniform_int_distribution<int> grid(-8, 8);
    std::uniform_real_distribution<double> u(-1, 1);
    for (double scale : {1.0, 1e12, 1e-12, 0.1}) {
        BspTree t;
        auto add_point = [&](Vec3 p) {
            t.points.push_back(p);
            t.vertices.push_back({bsp::Vertex::input, int32_t(t.points.size() - 1), 0, 0});
            t.vfilters.push_back({p, Vec3(0)});
            return int32_t(t.points.size() - 1);
        };
        auto add_plane = [&](int32_t a, int32_t b, int32_t c) {
            t.planes.push_back({a, b, c});
            t.filters.push_back(bsp::plane_filter(t.points[a], t.points[b], t.points[c]));
            return int32_t(t.planes.size() - 1);
        };
        auto gp = [&] { return scale * Vec3(grid(rng), grid(rng), grid(rng)); };
        // Planes through grid points; points on them exactly (a + (b - a) + (c - a)), next to them
        // by one ulp, and random.
        for (int i = 0; i < 40; ++i) {
            int32_t a = add_point(gp()), b = add_point(gp()), c = add_point(gp());
            if (bsp::collinear_points(t.points[a], t.points[b], t.points[c])) continue;
            add_plane(a, b, c);
            const Vec3 on = t.points[b] + t.points[c] - t.points[a];
            add_point(on);
            add_point({std::nextafter(on.x, 1e300), on.y, on.z});
            add_point({on.x, std::nextafter(on.y, -1e300), on.z});
            add_point(scale * Vec3(u(rng), u(rng), u(rng)) * 8.0);
        }
        const bsp::Kernel k(t);
        const size_t np = t.planes.size(), npts = t.points.size();
        // Edge vertices: segments between points, cut by planes they cross (or touch).
        for (int i = 0; i < 400; ++i) {
            const int32_t a = int32_t(rng() % npts), b = int32_t(rng() % npts), p = int32_t(rng() % np);
            const int sa = k.side(t.points[a], p), sb = k.side(t.points[b], p);
            if (sa * sb >= 0) continue;
            const bsp::Vertex v{bsp::Vertex::edge, a, b, p};
            t.vertices.push_back(v);
            t.vfilters.push_back(k.box(v));
        }
        // Triple vertices: three planes in general position.
        for (int i = 0; i < 400; ++i) {
            const int32_t a = int32_t(rng() % np), b = int32_t(rng() % np), c = int32_t(rng() % np);
            const QPlane A = qplane(t, a), B = qplane(t, b), C = qplane(t, c);
            const Q D = A.n[0] * (B.n[1] * C.n[2] - B.n[2] * C.n[1]) - A.n[1] * (B.n[0] * C.n[2] - B.n[2] * C.n[0]) +
                        A.n[2] * (B.n[0] * C.n[1] - B.n[1] * C.n[0]);
            if (D == 0) continue;
            const bsp::Vertex v{bsp::Vertex::triple, a, b, c};
            t.vertices.push_back(v);
            t.vfilters.push_back(k.box(v));
        }
        size_t zeros = 0, tested = 0;
        for (uint32_t v = 0; v < t.vertices.size(); ++v) {
            const QPoint x = qvertex(t, t.vertices[v]);
            for (int32_t p = 0; p < int32_t(np); ++p) {
                const int expect = CGAL::sign(value(qplane(t, p), x));
                INFO("scale " << scale << " vertex " << v << " kind " << int(t.vertices[v].kind) << " plane " << p);
                REQUIRE(k.side(v, p) == expect);
                zeros += expect == 0;
                ++tested;
            }
            // The doubles of constructed vertices are within rounding of the exact point.
            const auto e = k.exact(v);
            for (int c = 0; c < 3; ++c) CHECK(e[c] == x[c]);
        }
        INFO("scale " << scale);
        CHECK(zeros > 40);  // degenerate cases were exercised
        CHECK(tested > 10000);
    }
}
