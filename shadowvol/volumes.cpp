// Shadow-volume construction (course: "OMBRES PORTEES", volumes d'ombre; Crow 1977, "Shadow
// algorithms for computer graphics"; Bergeron 1986, "A general version of Crow's shadow volumes"
// for the count of a point: the number of light-facing caps between it and the light).
#include "shadowvol/volumes.hpp"

#include "core/exact/convex_pieces.hpp"
#include "core/predicates.hpp"
#include "core/signed_volume.hpp"
#include "core/triangulate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

namespace avis::shadow {
namespace {

// Removes repeated consecutive vertices and vertices collinear with their neighbours (exact).
std::vector<Vec3> clean_ring3(const Ring3& in) {
    std::vector<Vec3> r;
    for (const Vec3& p : in)
        if (r.empty() || p != r.back()) r.push_back(p);
    while (r.size() > 1 && r.front() == r.back()) r.pop_back();
    bool changed = true;
    while (changed && r.size() >= 3) {
        changed = false;
        for (size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
            const size_t n = r.size();
            const Vec3& a = r[(i + n - 1) % n];
            const Vec3& c = r[(i + 1) % n];
            if (a == c || exact::collinear(a, r[i], c)) {
                r.erase(r.begin() + long(i));
                changed = true;
                break;
            }
        }
    }
    return r;
}

bool lexless(const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }

// Sign of a piece's plane (by its winding) at x: +1 on the side its normal points to.
int plane_side(const Cap& c, const HPoint& x) {
    return orient(HPoint::finite(c.v[0]), HPoint::finite(c.v[1]), HPoint::finite(c.v[2]), x);
}

// The signed volume of a closed object's pieces, by interval arithmetic: +1 outward, -1 inward,
// 0 undecided (or zero).
int caps_volume_sign(const std::vector<Cap>& caps, const Vec3& ref) {
    std::vector<std::span<const Vec3>> polygons;
    for (const Cap& c : caps) polygons.emplace_back(c.v);
    return volume_sign(polygons, ref);
}

// Half-edges of an object's pieces, matched into edges: true when every directed edge (a, b)
// appears once and its twin (b, a) once (a closed, consistently oriented 2-manifold surface).
// twin[piece][i] = (piece', i') of the twin of edge i of piece.
bool match_edges(const std::vector<Cap>& caps, std::vector<std::vector<std::pair<int, int>>>& twin) {
    struct Half {
        Vec3 lo, hi;
        bool forward;  // a == lo
        int piece, edge;
    };
    std::vector<Half> h;
    twin.assign(caps.size(), {});
    for (size_t p = 0; p < caps.size(); ++p) {
        const auto& v = caps[p].v;
        twin[p].assign(v.size(), {-1, -1});
        for (size_t i = 0; i < v.size(); ++i) {
            const Vec3& a = v[i];
            const Vec3& b = v[(i + 1) % v.size()];
            const bool fw = lexless(a, b);
            h.push_back({fw ? a : b, fw ? b : a, fw, int(p), int(i)});
        }
    }
    std::sort(h.begin(), h.end(), [](const Half& x, const Half& y) {
        if (x.lo != y.lo) return lexless(x.lo, y.lo);
        if (x.hi != y.hi) return lexless(x.hi, y.hi);
        return x.forward > y.forward;
    });
    for (size_t i = 0; i < h.size();) {
        size_t j = i;
        while (j < h.size() && h[j].lo == h[i].lo && h[j].hi == h[i].hi) ++j;
        if (j - i != 2 || !h[i].forward || h[i + 1].forward) return false;
        twin[h[i].piece][h[i].edge] = {h[i + 1].piece, h[i + 1].edge};
        twin[h[i + 1].piece][h[i + 1].edge] = {h[i].piece, h[i].edge};
        i = j;
    }
    return true;
}

// The winding number of a closed, outward-oriented object around a finite point l: minus the signed
// crossings of a ray from l to infinity (entering +1). Tries a few fixed directions until one meets
// no edge or vertex exactly; returns false when none does.
bool winding_at(const std::vector<Cap>& caps, const HPoint& l, int& w) {
    static const std::array<Vec3, 6> dirs = {Vec3(0.5772156649, 0.3183098862, 0.7071067812),
                                             Vec3(-0.2718281828, 0.8414709848, -0.1414213562),
                                             Vec3(0.6931471806, -0.5403023059, 0.2236067977),
                                             Vec3(-0.3010299957, -0.4342944819, 0.9129452507),
                                             Vec3(0.1234567891, 0.9876543211, 0.3333333333),
                                             Vec3(-0.7777777777, 0.1111111111, -0.6180339887)};
    for (const Vec3& d : dirs) {
        const HPoint far = HPoint::at_infinity(d);
        int sum = 0;
        bool tie = false;
        for (const Cap& c : caps) {
            const Crossing x = cross_convex(l, far, c.v);
            if (x.tie) {
                tie = true;
                break;
            }
            if (x.inside) sum += plane_side(c, l) > 0 ? 1 : -1;  // from the front side: entering
        }
        if (!tie) {
            w = -sum;
            return true;
        }
    }
    return false;
}

struct Builder {
    explicit Builder(ShadowVolumes& o) : out(o) {}
    ShadowVolumes& out;
    double extrude = 1;                 // distance beyond every relevant point
    std::array<HPoint, 8> near_box;     // corners of a thin slab around the near rectangle
    std::array<Vec3, 3> axes;           // its edge directions (camera right, up, backwards)
    Bounds near_bounds;                 // its axis-aligned box
    bool perspective = true;

    Vec3 extruded(const HPoint& l, const Vec3& a) const {
        const Vec3 d = l.w ? a - l.v : -l.v;
        const double len = glm::length(d);
        return a + d * (extrude / len);
    }

    // The quad of edge (a, b) of cap c (next vertex c3), with the volume's inside on orient(L, a, b, c3)'s side.
    void add_quad(int vol, int light, const HPoint& l, const Vec3& a, const Vec3& b, const Vec3& c3, int caster) {
        const int in = orient(l, HPoint::finite(a), HPoint::finite(b), HPoint::finite(c3));
        const int se = orient(l, HPoint::finite(a), HPoint::finite(b), out.eye);
        ShadowPolygon p;
        p.ring = {a, b, extruded(l, b), extruded(l, a)};
        p.light = light;
        p.volume = vol;
        p.caster = caster;
        p.sign = se == 0 ? 0 : (se == in ? -1 : 1);
        out.polygons.push_back(std::move(p));
        out.quad.push_back(1);
    }
    void add_cap(int vol, int light, const HPoint& l, const Cap& c) {
        const int sl = plane_side(c, l);
        const int se = plane_side(c, out.eye);
        ShadowPolygon p;
        p.ring = c.v;
        p.light = light;
        p.volume = vol;
        p.caster = c.facet;
        p.cap = true;
        p.sign = se == 0 ? 0 : (se == sl ? 1 : -1);
        out.polygons.push_back(std::move(p));
        out.quad.push_back(0);
    }

    // True when a separating plane between the near box and cap c's volume (beyond the cap, up to
    // the extrusion distance) is found in double precision with a wide margin: the separating axis
    // test over the face normals and edge cross products of the two convex bodies. The volume's
    // part within reach is inside the hull of the cap and its vertices pushed away from the light
    // by a common factor (a frustum; a prism for a directional light).
    bool separated(const HPoint& l, const Cap& c) const {
        const size_t n = c.v.size();
        std::vector<Vec3> body(c.v.begin(), c.v.end());
        if (l.w) {
            double dmin = INFINITY;
            for (const Vec3& v : c.v) dmin = std::min(dmin, glm::length(v - l.v));
            const double t = 1 + 2 * extrude / dmin;
            for (const Vec3& v : c.v) body.push_back(l.v + (v - l.v) * t);
        } else {
            const Vec3 d = -l.v * (2 * extrude / glm::length(l.v));
            for (const Vec3& v : c.v) body.push_back(v + d);
        }
        std::vector<Vec3> edges;
        for (size_t i = 0; i < n; ++i) {
            edges.push_back(c.v[(i + 1) % n] - c.v[i]);
            edges.push_back(body[n + i] - c.v[i]);
        }
        std::vector<Vec3> axes = {this->axes[0], this->axes[1], this->axes[2], glm::cross(edges[0], edges[2])};
        for (size_t i = 0; i < n; ++i) axes.push_back(glm::cross(edges[2 * i], edges[2 * i + 1]));
        for (const Vec3& e : edges)
            for (int a = 0; a < 3; ++a) axes.push_back(glm::cross(e, axes[a]));
        double scale = 0;
        for (const Vec3& p : body) scale = std::max(scale, glm::length(p));
        for (const HPoint& k : near_box) scale = std::max(scale, glm::length(k.v));
        for (const Vec3& a : axes) {
            const double len = glm::length(a);
            if (!(len > 0)) continue;
            double blo = INFINITY, bhi = -INFINITY, klo = INFINITY, khi = -INFINITY;
            for (const Vec3& p : body) {
                const double d = glm::dot(p, a);
                blo = std::min(blo, d);
                bhi = std::max(bhi, d);
            }
            for (const HPoint& k : near_box) {
                const double d = glm::dot(k.v, a);
                klo = std::min(klo, d);
                khi = std::max(khi, d);
            }
            const double margin = 1e-6 * len * scale;
            if (bhi + margin < klo || khi + margin < blo) return true;
        }
        return false;
    }

    // How the near box meets a per-piece volume: 1 inside, 0 outside, -1 mixed (or undecided).
    int near_state_piece(const HPoint& l, const Cap& c) const {
        bool all_in = true;
        const int sl = plane_side(c, l);
        const auto test = [&](auto&& side_in) {  // returns false when the whole box is outside
            int in = 0;
            for (const HPoint& k : near_box) in += side_in(k) ? 1 : 0;
            if (in != 8) all_in = false;
            return in != 0;
        };
        if (!test([&](const HPoint& k) { return plane_side(c, k) == -sl; })) return 0;
        const size_t n = c.v.size();
        const int s_in = orient(l, HPoint::finite(c.v[0]), HPoint::finite(c.v[1]), HPoint::finite(c.v[2]));
        for (size_t i = 0; i < n; ++i) {
            const HPoint a = HPoint::finite(c.v[i]), b = HPoint::finite(c.v[(i + 1) % n]);
            if (!test([&](const HPoint& k) { return orient(l, a, b, k) == s_in; })) return 0;
        }
        if (all_in) return 1;
        return separated(l, c) ? 0 : -1;
    }

    // The count of a volume is a sum over its caps of per-cap convex volumes (the segment x -> L
    // crosses the cap): caps whose volume holds the whole near box add to the constant part, caps
    // whose volume may meet it are evaluated per raster point.
    void finish_volume(int vol, const HPoint& l) {
        ShadowVolume& v = out.volumes[vol];
        v.polygon_count = int(out.polygons.size()) - v.first_polygon;
        v.eye = perspective ? out.count(v, out.eye) : -1;
        v.near = 0;
        for (size_t c = 0; c < v.caps.size(); ++c) {
            const int state = near_state_piece(l, v.caps[c]);
            if (state > 0) ++v.near;
            else if (state < 0) v.near_caps.push_back(int(c));
        }
        out.near_count[v.light] += v.near;
        if (!v.near_caps.empty()) {
            v.per_pixel = true;
            out.per_pixel[v.light].push_back(vol);
            ++out.stats.per_pixel;
            out.stats.per_pixel_caps += v.near_caps.size();
        }
        if (v.eye > 0) out.eye_count[v.light] += v.eye;
    }

    void per_piece(int light, const HPoint& l, const Cap& c) {
        const int sl = plane_side(c, l);
        if (sl == 0) {
            ++out.stats.in_plane;
            return;
        }
        const int vol = int(out.volumes.size());
        ShadowVolume v;
        v.light = light;
        v.caps = {c};
        v.first_polygon = int(out.polygons.size());
        out.volumes.push_back(std::move(v));
        add_cap(vol, light, l, c);
        const size_t n = c.v.size();
        for (size_t i = 0; i < n; ++i) add_quad(vol, light, l, c.v[i], c.v[(i + 1) % n], c.v[(i + 2) % n], c.facet);
        finish_volume(vol, l);
    }

    void silhouette(int light, const HPoint& l, int object, const std::vector<Cap>& caps,
                    const std::vector<std::vector<std::pair<int, int>>>& twin) {
        std::vector<int> side(caps.size());
        for (size_t p = 0; p < caps.size(); ++p) {
            side[p] = plane_side(caps[p], l);
            if (side[p] == 0) ++out.stats.in_plane;
        }
        const int vol = int(out.volumes.size());
        ShadowVolume v;
        v.light = light;
        v.object = object;
        v.first_polygon = int(out.polygons.size());
        for (size_t p = 0; p < caps.size(); ++p)
            if (side[p] > 0) v.caps.push_back(caps[p]);
        if (v.caps.empty()) return;
        out.volumes.push_back(std::move(v));
        for (size_t p = 0; p < caps.size(); ++p) {
            if (side[p] <= 0) continue;
            add_cap(vol, light, l, caps[p]);
            const auto& cv = caps[p].v;
            const size_t n = cv.size();
            for (size_t i = 0; i < n; ++i) {
                if (side[twin[p][i].first] > 0) continue;
                add_quad(vol, light, l, cv[i], cv[(i + 1) % n], cv[(i + 2) % n], caps[p].facet);
                ++out.stats.silhouette_edges;
            }
        }
        finish_volume(vol, l);
    }
};

}  // namespace

std::vector<Cap> facet_caps(const Facet& f, int facet_index) {
    std::vector<Cap> caps;
    if (f.rings.empty()) return caps;
    if (f.rings.size() == 1) {
        std::vector<Vec3> r = clean_ring3(f.rings[0]);
        if (r.size() < 3) return caps;
        Ring3 rr(r.begin(), r.end());
        std::vector<Ring2> p2 = project_face({rr});
        if (p2.size() == 1 && is_convex(p2[0])) {
            caps.push_back({std::move(r), facet_index});
            return caps;
        }
    }
    for (const auto& t : triangulate_face(f.rings)) {
        const Vec3& a = f.rings[t[0].ring][t[0].index];
        const Vec3& b = f.rings[t[1].ring][t[1].index];
        const Vec3& c = f.rings[t[2].ring][t[2].index];
        if (a == b || b == c || a == c || exact::collinear(a, b, c)) continue;
        caps.push_back({{a, b, c}, facet_index});
    }
    return caps;
}

HPoint light_point(const Light& l) {
    return l.kind == Light::Kind::directional ? HPoint::at_infinity(l.position) : HPoint::finite(l.position);
}

HPoint eye_point(const Camera& cam) {
    return cam.ortho() ? HPoint::at_infinity(cam.to_eye(Vec3(0))) : HPoint::finite(cam.eye);
}

Vec3 near_point(const Camera& cam, double x, double y) {
    const Vec4 ndc(2.0 * x / cam.width - 1.0, 1.0 - 2.0 * y / cam.height, -1.0, 1.0);
    const Vec4 w = glm::inverse(cam.viewproj) * ndc;
    return Vec3(w) / w.w;
}

int ShadowVolumes::count(const ShadowVolume& v, const HPoint& x) const {
    const HPoint& l = lights[v.light];
    int n = 0;
    for (const Cap& c : v.caps) n += cross_convex(x, l, c.v).inside ? 1 : 0;
    return n;
}

int ShadowVolumes::start_count(int light, const Vec3& p) const {
    int n = near_count[light];
    const HPoint x = HPoint::finite(p);
    for (int vi : per_pixel[light]) {
        const ShadowVolume& v = volumes[vi];
        for (int c : v.near_caps) n += cross_convex(x, lights[light], v.caps[c].v).inside ? 1 : 0;
    }
    return n;
}

ShadowVolumes build_shadow_volumes(const Scene& scene, const std::vector<Light>& lights, const Camera& cam) {
    ShadowVolumes out;
    out.eye = eye_point(cam);
    for (const Light& l : lights) out.lights.push_back(light_point(l));
    out.near_count.assign(lights.size(), 0);
    out.eye_count.assign(lights.size(), 0);
    out.per_pixel.assign(lights.size(), {});

    Builder b(out);
    b.perspective = !cam.ortho();
    // The near rectangle, slightly enlarged, as a thin slab: its corners moved by +-margin along the
    // view axis. Every near point start_count() is asked about (a rounded point of the rectangle)
    // lies inside it.
    Bounds nb;
    const Mat4 inv = glm::inverse(cam.viewproj);
    std::array<Vec3, 4> rect;
    for (int i = 0; i < 4; ++i) {
        const double d = 1 + 1e-6;
        const Vec4 w = inv * Vec4((i & 1) ? d : -d, (i & 2) ? d : -d, -1.0, 1.0);
        rect[i] = Vec3(w) / w.w;
        nb.add(rect[i]);
    }
    const Mat4 vt = glm::transpose(cam.view);
    b.axes = {glm::normalize(Vec3(vt[0])), glm::normalize(Vec3(vt[1])), glm::normalize(Vec3(vt[2]))};
    const double margin = 1e-9 * (nb.diagonal() + glm::length(nb.hi) + glm::length(nb.lo)) + 1e-300;
    for (int i = 0; i < 8; ++i) {
        const Vec3 p = rect[i & 3] + b.axes[2] * ((i & 4) ? margin : -margin);
        b.near_box[i] = HPoint::finite(p);
        nb.add(p);
    }
    b.near_bounds = nb;
    // Extrusion: beyond the box of the scene, the eye and the near rectangle.
    Bounds all = scene.bounds();
    all.add(nb);
    if (b.perspective) all.add(cam.eye);
    b.extrude = all.diagonal() > 0 ? 2 * all.diagonal() : 1;

    // A light exactly at the eye (the headlight of a scene without lights) shadows no visible point:
    // the segment from a visible point to the eye crosses no opaque facet, by definition of visible.
    // Only transparent facets could cast such shadows (and facets between the eye and the near plane,
    // which are clipped away unseen), so the light is skipped when there are none of the former.
    bool any_transparent = false;
    for (const Facet& f : scene.facets) {
        const int m = f.material >= 0 && size_t(f.material) < scene.materials.size() ? f.material : 0;
        any_transparent = any_transparent || (!scene.materials.empty() && scene.materials[m].transparent());
    }
    std::vector<char> skip(lights.size(), 0);
    for (size_t li = 0; li < lights.size(); ++li)
        if (!any_transparent && out.lights[li].w == out.eye.w && out.lights[li].v == out.eye.v) {
            skip[li] = 1;
            ++out.stats.lights_at_eye;
        }

    // Pieces per object; objects that are closed, consistently oriented 2-manifolds get silhouettes.
    std::vector<std::pair<size_t, size_t>> objects;
    for (const Object& o : scene.objects) objects.push_back({o.first_facet, o.facet_count});
    if (objects.empty()) objects.push_back({0, scene.facets.size()});
    for (size_t oi = 0; oi < objects.size(); ++oi) {
        std::vector<Cap> caps;
        for (size_t f = objects[oi].first; f < objects[oi].first + objects[oi].second && f < scene.facets.size(); ++f)
            for (Cap& c : facet_caps(scene.facets[f], int(f))) caps.push_back(std::move(c));
        if (caps.empty()) continue;
        std::vector<std::vector<std::pair<int, int>>> twin;
        bool closed = match_edges(caps, twin);
        if (closed) {
            Bounds ob;
            for (const Cap& c : caps)
                for (const Vec3& p : c.v) ob.add(p);
            const int vs = caps_volume_sign(caps, ob.center());
            if (vs < 0) {  // inward: reverse every piece (and the twins follow)
                for (Cap& c : caps) std::reverse(c.v.begin(), c.v.end());
                closed = match_edges(caps, twin);
            }
            closed = closed && vs != 0;
        }
        for (size_t li = 0; li < lights.size(); ++li) {
            if (skip[li]) continue;
            const HPoint& l = out.lights[li];
            int w = 0;
            bool silhouette = closed;
            if (silhouette && l.w) {
                if (!winding_at(caps, l, w) || w != 0) {
                    silhouette = false;
                    ++out.stats.light_inside;
                }
            }
            if (silhouette) {
                ++out.stats.closed_meshes;
                b.silhouette(int(li), l, int(oi), caps, twin);
            } else {
                if (!closed) ++out.stats.open_fallback;
                for (const Cap& c : caps) b.per_piece(int(li), l, c);
            }
        }
    }
    return out;
}

}  // namespace avis::shadow
