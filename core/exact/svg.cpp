// SVG output of a VisibleMap (see svg.hpp).
#include "core/exact/svg.hpp"

#include "core/exact/exact_render.hpp"
#include "core/io/image.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <unordered_map>

namespace avis {

namespace {

struct PtHash {
    size_t operator()(const Vec2& p) const {
        const std::hash<double> h;
        return h(p.x) * 73856093u ^ h(p.y) * 19349663u;
    }
};

void put_num(std::string& s, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
}

std::string hex_color(const Vec3& c) {
    static const char* d = "0123456789abcdef";
    std::string s = "#";
    for (int k = 0; k < 3; ++k) {
        const int v = int(std::lround(std::clamp(srgb_encode(std::clamp(c[k], 0.0, 1.0)), 0.0, 1.0) * 255));
        s += d[v >> 4];
        s += d[v & 15];
    }
    return s;
}

struct Key {
    std::vector<int> ids;  // facet, then layer facets
    uint32_t shadow = 0;   // lit and shadowed parts of a facet are separate paths
    bool operator<(const Key& o) const { return ids != o.ids ? ids < o.ids : shadow < o.shadow; }
};

struct Group {
    std::vector<std::pair<Vec2, Vec2>> edges;
    Vec3 color{0};
    double area = 0;
};

// The closed subpaths of a group's boundary after cancelling shared edges.
void group_path(Group& g, std::string& d) {
    // Split edges on pixel-boundary lines at the group's vertices lying on them.
    std::map<double, std::vector<double>> on_x, on_y;  // x = k: the y's; y = k: the x's
    for (const auto& [a, b] : g.edges) {
        for (const Vec2& p : {a, b}) {
            if (p.x == std::floor(p.x)) on_x[p.x].push_back(p.y);
            if (p.y == std::floor(p.y)) on_y[p.y].push_back(p.x);
        }
    }
    for (auto* m : {&on_x, &on_y})
        for (auto& [k, v] : *m) {
            std::sort(v.begin(), v.end());
            v.erase(std::unique(v.begin(), v.end()), v.end());
        }
    std::vector<std::pair<Vec2, Vec2>> split;
    split.reserve(g.edges.size());
    for (const auto& [a, b] : g.edges) {
        const bool vert = a.x == b.x && a.x == std::floor(a.x), hor = a.y == b.y && a.y == std::floor(a.y);
        if (!vert && !hor) {
            split.push_back({a, b});
            continue;
        }
        const std::vector<double>& cuts = vert ? on_x[a.x] : on_y[a.y];
        const double s = vert ? a.y : a.x, t = vert ? b.y : b.x;
        const Vec2 a0 = a;  // clang < 16 cannot capture a structured binding
        auto at = [&](double u) { return vert ? Vec2(a0.x, u) : Vec2(u, a0.y); };
        Vec2 prev = a;
        if (s < t) {
            for (auto it = std::upper_bound(cuts.begin(), cuts.end(), s); it != cuts.end() && *it < t; ++it)
                split.push_back({prev, at(*it)}), prev = at(*it);
        } else {
            auto it = std::lower_bound(cuts.begin(), cuts.end(), s);
            while (it != cuts.begin() && *(it - 1) > t) {
                --it;
                split.push_back({prev, at(*it)}), prev = at(*it);
            }
        }
        split.push_back({prev, b});
    }
    // Cancel opposite pairs.
    struct PairHash {
        size_t operator()(const std::pair<Vec2, Vec2>& e) const { return PtHash()(e.first) * 31 + PtHash()(e.second); }
    };
    std::unordered_map<std::pair<Vec2, Vec2>, int, PairHash> count;
    for (const auto& e : split) {
        auto rev = count.find({e.second, e.first});
        if (rev != count.end() && rev->second > 0) {
            if (--rev->second == 0) count.erase(rev);
        } else {
            ++count[e];
        }
    }
    // Chain what is left into closed loops (every vertex has as many edges in as out).
    std::unordered_multimap<Vec2, Vec2, PtHash> out;
    for (const auto& [e, n] : count)
        for (int k = 0; k < n; ++k) out.emplace(e.first, e.second);
    while (!out.empty()) {
        auto it = out.begin();
        const Vec2 start = it->first;
        Vec2 cur = it->second;
        out.erase(it);
        d += 'M';
        put_num(d, start.x), d += ' ', put_num(d, start.y);
        while (cur != start) {
            d += 'L';
            put_num(d, cur.x), d += ' ', put_num(d, cur.y);
            auto nx = out.find(cur);
            if (nx == out.end()) break;  // cannot happen for closed rings; stop the loop anyway
            cur = nx->second;
            out.erase(nx);
        }
        d += 'Z';
    }
}

}  // namespace

std::string encode_svg(const VisibleMap& map, const RenderContext& ctx) {
    std::map<Key, Group> groups;
    Ring2 ring;
    for (size_t p = 0; p < map.pixel_count(); ++p)
        for (uint32_t k = map.begin(p); k < map.end(p); ++k) {
            const VisibleRegion& r = map.regions[k];
            Key key;
            key.ids.push_back(r.facet);
            for (uint32_t l = 0; l < r.layer_count; ++l) key.ids.push_back(map.layers[r.layer_first + l].facet);
            key.shadow = r.shadow;
            Group& g = groups[key];
            const double a = map.area(p, r);
            g.area += a;
            g.color += a * region_color(map, p, r, ctx);
            map.ring(p, r, ring);
            for (size_t q = 0; q < ring.size(); ++q) g.edges.push_back({ring[q], ring[(q + 1) % ring.size()]});
        }
    std::string s;
    s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(map.width) + "\" height=\"" +
         std::to_string(map.height) + "\" viewBox=\"0 0 " + std::to_string(map.width) + " " +
         std::to_string(map.height) + "\">\n";
    s += "<rect width=\"100%\" height=\"100%\" fill=\"" + hex_color(ctx.scene().background) + "\"/>\n";
    for (auto& [key, g] : groups) {
        std::string d;
        group_path(g, d);
        if (d.empty()) continue;
        const Vec3 c = g.area > 0 ? g.color / g.area : Vec3(0);
        s += "<path";
        if (key.ids[0] >= 0) s += " data-facet-id=\"" + std::to_string(ctx.scene().facets[key.ids[0]].id) + "\"";
        s += " fill=\"" + hex_color(c) + "\" d=\"" + d + "\"/>\n";
    }
    s += "</svg>\n";
    return s;
}

Status write_svg(const std::string& path, const VisibleMap& map, const RenderContext& ctx) {
    return write_file_atomic(path, encode_svg(map, ctx));
}

}  // namespace avis
