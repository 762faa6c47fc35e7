// Degenerate scenes and their cameras, shared by the tests of every algorithm: the sample
// algorithms (ids against the z-buffer) and the exact-coverage tests (the exact producers against
// each other and the oracle): zero-area facets, duplicated facets, coplanar overlapping facets
// with a T-junction, three slabs overlapping cyclically, facets crossing the eye plane; and the
// checks of their images that the sample algorithms share.
#pragma once

#include "scanline_testing.hpp"

#include <cmath>
#include <functional>

namespace avis::degenerate {

// A rectangle parallel to the screen at height z.
inline Facet rect(int id, double x0, double y0, double x1, double y1, double z) {
    return scantest::planar_facet(id, {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}, 0, 0, z);
}

// Zero-area facets and a square (facet 2) with repeated corners and collinear midpoints, for
// grid_camera: a segment along the diagonal x + y = 64 in raster space, which passes through
// pixel centres, behind the square (the projection's rounding leaves a sliver that may hold those
// centres, as in core fill), a point, a vertical and a horizontal segment in front.
inline Scene zero_area_scene() {
    Scene s;
    s.facets.push_back(scantest::planar_facet(0, {{{-6, -6}, {6, 6}, {0, 0}}}, 0, 0, -1));
    s.facets.push_back(scantest::planar_facet(1, {{{-6, 2}, {-6, 2}, {-6, 2}}}, 0, 0, 1));
    s.facets.push_back(scantest::planar_facet(2, {{{-5, -5}, {-5, -5}, {0, -5}, {5, -5}, {5, 0}, {5, 5}, {5, 5}, {-5, 5}}},
                                              0, 0, 0));
    s.facets.push_back(scantest::planar_facet(3, {{{-4.25, -7}, {-4.25, 7}, {-4.25, 0}}}, 0, 0, 2));
    s.facets.push_back(scantest::planar_facet(4, {{{-7, 6.3}, {7, 6.3}, {0, 6.3}}}, 0, 0, 2));
    return s;
}

// Pixels of an image of zero_area_scene() by grid_camera where the square is seen: 40 x 40 (the
// 10 x 10 square at 4 px per unit, pixel centres in [-5, 5)).
inline size_t square_pixels(const SampleImage& img) {
    size_t n = 0;
    for (int id : img.id) n += id == 2;
    return n;
}

// Every facet of `s` twice in a row: the copies of facet k have ids 2k and 2k + 1.
inline Scene duplicated(const Scene& s) {
    Scene out;
    for (const Facet& f : s.facets)
        for (int copy = 0; copy < 2; ++copy) {
            Facet g = f;
            g.id = int(out.facets.size());
            out.facets.push_back(g);
        }
    return out;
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

// Pixel centres of [2, 7] x [-7, 7] that an image of coplanar_and_t_junction() by grid_camera
// leaves to facets 0 and 1 or to nothing: 0 when the T-junction is watertight.
inline size_t t_junction_gaps(const SampleImage& img) {
    size_t gaps = 0;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
            const double x = (i + 0.5) / 4 - 8, y = 8 - (j + 0.5) / 4;
            if (x > 2 && x < 7 && y > -7 && y < 7) gaps += img.id[j * 64 + i] < 2;
        }
    return gaps;
}

// Who `render` shows where exactly two slabs of cyclic_slabs() overlap (each slab rendered alone
// tells which ones cover a pixel): true when that relation is a cycle, as it must be.
inline bool slabs_seen_cyclically(const Scene& slabs, const std::function<SampleImage(const Scene&)>& render) {
    std::vector<SampleImage> alone;
    for (int k = 0; k < 3; ++k) {
        Scene one;
        one.facets.push_back(slabs.facets[k]);
        one.facets[0].id = k;
        alone.push_back(render(one));
    }
    const SampleImage img = render(slabs);
    bool over[3][3] = {};
    for (size_t p = 0; p < img.id.size(); ++p) {
        int in[3], n = 0;
        for (int k = 0; k < 3; ++k)
            if (alone[k].id[p] >= 0) in[n++] = k;
        if (n == 2) over[img.id[p]][img.id[p] == in[0] ? in[1] : in[0]] = true;
    }
    return (over[0][1] && over[1][2] && over[2][0]) || (over[1][0] && over[2][1] && over[0][2]);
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
