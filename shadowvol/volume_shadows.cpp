// The course's shadow counter (OMBRES PORTEES, "volumes d'ombre", C > 0 => in the shadow), per
// sample: every shadow polygon is rasterized like a facet (core's clip, project and fill rule) and
// counted where it lies strictly in front of the visible point.
#include "shadowvol/volume_shadows.hpp"

#include "core/fill.hpp"
#include "core/render.hpp"
#include "core/visible_map.hpp"
#include "shadowvol/exact_split.hpp"

#include <chrono>
#include <cmath>

namespace avis::shadow {

VolumeShadows::VolumeShadows(const Shader& shader, Stats& stats) : cam_(shader.camera()), scene_(shader.scene()) {
    const auto t0 = std::chrono::steady_clock::now();
    vol_ = build_shadow_volumes(shader.scene(), shader.lights(), cam_);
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
        double lo = INFINITY, hi = -INFINITY;
        for (const ScreenRing& r : screen_[k].rings)
            for (const ScreenVertex& v : r) {
                lo = std::min(lo, v.p.y);
                hi = std::max(hi, v.p.y);
            }
        ylo_[k] = std::max(0, int(std::floor(lo - 0.5)));
        yhi_[k] = std::min(cam_.height - 1, int(std::ceil(hi)));
        ++in_view;
    }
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
    st["closed_meshes"] = vol_.stats.closed_meshes;
    st["open_fallback"] = vol_.stats.open_fallback;
    st["light_inside_closed"] = vol_.stats.light_inside;
    st["silhouette_edges"] = vol_.stats.silhouette_edges;
    st["pieces_in_light_plane"] = vol_.stats.in_plane;
    st["lights_at_eye"] = vol_.stats.lights_at_eye;
    st["build_seconds"] = s;
}

int VolumeShadows::start_count(int light, double x, double y) const {
    if (vol_.per_pixel[light].empty()) return vol_.near_count[light];
    return vol_.start_count(light, near_point(cam_, x, y));
}

std::vector<int> VolumeShadows::counts(int light, const std::vector<int>& winner, const std::vector<double>& depth,
                                       int threads) const {
    const int W = cam_.width, H = cam_.height;
    std::vector<int> c(size_t(W) * H, 0);
    std::vector<int> mine;
    for (size_t k = 0; k < vol_.polygons.size(); ++k)
        if (vol_.polygons[k].light == light && !screen_[k].rings.empty()) mine.push_back(int(k));
    const bool per_pixel = !vol_.per_pixel[light].empty();
    parallel_rows(H, threads, [&](int y0, int y1) {
        for (int j = y0; j < y1; ++j)
            for (int i = 0; i < W; ++i) {
                const size_t k = size_t(j) * W + i;
                if (winner[k] < 0) continue;
                c[k] = per_pixel ? vol_.start_count(light, near_point(cam_, i + 0.5, j + 0.5)) : vol_.near_count[light];
            }
        for (int k : mine) {
            if (yhi_[k] < y0 || ylo_[k] >= y1) continue;
            const ShadowPolygon& poly = vol_.polygons[k];
            fill(
                screen_[k], W, y0, y1,
                [&](int i, int j, double z, const Attr&) {
                    const size_t s = size_t(j) * W + i;
                    if (shadow_counts(scene_, poly, winner[s], z, depth[s])) c[s] += poly.sign;
                },
                false);
        }
    });
    return c;
}

void VolumeShadows::classify(const Shader&, const ProjectedScene&, const std::vector<int>& winner,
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
VisibleMap VolumeShadows::split(const VisibleMap& map, const Shader& shader, Stats& stats) const {
    const auto t0 = std::chrono::steady_clock::now();
    VisibleMap out = split_by_shadow_polygons(map, shader, *this, stats);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats["shadows"]["split"] = "exact";
    stats["shadows"]["split_seconds"] = s;
    return out;
}

}  // namespace avis::shadow
