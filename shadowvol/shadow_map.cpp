// The course's two-pass z-buffer shadows (OMBRES PORTEES: "Calcul d'une image de la scène vue de
// la source ... Si Zl > Z_Buffer_Ecl[xl][yl] alors le point est ombragé"), with the light's frame
// aimed at the barycentre B of the view pyramid's 8 vertices ("B : barycentre des 8 sommets de la
// pyramide de vue").
#include "shadowvol/shadow_map.hpp"
#include "shadowvol/internal/sample_rows.hpp"

#include "core/fill.hpp"
#include "core/memory.hpp"
#include "core/render.hpp"
#include "core/exact/visible_map.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <tuple>

namespace avis::shadow {
namespace {

Vec3 any_up(const Vec3& dir) {
    const Vec3 a = glm::abs(dir);
    return a.y <= a.x && a.y <= a.z ? Vec3(0, 1, 0) : (a.x <= a.z ? Vec3(1, 0, 0) : Vec3(0, 0, 1));
}

Camera light_camera(const Mat4& view, const Mat4& proj, int size, double n, double f) {
    Camera c;
    c.width = c.height = size;
    c.near = n;
    c.far = f;
    c.view = view;
    c.proj = proj;
    c.viewproj = proj * view;
    return c;
}

}  // namespace

ShadowMap::ShadowMap(const RenderContext& ctx, const ShadowOptions& opt, Stats& stats, int threads)
    : cam_(ctx.camera()), bias_(opt.bias) {
    const auto t0 = std::chrono::steady_clock::now();
    const Scene& scene = ctx.scene();
    const int size = opt.map_size;
    // The view pyramid's 8 corners and their barycentre B.
    std::array<Vec3, 8> corner;
    const Mat4 inv = glm::inverse(cam_.viewproj);
    Vec3 B(0);
    for (int i = 0; i < 8; ++i) {
        const Vec4 w = inv * Vec4((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1, 1);
        corner[i] = Vec3(w) / w.w;
        B += corner[i] / 8.0;
    }
    const Bounds sb = scene.bounds();
    normal_.reserve(scene.facets.size());
    for (const Facet& f : scene.facets) normal_.push_back(facet_normal(f));
    int cubes = 0;
    for (const Light& l : ctx.lights()) {
        std::vector<View> vs;
        if (l.kind == Light::Kind::directional) {
            const Vec3 d = glm::normalize(l.position);
            // Parallel view along -d, looking at B from beyond every facet and corner.
            double reach = 0;
            for (const Vec3& c : corner) reach = std::max(reach, glm::length(c - B));
            if (!sb.empty()) reach = std::max(reach, glm::length(sb.center() - B) + sb.diagonal());
            const Vec3 from = B + d * (2 * reach + 1e-300);
            const Mat4 view = glm::lookAt(from, B, any_up(d));
            double x = 0, y = 0, zn = INFINITY, zf = 0;
            for (const Vec3& c : corner) {
                const Vec3 v = Vec3(view * Vec4(c, 1));
                x = std::max(x, std::abs(v.x));
                y = std::max(y, std::abs(v.y));
                zn = std::min(zn, -v.z);
                zf = std::max(zf, -v.z);
            }
            for (int i = 0; i < 8 && !sb.empty(); ++i) zn = std::min(zn, -(view * Vec4(sb.corner(i), 1)).z);
            zn = std::max(0.0, zn * 0.99);
            zf *= 1.01;
            View v;
            v.cam = light_camera(view, glm::ortho(-x * 1.01, x * 1.01, -y * 1.01, y * 1.01, zn, zf), size, zn, zf);
            v.parallel = true;
            vs.push_back(std::move(v));
        } else {
            const Vec3 L = l.position;
            const Vec3 axis = B - L;
            bool single = glm::length(axis) > 0;
            double tx = 0, ty = 0, zf = 0;
            Mat4 view(1.0);
            if (single) {
                view = glm::lookAt(L, B, any_up(axis));
                for (const Vec3& c : corner) {
                    const Vec3 v = Vec3(view * Vec4(c, 1));
                    if (!(-v.z > 0)) {
                        single = false;
                        break;
                    }
                    tx = std::max(tx, std::abs(v.x) / -v.z);
                    ty = std::max(ty, std::abs(v.y) / -v.z);
                    zf = std::max(zf, -v.z);
                }
                single = single && tx < std::sqrt(3.0) && ty < std::sqrt(3.0);  // half-angles below 60 degrees
            }
            // Near: nothing of the scene is closer to the light than its distance to the bounds.
            double dist = 0;
            if (!sb.empty()) {
                const Vec3 q = glm::clamp(L, sb.lo, sb.hi);
                dist = glm::length(q - L);
            }
            if (single) {
                zf *= 1.01;
                const double zn = std::max(dist * 0.99, zf * 1e-6);
                View v;
                v.cam = light_camera(view, glm::frustum(-tx * zn * 1.01, tx * zn * 1.01, -ty * zn * 1.01, ty * zn * 1.01,
                                                        zn, zf),
                                     size, zn, zf);
                vs.push_back(std::move(v));
            } else {
                ++cubes;
                double far = 0;
                for (int i = 0; i < 8 && !sb.empty(); ++i) far = std::max(far, glm::length(sb.corner(i) - L));
                far = far > 0 ? far * 1.01 : 1;
                const double zn = std::max(dist * 0.99, far * 1e-6) / std::sqrt(3.0);
                static const Vec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
                static const Vec3 ups[6] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
                for (int f = 0; f < 6; ++f) {
                    View v;
                    v.cam = light_camera(glm::lookAt(L, L + dirs[f], ups[f]), glm::frustum(-zn, zn, -zn, zn, zn, far),
                                         size, zn, far);
                    vs.push_back(std::move(v));
                }
            }
        }
        // Pass 1: the depth image from the light, every facet, in row blocks of kRowBlock texel rows.
        // A triangle inside the light's view volume is rasterised from its three raster points
        // (project_triangle, core fill's triangle path: the depths fill would give), other facets
        // are clipped and filled whole; each block's facets are binned with their points, so that
        // a block reads them in one pass. The texel keeps the least depth: the order does not matter.
        for (View& v : vs) {
            reserve_huge(v.depth, size_t(size) * size);
            v.depth.assign(size_t(size) * size, INFINITY);
            struct Item {
                Vec3 p[3];  // p[0].x NaN: others[f] instead
                int f;
            };
            std::vector<ScreenFacet> others;
            std::vector<Item> items;
            std::vector<std::pair<int, int>> rows;
            reserve_huge(items, scene.facets.size());
            for (size_t f = 0; f < scene.facets.size(); ++f) {
                const Facet& facet = scene.facets[f];
                Item it;
                if (facet.rings.size() == 1 && facet.rings[0].size() == 3 && project_triangle(v.cam, facet.rings[0].data(), it.p)) {
                    it.f = int(f);
                    double lo = INFINITY, hi = -INFINITY;
                    for (const Vec3& q : it.p) lo = std::min(lo, q.y), hi = std::max(hi, q.y);
                    if (!(lo <= hi)) continue;
                    rows.emplace_back(std::max(0, int(std::floor(lo - 0.5))), std::min(size - 1, int(std::ceil(hi))));
                } else {
                    std::vector<ClipRing> rings;
                    for (const Ring3& r : facet.rings) {
                        ClipRing cr;
                        for (const Vec3& q : r) cr.push_back({v.cam.clip(q), Attr{}});
                        rings.push_back(std::move(cr));
                    }
                    ScreenFacet sf;
                    if (!project_facet(v.cam, rings, int(f), 0, sf)) continue;
                    rows.push_back(sample_rows(sf, size));
                    it.p[0].x = std::numeric_limits<double>::quiet_NaN();
                    it.f = int(others.size());
                    others.push_back(std::move(sf));
                }
                items.push_back(it);
            }
            const int blocks = (size + kRowBlock - 1) / kRowBlock;
            std::vector<size_t> start(size_t(blocks) + 1, 0);
            for (const auto& [lo, hi] : rows)
                for (int b = lo / kRowBlock; lo <= hi && b <= hi / kRowBlock; ++b) ++start[size_t(b) + 1];
            for (int b = 0; b < blocks; ++b) start[size_t(b) + 1] += start[size_t(b)];
            std::vector<Item> binned;
            reserve_huge(binned, start.back());
            binned.resize(start.back());
            {
                std::vector<size_t> cursor(start.begin(), start.end() - 1);
                for (size_t q = 0; q < items.size(); ++q)
                    for (int b = rows[q].first / kRowBlock; rows[q].first <= rows[q].second && b <= rows[q].second / kRowBlock; ++b)
                        binned[cursor[size_t(b)]++] = items[q];
            }
            parallel_rows(size, threads, [&](int y0, int y1) {
                const int b = y0 / kRowBlock;
                auto texel = [&](int i, int j, double z, const Attr&) {
                    double& d = v.depth[size_t(j) * size + i];
                    if (z < d) d = z;
                };
                for (size_t q = start[size_t(b)]; q < start[size_t(b) + 1]; ++q) {
                    const Item& it = binned[q];
                    if (std::isnan(it.p[0].x)) {
                        fill(others[size_t(it.f)], size, y0, y1, texel, false);
                    } else if (!detail::fill_triangle_depth(it.p, size, y0, y1, texel)) {
                        ScreenFacet three;
                        three.rings.emplace_back(3);
                        for (int k = 0; k < 3; ++k) three.rings[0][size_t(k)].p = it.p[k];
                        fill(three, size, y0, y1, texel, false);
                    }
                }
            });
        }
        views_.push_back(std::move(vs));
        light_pos_.push_back(l.position);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Stats& st = stats["shadows"];
    st["method"] = "map";
    st["lights"] = ctx.lights().size();
    st["map_size"] = size;
    st["bias"] = bias_;
    st["cube_maps"] = cubes;
    st["build_seconds"] = s;
}

double ShadowMap::linear(const View& v, double z) const {
    const double n = v.cam.near, f = v.cam.far;
    if (v.parallel) return n + (z + 1) * 0.5 * (f - n);
    return 2 * n * f / (f + n - z * (f - n));
}

bool ShadowMap::shadowed(int light, const Vec3& p, const Vec3* normal) const {
    const std::vector<View>& vs = views_[light];
    const View* v = &vs[0];
    if (vs.size() == 6) {  // cube map: the face of the dominant axis of p - L
        const Vec3 d = p - light_pos_[light];
        const Vec3 a = glm::abs(d);
        const int f = a.x >= a.y && a.x >= a.z ? (d.x >= 0 ? 0 : 1) : (a.y >= a.z ? (d.y >= 0 ? 2 : 3) : (d.z >= 0 ? 4 : 5));
        v = &vs[f];
    }
    const Vec4 c = v->cam.clip(p);
    if (!(c.w > 0)) return false;
    const Vec3 r = v->cam.raster(c);
    const int size = v->cam.width;
    const int i = int(std::floor(r.x)), j = int(std::floor(r.y));
    if (i < 0 || j < 0 || i >= size || j >= size) return false;
    const double zb = v->depth[size_t(j) * size + i];
    if (!std::isfinite(zb)) return false;
    const double dq = linear(*v, r.z);
    double tolerance = bias_ * (v->cam.far - v->cam.near);
    if (normal) {
        // Slope: the stored depth is the surface's at the texel centre; the point may be up to half a
        // texel away from it, where a plane with normal n (light view space) has moved in depth by
        // d (|n.x| du + |n.y| dv) / |n . (u, v, -1)| (perspective, u = x / -z) or
        // (|n.x| dx + |n.y| dy) / |n.z| (parallel). A whole texel is allowed, capped at kMaxSlope texels.
        const Vec3 n = glm::dmat3(v->cam.view) * *normal;
        const Vec3 q = Vec3(v->cam.view * Vec4(p, 1));
        const double du = 2 / (v->cam.proj[0][0] * size), dv = 2 / (v->cam.proj[1][1] * size);
        double slope;
        if (v->parallel) {
            slope = (std::abs(n.x) * du + std::abs(n.y) * dv) / std::max(std::abs(n.z), 1e-300);
            slope = std::min(slope, kMaxSlope * std::max(du, dv));
        } else {
            const Vec3 w(q.x / -q.z, q.y / -q.z, -1);
            slope = dq * (std::abs(n.x) * du + std::abs(n.y) * dv) / std::max(std::abs(glm::dot(n, w)), 1e-300);
            slope = std::min(slope, kMaxSlope * dq * glm::length(w) * std::max(du, dv));
        }
        tolerance += slope;
    }
    return dq > linear(*v, zb) + tolerance;
}

void ShadowMap::classify(const RenderContext&, const ProjectedScene&, const std::vector<int>& winner,
                         const std::vector<double>& depth, std::vector<uint32_t>& mask, Stats& stats, int threads) const {
    const auto t0 = std::chrono::steady_clock::now();
    const int W = cam_.width;
    mask.assign(winner.size(), 0u);
    const Mat4 inv = glm::inverse(cam_.viewproj);
    parallel_rows(cam_.height, threads, [&](int y0, int y1) {
        for (int j = y0; j < y1; ++j)
            for (int i = 0; i < W; ++i) {
                const size_t k = size_t(j) * W + i;
                if (winner[k] < 0) continue;
                // The visible point: the sample's raster point at its depth, back to world space.
                const Vec4 ndc(2.0 * (i + 0.5) / W - 1.0, 1.0 - 2.0 * (j + 0.5) / cam_.height, depth[k], 1.0);
                const Vec4 w = inv * ndc;
                const Vec3 p = Vec3(w) / w.w;
                const Vec3& n = normal_[winner[k]];
                uint32_t m = 0;
                for (size_t l = 0; l < views_.size(); ++l)
                    if (shadowed(int(l), p, &n)) m |= 1u << l;
                mask[k] = m;
            }
    });
    long long shadowed_samples = 0;
    for (uint32_t m : mask) shadowed_samples += m != 0;
    Stats& st = stats["shadows"];
    st["samples_shadowed"] = shadowed_samples;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st["classify_seconds"] = (st["classify_seconds"].is_number() ? st["classify_seconds"].get<double>() : 0.0) + s;
}

VisibleMap ShadowMap::split(const VisibleMap& map, const RenderContext& ctx, Stats& stats, int threads) const {
    const auto t0 = std::chrono::steady_clock::now();
    VisibleMap out = map;
    parallel_rows(map.height, threads, [&](int y0, int y1) {
        for (size_t p = size_t(y0) * map.width; p < size_t(y1) * map.width; ++p)
            for (uint32_t r = map.begin(p); r < map.end(p); ++r) {
                VisibleRegion& reg = out.regions[r];
                if (reg.facet < 0) continue;
                const Vec3 w = ctx.attr_at(reg.facet, map.centroid(p, reg)).world;
                uint32_t m = 0;
                for (size_t l = 0; l < views_.size(); ++l)
                    if (shadowed(int(l), w, &normal_[reg.facet])) m |= 1u << l;
                reg.shadow = m;
            }
    });
    stats["shadows"]["split"] = "region centroid";
    stats["shadows"]["split_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace avis::shadow
