#include "core/generators.hpp"

#include <algorithm>
#include <array>

#include <cmath>
#include <map>
#include <random>
#include <utility>

namespace avis::gen {

namespace {

Facet triangle(int id, const Vec3& a, const Vec3& b, const Vec3& c) {
    Facet f;
    f.id = id;
    f.rings = {{a, b, c}};
    return f;
}

void finish(Scene& sc) {
    sc.report.input_faces = sc.facets.size();
    for (const Facet& f : sc.facets) {
        sc.report.rings += f.rings.size();
        sc.report.input_vertices += f.vertex_count();
    }
    Object o;
    o.name = "generated";
    o.facet_count = sc.facets.size();
    sc.objects = {o};
}

}  // namespace

Scene random_triangles(int n, unsigned seed, double size) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1), s(-size, size);
    Scene sc;
    for (int i = 0; i < n; ++i) {
        const Vec3 c(u(rng), u(rng), u(rng));
        sc.facets.push_back(triangle(i, c + Vec3(s(rng), s(rng), s(rng)), c + Vec3(s(rng), s(rng), s(rng)),
                                     c + Vec3(s(rng), s(rng), s(rng))));
    }
    finish(sc);
    return sc;
}

Scene uv_sphere(int m, double r, Vec3 c) {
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
    finish(sc);
    return sc;
}

Scene bumpy_sphere(int facets, unsigned seed) {
    const int m = std::max(2, int(std::lround((1 + std::sqrt(1.0 + std::max(0, facets))) / 2)));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    // Bumps: unit directions, signed heights, widths (radians).
    struct Bump {
        Vec3 d;
        double h, w;
    };
    std::vector<Bump> bumps;
    for (int k = 0; k < 24; ++k) {
        Vec3 d(u(rng), u(rng), u(rng));
        if (glm::length(d) < 1e-3) d = Vec3(0, 0, 1);
        bumps.push_back({glm::normalize(d), 0.12 * u(rng), 0.15 + 0.2 * std::fabs(u(rng))});
    }
    const double jitter = 0.1 * M_PI / m;  // a tenth of the grid spacing
    auto radial = [&](const Vec3& d) {
        double r = 1;
        for (const Bump& b : bumps) {
            const double a = std::acos(std::clamp(glm::dot(d, b.d), -1.0, 1.0)) / b.w;
            r += b.h * std::exp(-a * a);
        }
        return std::max(0.2, r + jitter * u(rng));
    };
    auto dir = [&](int i, int j) {
        const double th = M_PI * i / m, ph = M_PI * j / m;
        return Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
    };
    // Rows 1 .. m-1 of 2m vertices each (column j mod 2m), then the poles.
    std::vector<Vec3> v;
    v.reserve(size_t(2 * m) * (m - 1) + 2);
    for (int i = 1; i < m; ++i)
        for (int j = 0; j < 2 * m; ++j) {
            const Vec3 d = dir(i, j);
            v.push_back(radial(d) * d);
        }
    const Vec3 north = radial(Vec3(0, 1, 0)) * Vec3(0, 1, 0), south = radial(Vec3(0, -1, 0)) * Vec3(0, -1, 0);
    auto p = [&](int i, int j) -> const Vec3& {
        if (i == 0) return north;
        if (i == m) return south;
        return v[size_t(i - 1) * (2 * m) + size_t(j % (2 * m))];
    };
    Scene sc;
    sc.facets.reserve(size_t(4) * m * (m - 1));
    int id = 0;
    // (a, b, c, d) = (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1). theta grows along a -> b, phi
    // along a -> d, and d_phi x d_theta points outward, so (a, d, c) and (a, c, b) are wound outward.
    // The first is degenerate in the top row (a = d = north), the second in the bottom row.
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < 2 * m; ++j) {
            const Vec3 &a = p(i, j), &b = p(i + 1, j), &c = p(i + 1, j + 1), &d = p(i, j + 1);
            if (i > 0) sc.facets.push_back(triangle(id++, a, d, c));
            if (i < m - 1) sc.facets.push_back(triangle(id++, a, c, b));
        }
    finish(sc);
    return sc;
}

Scene icosphere(int level) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<Vec3> v{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                        {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (Vec3& p : v) p = glm::normalize(p);
    std::vector<std::array<int, 3>> f{{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<int, int>, int> mid;
        auto m = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back(glm::normalize(v[a] + v[b]));
            return mid[key] = int(v.size()) - 1;
        };
        std::vector<std::array<int, 3>> g;
        g.reserve(f.size() * 4);
        for (auto [a, b, c] : f) {
            const int ab = m(a, b), bc = m(b, c), ca = m(c, a);
            g.push_back({a, ab, ca});
            g.push_back({b, bc, ab});
            g.push_back({c, ca, bc});
            g.push_back({ab, bc, ca});
        }
        f = std::move(g);
    }
    Scene sc;
    for (size_t i = 0; i < f.size(); ++i) sc.facets.push_back(triangle(int(i), v[f[i][0]], v[f[i][1]], v[f[i][2]]));
    finish(sc);
    return sc;
}

Scene torus(int nu, int nv, double R, double r) {
    Scene sc;
    auto p = [&](int i, int j) {
        const double u = 2 * M_PI * (i % nu) / nu, v = 2 * M_PI * (j % nv) / nv;
        return Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    };
    int id = 0;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            sc.facets.push_back(triangle(id++, p(i, j), p(i + 1, j), p(i + 1, j + 1)));
            sc.facets.push_back(triangle(id++, p(i, j), p(i + 1, j + 1), p(i, j + 1)));
        }
    finish(sc);
    return sc;
}

Scene piercing_quads(int n) {
    Scene sc;
    const double cell = 2.0 / n, half = 0.75 * cell;  // quads overlap their neighbours
    int id = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double cx = -1 + (i + 0.5) * cell, cy = -1 + (j + 0.5) * cell;
            const double tilt = ((i + j) % 2 ? 1 : -1) * 0.6 * cell;
            Facet q;
            q.id = id++;
            q.rings = {{{cx - half, cy - half, -tilt}, {cx + half, cy - half, -tilt}, {cx + half, cy + half, tilt},
                        {cx - half, cy + half, tilt}}};
            sc.facets.push_back(q);
        }
    finish(sc);
    return sc;
}

Scene holey_facets(int holes, int spikes) {
    Scene sc;
    auto star = [&](double z, double dx, int id) {
        Facet f;
        f.id = id;
        Ring3 outer;
        for (int k = 0; k < 2 * spikes; ++k) {
            const double a = M_PI * k / spikes, r = k % 2 ? 0.55 : 1.0;
            outer.push_back({dx + r * std::cos(a), r * std::sin(a), z});
        }
        f.rings.push_back(outer);
        // Square holes on a g x g grid inside the disk of radius 0.5 (inside the star's inner radius).
        int g = 1;
        while (0.6 * g * g < holes) ++g;
        const double cell = 1.0 / g, h = 0.3 * cell;
        int made = 0;
        for (int j = 0; j < g && made < holes; ++j)
            for (int i = 0; i < g && made < holes; ++i) {
                const double x = -0.5 + (i + 0.5) * cell, y = -0.5 + (j + 0.5) * cell;
                if (std::hypot(std::abs(x) + h, std::abs(y) + h) >= 0.5) continue;
                f.rings.push_back({{dx + x - h, y - h, z}, {dx + x - h, y + h, z}, {dx + x + h, y + h, z}, {dx + x + h, y - h, z}});
                ++made;
            }
        sc.facets.push_back(f);
    };
    star(0, 0, 0);
    star(-0.5, 0.3, 1);
    sc.facets.push_back(triangle(2, {-1.2, -0.2, -1}, {1.2, -0.1, 0.6}, {0.1, 0.9, 0.2}));
    finish(sc);
    return sc;
}

Scene terrain(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const double ph1 = u(rng) * M_PI, ph2 = u(rng) * M_PI;
    std::vector<double> hgt(size_t(n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
            hgt[size_t(j) * (n + 1) + i] =
                0.25 * std::sin(3 * x + ph1) * std::cos(2 * y + ph2) + 0.1 * std::sin(7 * x * y) + 0.02 * u(rng);
        }
    auto p = [&](int i, int j) { return Vec3(-1 + 2.0 * i / n, hgt[size_t(j) * (n + 1) + i], -1 + 2.0 * j / n); };
    Scene sc;
    int id = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            sc.facets.push_back(triangle(id++, p(i, j), p(i, j + 1), p(i + 1, j + 1)));
            sc.facets.push_back(triangle(id++, p(i, j), p(i + 1, j + 1), p(i + 1, j)));
        }
    finish(sc);
    return sc;
}

TexturePtr checkerboard(int n, int squares) {
    std::vector<Vec3> t(size_t(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) t[size_t(j) * n + i] = Vec3(((i * squares / n) + (j * squares / n)) % 2);
    return std::make_shared<Texture>("checkerboard", n, n, std::move(t));
}

Scene textured_terrain(int n, unsigned seed) {
    Scene s = terrain(n, seed);
    s.textures.push_back(checkerboard(256, 16));
    Material m;
    m.name = "checkerboard";
    m.texture = 0;
    m.color = Vec3(1);
    s.materials.push_back(m);
    for (Facet& f : s.facets) {
        f.material = int(s.materials.size()) - 1;
        f.uvs.assign(f.rings.size(), {});
        for (size_t r = 0; r < f.rings.size(); ++r)
            for (const Vec3& p : f.rings[r]) f.uvs[r].push_back(Vec2(p.x, p.y) * 2.0);
    }
    return s;
}

Generated generate(const std::string& kind, int size, unsigned seed) {
    Generated g{kind + ":" + std::to_string(size), {}};
    if (kind == "soup") g.scene = random_triangles(size, seed);
    else if (kind == "quads") g.scene = piercing_quads(size);
    else if (kind == "holes") g.scene = holey_facets(size);
    else if (kind == "terrain") g.scene = terrain(size, seed);
    else if (kind == "textured") g.scene = textured_terrain(size, seed);
    else if (kind == "sphere") g.scene = uv_sphere(size);
    else if (kind == "icosphere") g.scene = icosphere(size);
    else if (kind == "bumpy") g.scene = bumpy_sphere(size, seed);
    else g.name.clear();  // unknown kind: empty name
    return g;
}

}  // namespace avis::gen
