// Test support: small generated scenes and helpers shared by the test files.
#pragma once

#include "core/camera.hpp"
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

// `n` random triangles in the cube [-1, 1]^3, some large enough to pierce each other.
inline Scene random_triangles(int n, unsigned seed, double size = 0.8) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1), s(-size, size);
    Scene sc;
    for (int i = 0; i < n; ++i) {
        const Vec3 c(u(rng), u(rng), u(rng));
        sc.facets.push_back(triangle(i, c + Vec3(s(rng), s(rng), s(rng)), c + Vec3(s(rng), s(rng), s(rng)),
                                     c + Vec3(s(rng), s(rng), s(rng))));
    }
    return sc;
}

// A closed triangulated sphere (UV sphere) of radius r, `m` segments around.
inline Scene sphere(int m, double r = 1, Vec3 c = Vec3(0)) {
    Scene sc;
    auto p = [&](int i, int j) {
        const double th = M_PI * i / m, ph = 2 * M_PI * j / (2 * m);
        return c + r * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
    };
    int id = 0;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < 2 * m; ++j) {
            const Vec3 a = p(i, j), b = p(i + 1, j), cc = p(i + 1, j + 1), d = p(i, j + 1);
            if (i > 0) sc.facets.push_back(triangle(id++, a, d, cc));
            if (i < m - 1) sc.facets.push_back(triangle(id++, a, cc, b));
        }
    return sc;
}

inline Camera camera(const Scene& sc, int w, int h, Vec3 eye = {0.4, 0.5, 4}, Vec3 target = {0, 0, 0}, bool ortho = false) {
    CameraSpec s;
    s.eye = eye;
    s.target = target;
    s.width = w;
    s.height = h;
    s.ortho = ortho;
    return *make_camera(s, sc.bounds());
}

// Fraction of samples where two id images differ.
inline double id_mismatch(const SampleImage& a, const SampleImage& b) {
    size_t n = 0;
    for (size_t k = 0; k < a.id.size(); ++k) n += a.id[k] != b.id[k];
    return double(n) / a.id.size();
}

}  // namespace avis::test
