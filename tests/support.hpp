// Test support: small generated scenes and helpers shared by the test files.
#pragma once

#include "core/camera.hpp"
#include "core/generators.hpp"
#include "core/render.hpp"
#include "core/scene.hpp"

#include <cmath>
#include <random>

namespace avis::test {

inline Facet triangle(int id, Vec3 a, Vec3 b, Vec3 c, int material = 0) {
    Facet f;
    f.id = id;
    f.material = material;
    f.rings = {{a, b, c}};
    return f;
}

// The generators live in core/generators.hpp (shared with `avis bench`).
// `n` random triangles in the cube [-1, 1]^3, some large enough to pierce each other.
inline Scene random_triangles(int n, unsigned seed, double size = 0.8) { return gen::random_triangles(n, seed, size); }

// A closed triangulated sphere (UV sphere) of radius r, `m` segments around.
inline Scene sphere(int m, double r = 1, Vec3 c = Vec3(0)) { return gen::uv_sphere(m, r, c); }

inline Camera camera(const Scene& sc, int w, int h, Vec3 eye = {0.4, 0.5, 4}, Vec3 target = {0, 0, 0}, bool ortho = false) {
    CameraSpec s;
    s.eye = eye;
    s.target = target;
    s.width = w;
    s.height = h;
    s.ortho = ortho;
    return *make_camera(s, sc.bounds());
}

}  // namespace avis::test
