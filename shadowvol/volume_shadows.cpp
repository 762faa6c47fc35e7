// The course's shadow counter (OMBRES PORTEES, "volumes d'ombre", C > 0 => in the shadow), per
// sample: every shadow polygon is rasterized like a facet (core's clip, project and fill rule) and
// counted where it lies strictly in front of the visible point.
#include "shadowvol/volume_shadows.hpp"
#include "shadowvol/internal/sample_rows.hpp"

#include "core/fill.hpp"
#include "core/render.hpp"
#include "core/exact/visible_map.hpp"
#include "shadowvol/exact_split.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

namespace avis::shadow {

VolumeShadows::VolumeShadows(const RenderContext& ctx, Stats& stats) : cam_(ctx.camera()), scene_(ctx.scene()) {
    const auto t0 = std::chrono::steady_clock::now();
    vol_ = build_shadow_volumes(ctx.scene(), ctx.lights(), cam_);
    screen_.resize(vol_.polygons.size());
    ylo_.assign(vol_.polygons.size(), 0);
    yhi_.assign(vol_.polygons.size(), -1);
    size_t in_view = 0;
    for (size_t k = 0; k < vol_.polygons.size(); ++k) {
        const ShadowPolygon& p = vol_.polygons[k];
        if (p.sign == 0) continue;
        std::vector<ClipRing> rings(1);
        for (const Vec3& v : p.ring) rings[0].push_back({cam_.clip(v), Attr{}});
        if (!project_facet(cam_, rings, int(k), -1, screen_[k])) continue;
        std::tie(ylo_[k], yhi_[k]) = sample_rows(screen_[k], cam_.height);
        ++in_view;
    }
    build_near_grid();
    size_t near_always = 0, near_boxed = 0;
    for (const NearGrid& g : near_) near_always += g.always.size(), near_boxed += g.caps.size() - g.always.size();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Stats& st = stats["shadows"];
    st["method"] = "volume";
    st["lights"] = vol_.lights.size();
    st["volumes"] = vol_.volumes.size();
    st["polygons"] = vol_.polygons.size();
    st["polygons_in_view"] = in_view;
    int eye = 0;
    for (int c : vol_.eye_count) eye += c;
    st["volumes_containing_eye"] = cam_.ortho() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(eye);
    st["per_pixel_volumes"] = vol_.stats.per_pixel;
    st["per_pixel_caps"] = vol_.stats.per_pixel_caps;
    st["per_pixel_caps_boxed"] = near_boxed;    // start_count tests them only inside their raster box
    st["per_pixel_caps_always"] = near_always;  // tested at every raster point
    st["closed_meshes"] = vol_.stats.closed_meshes;
    st["open_fallback"] = vol_.stats.open_fallback;
    st["light_inside_closed"] = vol_.stats.light_inside;
    st["silhouette_edges"] = vol_.stats.silhouette_edges;
    st["pieces_in_light_plane"] = vol_.stats.in_plane;
    st["lights_at_eye"] = vol_.stats.lights_at_eye;
    st["build_seconds"] = s;
}

// The cone of a cap (the points x whose segment x -> L crosses it) is convex; so is its part in a
// thin slab |d| <= M around the near plane, d(x) = z_clip + w_clip (0 on the near plane, affine in
// x). When L and every cap vertex are clearly off the slab on the same side, the vertices on
// the cap side of the light, the cone meets the slab in the convex hull of its sections at d = -M
// and d = +M (central projections of the cap from L, or parallel ones along a directional light's
// direction): the raster box of those 2n points, enlarged, holds every raster point whose near
// point is in the cone. When every vertex is clearly on the other side, the cone misses the slab.
// Anything else (a cap or light near the slab, a vertex on each side) is tested everywhere. A
// filter only: the count is still decided by ShadowVolumes' exact crossing test.
void VolumeShadows::build_near_grid() {
    const int W = cam_.width, H = cam_.height;
    near_.assign(vol_.lights.size(), {});
    const Mat4& m = cam_.viewproj;
    const Vec3 a(m[0][2] + m[0][3], m[1][2] + m[1][3], m[2][2] + m[2][3]);  // d(x) = a . x + b
    const double b = m[3][2] + m[3][3];
    const auto depth = [&](const Vec3& x) { return glm::dot(a, x) + b; };
    for (size_t j = 0; j < vol_.lights.size(); ++j) {
        NearGrid& g = near_[j];
        const HPoint& L = vol_.lights[j];
        for (int vi : vol_.per_pixel[j]) {
            const ShadowVolume& v = vol_.volumes[vi];
            for (int ci : v.near_caps) {
                const std::vector<Vec3>& cv = v.caps[ci].v;
                double scale = glm::length(a) * glm::length(L.v) + std::fabs(b);
                for (const Vec3& q : cv) scale = std::max(scale, glm::length(a) * glm::length(q) + std::fabs(b));
                const double wide = 1e-6 * scale, M = 1e-8 * scale;
                // Orientation: s = +1 when d grows from L to the cap.
                const double dl = L.w ? depth(L.v) : glm::dot(a, L.v);
                bool bounded = L.w ? std::fabs(dl) > wide : std::fabs(dl) > 1e-6 * glm::length(a) * glm::length(L.v);
                // Vertices whose cone reaches the slab; that cannot, below the slab's range of
                // depths on the cap side of L and above it (a cap with vertices both below and
                // above may still reach it between them).
                int near_side = 0, far_lo = 0, far_hi = 0;
                for (const Vec3& q : cv) {
                    const double dq = depth(q);
                    if (L.w) {
                        // Beyond q from L the depth runs from dq away from dl: it reaches 0 when dq is
                        // strictly between 0 and dl.
                        const double lo = std::min(0.0, dl), hi = std::max(0.0, dl);
                        if (dq > lo + wide && dq < hi - wide) ++near_side;
                        else if (dq < lo - wide) ++far_lo;  // beyond q the depth falls below dq
                        else if (dq > hi + wide) ++far_hi;  // beyond q the depth rises above dq
                        else bounded = false;
                    } else {
                        // x = q - s D, s > 0: depth dq - s dl reaches 0 when dq / dl > 0.
                        if (dq * (dl > 0 ? 1 : -1) > wide) ++near_side;
                        else if (dq * (dl > 0 ? 1 : -1) < -wide) ++far_lo;
                        else bounded = false;
                    }
                }
                const int nv = int(cv.size());
                if (bounded && (far_lo == nv || far_hi == nv)) continue;  // the cone misses the slab
                NearCap nc{vi, ci, INFINITY, INFINITY, -INFINITY, -INFINITY};
                if (bounded && near_side == nv) {
                    for (const Vec3& q : cv) {
                        const double dq = depth(q);
                        for (double d : {-M, M}) {
                            const Vec3 x = L.w ? L.v + (q - L.v) * ((dl - d) / (dl - dq)) : q - L.v * ((dq - d) / dl);
                            const Vec4 c = cam_.clip(x);
                            if (!(c.w > 0)) bounded = false;
                            const Vec3 r = cam_.raster(c);
                            if (!std::isfinite(r.x) || !std::isfinite(r.y)) bounded = false;
                            nc.x0 = std::min(nc.x0, r.x), nc.x1 = std::max(nc.x1, r.x);
                            nc.y0 = std::min(nc.y0, r.y), nc.y1 = std::max(nc.y1, r.y);
                        }
                    }
                } else {
                    bounded = false;
                }
                if (bounded) {
                    const double e = 1e-3 + 1e-9 * std::max({std::fabs(nc.x0), std::fabs(nc.x1), std::fabs(nc.y0),
                                                             std::fabs(nc.y1)});
                    nc.x0 -= e, nc.y0 -= e, nc.x1 += e, nc.y1 += e;
                } else {
                    nc.x0 = nc.y0 = -INFINITY;
                    nc.x1 = nc.y1 = INFINITY;
                    g.always.push_back(int(g.caps.size()));
                }
                g.caps.push_back(nc);
            }
        }
        if (g.caps.size() == g.always.size()) continue;
        g.tx = (W + kNearTile - 1) / kNearTile;
        g.ty = (H + kNearTile - 1) / kNearTile;
        g.tiles.assign(size_t(g.tx) * g.ty, {});
        for (size_t k = 0; k < g.caps.size(); ++k) {
            const NearCap& c = g.caps[k];
            if (!std::isfinite(c.x0)) continue;
            const int i0 = std::clamp(int(std::floor(c.x0 / kNearTile)), 0, g.tx - 1);
            const int i1 = std::clamp(int(std::floor(c.x1 / kNearTile)), 0, g.tx - 1);
            const int j0 = std::clamp(int(std::floor(c.y0 / kNearTile)), 0, g.ty - 1);
            const int j1 = std::clamp(int(std::floor(c.y1 / kNearTile)), 0, g.ty - 1);
            for (int tj = j0; tj <= j1; ++tj)
                for (int ti = i0; ti <= i1; ++ti) g.tiles[size_t(tj) * g.tx + ti].push_back(int(k));
        }
    }
}

// C0 at raster point (x, y): near_count plus the near caps whose cone holds the near point, tested
// exactly (ShadowVolumes::start_count's sum) but only for the caps build_near_grid could not rule
// out at (x, y); the near point is constructed only when one is left.
int VolumeShadows::start_count(int light, double x, double y) const {
    int n = vol_.near_count[light];
    if (vol_.per_pixel[light].empty()) return n;
    const NearGrid& g = near_[light];
    thread_local std::vector<int> test;
    test.assign(g.always.begin(), g.always.end());
    if (!g.tiles.empty()) {
        const int ti = std::clamp(int(std::floor(x / kNearTile)), 0, g.tx - 1);
        const int tj = std::clamp(int(std::floor(y / kNearTile)), 0, g.ty - 1);
        for (int k : g.tiles[size_t(tj) * g.tx + ti]) {
            const NearCap& c = g.caps[k];
            if (x >= c.x0 && x <= c.x1 && y >= c.y0 && y <= c.y1) test.push_back(k);
        }
    }
    if (test.empty()) return n;
    const HPoint p = HPoint::finite(near_point(cam_, x, y));
    for (int k : test) {
        const NearCap& c = g.caps[k];
        n += cross_convex(p, vol_.lights[light], vol_.volumes[c.volume].caps[c.cap].v).inside ? 1 : 0;
    }
    return n;
}

template <class Start, class Hit>
void VolumeShadows::count_rows(int light, int threads, Start&& start, Hit&& hit) const {
    const int W = cam_.width, H = cam_.height;
    std::vector<int> mine;
    for (size_t k = 0; k < vol_.polygons.size(); ++k)
        if (vol_.polygons[k].light == light && !screen_[k].rings.empty()) mine.push_back(int(k));
    const bool per_pixel = !vol_.per_pixel[light].empty();
    parallel_rows(H, threads, [&](int y0, int y1) {
        for (int j = y0; j < y1; ++j)
            for (int i = 0; i < W; ++i)
                start(size_t(j) * W + i, [&] { return per_pixel ? start_count(light, i + 0.5, j + 0.5) : vol_.near_count[light]; });
        for (int k : mine) {
            if (yhi_[k] < y0 || ylo_[k] >= y1) continue;
            const ShadowPolygon& poly = vol_.polygons[k];
            fill(
                screen_[k], W, y0, y1, [&](int i, int j, double z, const Attr&) { hit(poly, size_t(j) * W + i, z); },
                false);
        }
    });
}

std::vector<int> VolumeShadows::counts(int light, const std::vector<int>& winner, const std::vector<double>& depth,
                                       int threads) const {
    std::vector<int> c(size_t(cam_.width) * cam_.height, 0);
    count_rows(
        light, threads,
        [&](size_t s, auto c0) {
            if (winner[s] >= 0) c[s] = c0();
        },
        [&](const ShadowPolygon& poly, size_t s, double z) {
            if (shadow_counts(scene_, poly, winner[s], z, depth[s])) c[s] += poly.sign;
        });
    return c;
}

VolumeShadows::CountLayers VolumeShadows::count_layers(int light, const std::vector<int>& winner, const std::vector<double>& depth,
                                                       int threads) const {
    const size_t n = size_t(cam_.width) * cam_.height;
    CountLayers c{std::vector<int>(n, 0), std::vector<int>(n, 0), std::vector<int>(n, 0), std::vector<int>(n, 0)};
    count_rows(
        light, threads, [&](size_t s, auto c0) { c.c0[s] = c0(); },
        [&](const ShadowPolygon& poly, size_t s, double z) {
            if (shadow_counts(scene_, poly, winner[s], z, depth[s])) ++(poly.sign > 0 ? c.front : c.back)[s];
            else if (poly.caster != winner[s] && z > depth[s]) ++c.hidden[s];
        });
    return c;
}

void VolumeShadows::classify(const RenderContext&, const ProjectedScene&, const std::vector<int>& winner,
                             const std::vector<double>& depth, std::vector<uint32_t>& mask, Stats& stats,
                             int threads) const {
    const auto t0 = std::chrono::steady_clock::now();
    mask.assign(winner.size(), 0u);
    long long shadowed = 0;
    for (size_t j = 0; j < vol_.lights.size(); ++j) {
        const std::vector<int> c = counts(int(j), winner, depth, threads);
        for (size_t k = 0; k < c.size(); ++k)
            if (winner[k] >= 0 && c[k] > 0) mask[k] |= 1u << j;
    }
    for (uint32_t m : mask) shadowed += m != 0;
    Stats& st = stats["shadows"];
    st["samples_shadowed"] = shadowed;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st["classify_seconds"] = (st["classify_seconds"].is_number() ? st["classify_seconds"].get<double>() : 0.0) + s;
}

int VolumeShadows::count_at(int light, const Vec3& p) const {
    const HPoint x = HPoint::finite(p);
    int n = 0;
    for (const ShadowVolume& v : vol_.volumes)
        if (v.light == light) n += vol_.count(v, x);
    return n;
}

// The exact path: regions cut at the projected shadow polygons in front of their facet
// (exact_split.hpp), so shadow edges are antialiased exactly.
VisibleMap VolumeShadows::split(const VisibleMap& map, const RenderContext& ctx, Stats& stats, int threads) const {
    const auto t0 = std::chrono::steady_clock::now();
    VisibleMap out = split_by_shadow_polygons(map, ctx, *this, stats, threads);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats["shadows"]["split"] = "exact";
    stats["shadows"]["split_seconds"] = s;
    return out;
}

}  // namespace avis::shadow
