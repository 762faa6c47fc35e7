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

struct Edge {
    Vec2 a, b;
    MapLine line;
};

struct Group {
    std::vector<Edge> edges;
    Vec3 color{0};
    double area = 0;
};

// The closed loops of a group's boundary after cancelling shared edges, each vertex where the
// boundary goes on along the same line dropped.
void group_loops(Group& g, std::vector<Ring2>& loops, std::vector<Edge>* boundary = nullptr) {
    // Split edges on pixel-boundary lines at the group's vertices lying on them.
    std::map<double, std::vector<double>> on_x, on_y;  // x = k: the y's; y = k: the x's
    for (const Edge& e : g.edges) {
        for (const Vec2& p : {e.a, e.b}) {
            if (p.x == std::floor(p.x)) on_x[p.x].push_back(p.y);
            if (p.y == std::floor(p.y)) on_y[p.y].push_back(p.x);
        }
    }
    for (auto* m : {&on_x, &on_y})
        for (auto& [k, v] : *m) {
            std::sort(v.begin(), v.end());
            v.erase(std::unique(v.begin(), v.end()), v.end());
        }
    std::vector<Edge> split;
    split.reserve(g.edges.size());
    for (const Edge& e : g.edges) {
        const Vec2 a = e.a, b = e.b;
        const bool vert = a.x == b.x && a.x == std::floor(a.x), hor = a.y == b.y && a.y == std::floor(a.y);
        if (!vert && !hor) {
            split.push_back(e);
            continue;
        }
        const std::vector<double>& cuts = vert ? on_x[a.x] : on_y[a.y];
        const double s = vert ? a.y : a.x, t = vert ? b.y : b.x;
        auto at = [&](double u) { return vert ? Vec2(a.x, u) : Vec2(u, a.y); };
        Vec2 prev = a;
        if (s < t) {
            for (auto it = std::upper_bound(cuts.begin(), cuts.end(), s); it != cuts.end() && *it < t; ++it)
                split.push_back({prev, at(*it), e.line}), prev = at(*it);
        } else {
            auto it = std::lower_bound(cuts.begin(), cuts.end(), s);
            while (it != cuts.begin() && *(it - 1) > t) {
                --it;
                split.push_back({prev, at(*it), e.line}), prev = at(*it);
            }
        }
        split.push_back({prev, b, e.line});
    }
    // Cancel opposite pairs.
    struct PairHash {
        size_t operator()(const std::pair<Vec2, Vec2>& e) const { return PtHash()(e.first) * 31 + PtHash()(e.second); }
    };
    struct Count {
        int n = 0;
        MapLine line;
    };
    std::unordered_map<std::pair<Vec2, Vec2>, Count, PairHash> count;
    for (const Edge& e : split) {
        auto rev = count.find({e.b, e.a});
        if (rev != count.end() && rev->second.n > 0) {
            if (--rev->second.n == 0) count.erase(rev);
        } else {
            Count& c = count[{e.a, e.b}];
            if (c.n++ == 0) c.line = e.line;
        }
    }
    // Chain what is left into closed loops (every vertex has as many edges in as out), in a
    // fixed order (the smallest remaining edge first), then drop the vertices between two edges
    // of one line.
    std::vector<std::pair<std::pair<Vec2, Vec2>, MapLine>> left;
    for (const auto& [e, c] : count)
        for (int k = 0; k < c.n; ++k) left.push_back({e, c.line});
    auto less_pt = [](const Vec2& p, const Vec2& q) { return p.x != q.x ? p.x < q.x : p.y < q.y; };
    std::sort(left.begin(), left.end(), [&](const auto& x, const auto& y) {
        if (x.first.first != y.first.first) return less_pt(x.first.first, y.first.first);
        return less_pt(x.first.second, y.first.second);
    });
    if (boundary)  // what is left of the group's edges, before the chaining
        for (const auto& [e, l] : left) boundary->push_back({e.first, e.second, l});
    std::unordered_multimap<Vec2, std::pair<Vec2, MapLine>, PtHash> out;
    for (const auto& [e, l] : left) out.emplace(e.first, std::pair{e.second, l});
    std::vector<Vec2> pts;
    std::vector<MapLine> lns;
    for (const auto& [e0, l0] : left) {
        auto it = out.equal_range(e0.first);
        auto hit = out.end();
        for (auto i = it.first; i != it.second; ++i)
            if (i->second.first == e0.second) hit = i;
        if (hit == out.end()) continue;  // used by an earlier loop
        const Vec2 start = e0.first;
        pts.assign(1, start);
        lns.assign(1, hit->second.second);
        Vec2 cur = hit->second.first;
        out.erase(hit);
        while (cur != start) {
            auto nx = out.find(cur);
            if (nx == out.end()) break;  // cannot happen for closed rings; stop the loop anyway
            pts.push_back(cur);
            lns.push_back(nx->second.second);
            cur = nx->second.first;
            out.erase(nx);
        }
        Ring2 loop;
        const size_t m = pts.size();
        for (size_t k = 0; k < m; ++k)
            if (!(lns[(k + m - 1) % m] == lns[k])) loop.push_back(pts[k]);
        if (loop.size() >= 3) loops.push_back(std::move(loop));
        else if (loop.empty() && m >= 3) loops.push_back(Ring2(pts.begin(), pts.end()));  // one line all round: keep it
    }
}

}  // namespace

std::vector<SvgRegion> svg_regions(const VisibleMap& map, const RenderContext& ctx, std::vector<Ring2>* covered) {
    std::map<Key, Group> groups;
    Group all;
    Ring2 ring;
    const bool lines = map.lines.size() == map.points.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const MapLine unknown{{nan, nan}, {nan, nan}};
    // A whole pixel's side q (0: top, 1: right, 2: bottom, 3: left, the ring's order) whose
    // neighbour across it is a whole pixel of the same key alone in its pixel: both sides would
    // cancel, so neither is listed.
    auto same_key = [&](const VisibleRegion& a, const VisibleRegion& b) {
        if (a.facet != b.facet || a.shadow != b.shadow || a.layer_count != b.layer_count) return false;
        for (uint32_t l = 0; l < a.layer_count; ++l)
            if (map.layers[a.layer_first + l].facet != map.layers[b.layer_first + l].facet) return false;
        return true;
    };
    auto whole_twin = [&](size_t p, const VisibleRegion& r, size_t side) {
        if (map.end(p) - map.begin(p) != 1) return false;
        const long long i = (long long)(p % size_t(map.width)), j = (long long)(p / size_t(map.width));
        const long long di[4] = {0, 1, 0, -1}, dj[4] = {-1, 0, 1, 0};
        const long long ni = i + di[side], nj = j + dj[side];
        if (ni < 0 || nj < 0 || ni >= map.width || nj >= map.height) return false;
        const size_t np = size_t(nj) * size_t(map.width) + size_t(ni);
        if (map.end(np) - map.begin(np) != 1) return false;
        const VisibleRegion& o = map.regions[map.begin(np)];
        return o.count == 0 && same_key(r, o);
    };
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
            const size_t n = ring.size();
            for (size_t q = 0; q < n; ++q) {
                if (r.count == 0 && whole_twin(p, r, q)) continue;  // cancels with the neighbour's side
                MapLine l = unknown;
                if (r.count == 0) {  // the whole pixel: its four sides
                    const Vec2 &u = ring[q], &v = ring[(q + 1) % n];
                    l = u.x == v.x ? MapLine{{u.x, 0}, {u.x, 1}} : MapLine{{0, u.y}, {1, u.y}};
                } else if (lines) {
                    l = map.lines[r.first + q];
                }
                g.edges.push_back({ring[q], ring[(q + 1) % n], l});
            }
        }
    std::vector<SvgRegion> res;
    for (auto& [key, g] : groups) {
        SvgRegion s;
        s.facet = key.ids[0];
        s.layers.assign(key.ids.begin() + 1, key.ids.end());
        s.shadow = key.shadow;
        s.area = g.area;
        s.color = g.area > 0 ? g.color / g.area : Vec3(0);
        group_loops(g, s.loops, covered ? &all.edges : nullptr);  // the union: the keys' boundaries merged
        g = {};
        if (!s.loops.empty()) res.push_back(std::move(s));
    }
    if (covered) group_loops(all, *covered);
    return res;
}

std::string encode_svg(const VisibleMap& map, const RenderContext& ctx) {
    std::vector<Ring2> covered;
    const std::vector<SvgRegion> regions = svg_regions(map, ctx, &covered);
    auto path_data = [](const std::vector<Ring2>& loops) {
        std::string d;
        for (const Ring2& loop : loops) {
            for (size_t k = 0; k < loop.size(); ++k) {
                d += k ? 'L' : 'M';
                put_num(d, loop[k].x), d += ' ', put_num(d, loop[k].y);
            }
            d += 'Z';
        }
        return d;
    };
    std::string s;
    s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(map.width) + "\" height=\"" +
         std::to_string(map.height) + "\" viewBox=\"0 0 " + std::to_string(map.width) + " " +
         std::to_string(map.height) + "\">\n";
    s += "<rect width=\"100%\" height=\"100%\" fill=\"" + hex_color(ctx.scene().background) + "\"/>\n";
    // Abutting paths antialiased one by one let the background through along their common edges
    // (conflation). Each path is also stroked with its own colour, 0.7 user units wide (0.7 px at
    // the file's own size: the viewBox is the image), so that neighbours overlap by a fraction of a
    // pixel, and everything is clipped by the covered area (the union of
    // the regions as one path, antialiased once): the outline against the background stays exact.
    s += "<clipPath id=\"covered\"><path d=\"" + path_data(covered) + "\"/></clipPath>\n";
    s += "<g clip-path=\"url(#covered)\" stroke-width=\"0.7\" stroke-linejoin=\"round\">\n";
    for (const SvgRegion& r : regions) {
        const std::string c = hex_color(r.color);
        s += "<path";
        if (r.facet >= 0) s += " data-facet-id=\"" + std::to_string(ctx.scene().facets[r.facet].id) + "\"";
        if (r.shadow) s += " data-shadow=\"" + std::to_string(r.shadow) + "\"";
        s += " fill=\"" + c + "\" stroke=\"" + c + "\" d=\"" + path_data(r.loops) + "\"/>\n";
    }
    s += "</g>\n</svg>\n";
    return s;
}

Status write_svg(const std::string& path, const VisibleMap& map, const RenderContext& ctx) {
    return write_file_atomic(path, encode_svg(map, ctx));
}

}  // namespace avis
