// Fixtures shared by the exact-coverage tests: raster-space facets on given depth planes,
// random triangles and stars, and the comparison of a VisibleMap with the exact rational oracle
// (tests/oracle.hpp) per (pixel, opaque facet, transparent layers) and per facet.
#pragma once

#include "core/exact/visible_map.hpp"
#include "oracle.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace avis::exacttest {

// A raster-space facet (index `index`, id 100 + index) on the depth plane z = a x + b y + c.
inline ScreenFacet make_facet(int index, const std::vector<Ring2>& rings, double a, double b, double c) {
    ScreenFacet f;
    f.facet = index;
    f.id = 100 + index;
    for (const Ring2& r : rings) {
        ScreenRing sr;
        for (const Vec2& p : r) {
            ScreenVertex v;
            v.p = {p.x, p.y, a * p.x + b * p.y + c};
            sr.push_back(v);
        }
        f.rings.push_back(sr);
    }
    return f;
}

// A raster-space facet from literal (x, y, z) vertices, one ring (regressions keep their numbers).
inline ScreenFacet literal_facet(int index, const std::vector<std::array<double, 3>>& ring) {
    ScreenFacet f;
    f.facet = index;
    f.id = 100 + index;
    ScreenRing sr;
    for (const auto& p : ring) {
        ScreenVertex v;
        v.p = {p[0], p[1], p[2]};
        sr.push_back(v);
    }
    f.rings.push_back(sr);
    return f;
}

inline Ring2 random_triangle(std::mt19937_64& rng, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    return {{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}};
}

// A star-shaped polygon of n vertices around a random centre: concave for random radii.
inline Ring2 random_star(std::mt19937_64& rng, double lo, double hi, int n, bool convex = false) {
    std::uniform_real_distribution<double> u(lo, hi), r01(0.2, 1.0), ang(0, 2 * M_PI);
    const Vec2 c(u(rng), u(rng));
    const double radius = (hi - lo) * 0.3;
    std::vector<double> a(n);
    for (double& x : a) x = ang(rng);
    std::sort(a.begin(), a.end());
    Ring2 r;
    for (double t : a) {
        const double rr = convex ? radius : radius * r01(rng);
        r.push_back(c + rr * Vec2(std::cos(t), std::sin(t)));
    }
    return r;
}

// Area per (pixel, {opaque facet, layers front to back...}) of a VisibleMap.
inline std::map<oracle::AreaKey, double> map_by_key(const VisibleMap& m) {
    std::map<oracle::AreaKey, double> out;
    for (size_t p = 0; p < m.pixel_count(); ++p)
        for (uint32_t k = m.begin(p); k < m.end(p); ++k) {
            const VisibleRegion& r = m.regions[k];
            std::vector<int> key{r.facet};
            for (uint32_t l = 0; l < r.layer_count; ++l) key.push_back(m.layers[r.layer_first + l].facet);
            out[{p, key}] += m.area(p, r);
        }
    return out;
}

// `m` (any producer's map of `facets` on a w x h raster) against the oracle: every (pixel, facet,
// layers) area within 1e-9 px^2, and each opaque facet's total visible area.
inline void check_map_against_oracle(const VisibleMap& m, const std::vector<ScreenFacet>& facets,
                                     const std::vector<bool>& transparent, int w, int h) {
    const auto want = oracle::by_key(oracle::visible_pieces(facets, transparent, w, h));
    const auto got = map_by_key(m);
    std::map<oracle::AreaKey, std::pair<double, double>> all;
    for (const auto& [k, a] : want) all[k].first = a;
    for (const auto& [k, a] : got) all[k].second = a;
    size_t bad = 0;
    for (const auto& [k, a] : all) {
        if (std::fabs(a.first - a.second) <= 1e-9) continue;
        if (++bad > 5) break;
        std::string key;
        for (int x : k.second) key += std::to_string(x) + " ";
        INFO("pixel " << k.first % w << "," << k.first / w << " key [" << key << "] oracle " << a.first << " got "
                      << a.second);
        CHECK(std::fabs(a.first - a.second) <= 1e-9);
    }
    CHECK(bad == 0);
    std::map<int, std::pair<double, double>> per;
    for (const auto& [k, a] : all) {
        per[k.second[0]].first += a.first;
        per[k.second[0]].second += a.second;
    }
    for (const auto& [f, a] : per) {
        INFO("facet " << f);
        CHECK(a.first == Approx(a.second).margin(1e-9 * (1 + m.pixel_count())));
    }
}

// Two maps with the same regions (facet, id, layers, vertices bit for bit) in every pixel.
inline void check_same_map(const VisibleMap& a, const VisibleMap& b) {
    REQUIRE(a.pixel_count() == b.pixel_count());
    size_t bad = 0;
    for (size_t p = 0; p < a.pixel_count(); ++p) {
        bool same = a.end(p) - a.begin(p) == b.end(p) - b.begin(p);
        for (uint32_t k = 0; same && k < a.end(p) - a.begin(p); ++k) {
            const VisibleRegion& r = a.regions[a.begin(p) + k];
            const VisibleRegion& s = b.regions[b.begin(p) + k];
            same = r.facet == s.facet && r.id == s.id && r.count == s.count && r.layer_count == s.layer_count;
            for (uint32_t q = 0; same && q < r.count; ++q) same = a.points[r.first + q] == b.points[s.first + q];
            for (uint32_t q = 0; same && q < r.layer_count; ++q)
                same = a.layers[r.layer_first + q].facet == b.layers[s.layer_first + q].facet;
        }
        if (!same && ++bad <= 3) {
            INFO("pixel " << p % size_t(a.width) << "," << p / size_t(a.width));
            CHECK(same);
        }
    }
    CHECK(bad == 0);
}

}  // namespace avis::exacttest
