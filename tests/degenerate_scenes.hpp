// Degenerate scenes and their cameras, shared by the tests of every algorithm: the scanline and
// the BSP painter (ids against the z-buffer) and the exact-coverage tests (both exact producers
// against each other and the oracle): coplanar overlapping facets with a T-junction, three slabs
// overlapping cyclically, facets crossing the eye plane.
#pragma once

#include "scanline_testing.hpp"

#include <cmath>

namespace avis::degenerate {

// A rectangle parallel to the screen at height z.
inline Facet rect(int id, double x0, double y0, double x1, double y1, double z) {
    return scantest::planar_facet(id, {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}, 0, 0, z);
}

// Facets 0 and 1 coplanar and overlapping on a tilted plane; facets 2..5 a T-junction in front.
inline Scene coplanar_and_t_junction() {
    Scene s;
    s.facets.push_back(scantest::planar_facet(0, {{{-7, -7}, {1, -7}, {1, 1}, {-7, 1}}}, 0.25, 0.125, 0));
    s.facets.push_back(scantest::planar_facet(1, {{{-3, -3}, {5, -3}, {2, 4}}}, 0.25, 0.125, 0));
    s.facets.push_back(rect(2, 2, -7, 7, -2, 3));
    s.facets.push_back(rect(3, 2, -2, 4.5, 3, 3));
    s.facets.push_back(rect(4, 4.5, -2, 7, 3, 3));
    s.facets.push_back(rect(5, -1, 3, 7, 7, 3));
    return s;
}

// Three slabs around a triangle, each rising along its length: each one lies over the next where
// they cross and under the previous one (no depth order of the facets exists).
inline Scene cyclic_slabs() {
    Scene s;
    for (int k = 0; k < 3; ++k) {
        const double t = 2 * M_PI * k / 3, c = std::cos(t), sn = std::sin(t);
        Ring2 r;
        for (const Vec2& p : {Vec2(-6, -3), Vec2(6, -3), Vec2(6, -1), Vec2(-6, -1)})
            r.push_back({std::round((c * p.x - sn * p.y) * 1024) / 1024, std::round((sn * p.x + c * p.y) * 1024) / 1024});
        // z = 0.25 * (coordinate along the slab), rounded to a plane of dyadic coefficients.
        s.facets.push_back(scantest::planar_facet(k, {r}, std::round(0.25 * c * 64) / 64, std::round(0.25 * sn * 64) / 64, 0));
    }
    return s;
}

// A ground, a ramp through the eye of eye_plane_camera and random facets above the ground.
inline Scene eye_plane_scene() {
    Scene s;
    s.facets.push_back(scantest::planar_facet(0, {{{-50, -50}, {50, -50}, {50, 50}, {-50, 50}}}, 0, 0, 0));
    s.facets.push_back(scantest::planar_facet(1, {{{-3, -60}, {3, -60}, {3, 60}, {-3, 60}}}, 0, 0.5, -1));
    for (const Facet& f : scantest::random_scene(5, 10, 2).facets) {
        Facet g = f;
        g.id = int(s.facets.size());
        for (Ring3& ring : g.rings)
            for (Vec3& p : ring) p.z += 2;
        s.facets.push_back(g);
    }
    return s;
}

// Inside the scene's bounds, above the ground, beside the ramp.
inline Camera eye_plane_camera(const Scene& s, int w, int h) {
    CameraSpec spec;
    spec.eye = {0, -4, 1};
    spec.target = {0, 10, 0.5};
    spec.up = {0, 0, 1};
    spec.width = w;
    spec.height = h;
    spec.fov_deg = 70;
    return make_camera(spec, s.bounds()).value();
}

// Looks down -z at the square [-8, 8]^2 with a parallel projection: raster = 4 (x + 8), 4 (8 - y)
// up to the rounding of the camera matrices, so grid points land on (or within ulps of) pixel
// corners, centres and scanlines.
inline Camera grid_camera(const Scene& s) {
    CameraSpec spec;
    spec.eye = {0, 0, 10};
    spec.target = {0, 0, 0};
    spec.fov_deg = 2 * std::atan(0.8) * 180 / M_PI;  // h = 10 tan(fov / 2) = 8
    spec.width = spec.height = 64;
    spec.ortho = true;
    return make_camera(spec, s.bounds()).value();
}

}  // namespace avis::degenerate
