#include "core/raycast.hpp"

#include "core/samples.hpp"

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <atomic>
#include <limits>
#include <numeric>

namespace avis {

namespace {

struct Node {
    Bounds box;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int first = 0, count = 0;   // leaf: facets order[first, first + count)
};

struct Bvh {
    std::vector<Node> nodes;
    std::vector<int> order;
};

Bvh build_bvh(const std::vector<Bounds>& boxes) {
    Bvh b;
    b.order.resize(boxes.size());
    std::iota(b.order.begin(), b.order.end(), 0);
    if (boxes.empty()) return b;
    struct Task { int node, first, count; };
    std::vector<Task> stack{{0, 0, int(boxes.size())}};
    b.nodes.emplace_back();
    while (!stack.empty()) {
        const Task t = stack.back();
        stack.pop_back();
        Node& n = b.nodes[t.node];
        Bounds centres;
        for (int i = t.first; i < t.first + t.count; ++i) {
            n.box.add(boxes[b.order[i]]);
            centres.add(boxes[b.order[i]].center());
        }
        n.first = t.first;
        n.count = t.count;
        if (t.count <= 4) continue;
        const Vec3 ext = centres.size();
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
        const int mid = t.first + t.count / 2;
        std::nth_element(b.order.begin() + t.first, b.order.begin() + mid, b.order.begin() + t.first + t.count,
                         [&](int x, int y) { return boxes[x].center()[axis] < boxes[y].center()[axis]; });
        const int l = int(b.nodes.size()), r = l + 1;
        b.nodes[t.node].left = l;
        b.nodes[t.node].right = r;
        b.nodes[t.node].count = 0;
        b.nodes.emplace_back();
        b.nodes.emplace_back();
        stack.push_back({l, t.first, mid - t.first});
        stack.push_back({r, mid, t.first + t.count - mid});
    }
    return b;
}

bool hits_box(const Bounds& b, const Vec3& o, const Vec3& inv, double tmax) {
    double t0 = 0, t1 = tmax;
    for (int k = 0; k < 3; ++k) {
        double a = (b.lo[k] - o[k]) * inv[k], c = (b.hi[k] - o[k]) * inv[k];
        if (a > c) std::swap(a, c);
        if (std::isnan(a) || std::isnan(c)) continue;  // ray parallel to and inside the slab
        t0 = std::max(t0, a);
        t1 = std::min(t1, c);
        if (t0 > t1) return false;
    }
    return true;
}

// Even-odd test of the 2D point p against the facet's rings projected by dropping `axis`.
bool inside(const Facet& f, int axis, const Vec3& x) {
    auto drop = [axis](const Vec3& v) {
        return axis == 0 ? Vec2(v.y, v.z) : axis == 1 ? Vec2(v.z, v.x) : Vec2(v.x, v.y);
    };
    const Vec2 p = drop(x);
    bool in = false;
    for (const Ring3& r : f.rings)
        for (size_t i = 0, n = r.size(); i < n; ++i) {
            const Vec2 a = drop(r[i]), b = drop(r[(i + 1) % n]);
            if ((a.y > p.y) != (b.y > p.y)) {
                const double xc = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if (p.x < xc) in = !in;
            }
        }
    return in;
}

}  // namespace

SampleImage render_raycast(const RenderContext& ctx, Stats& stats, int threads) {
    const Scene& scene = ctx.scene();
    const Camera& cam = ctx.camera();
    const int W = cam.width, H = cam.height, F = int(scene.facets.size());
    SampleImage img(W, H, scene.background);

    std::vector<Bounds> boxes(F);
    std::vector<Vec3> normal(F);
    std::vector<int> axis(F);
    Bvh bvh;
    {
        PhaseTimer t(stats, "build");
        for (int f = 0; f < F; ++f) {
            for (const Ring3& r : scene.facets[f].rings)
                for (const Vec3& p : r) boxes[f].add(p);
            normal[f] = facet_normal(scene.facets[f]);
            const Vec3 a = glm::abs(normal[f]);
            axis[f] = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
        }
        bvh = build_bvh(boxes);
    }
    const Mat4 inv = glm::inverse(cam.viewproj);
    std::vector<int> winner(size_t(W) * H, -1), nearest(size_t(W) * H, -1);
    std::vector<double> depth(size_t(W) * H, std::numeric_limits<double>::infinity());
    std::atomic<long long> tests{0};
    {
        PhaseTimer t(stats, "visibility");
        parallel_rows(H, threads, [&](int y0, int y1) {
            std::vector<int> stack;
            long long n = 0;
            for (int j = y0; j < y1; ++j)
                for (int i = 0; i < W; ++i) {
                    // The ray through the sample, from the near plane (t = 0) to the far plane (t = 1).
                    const double nx = 2.0 * (i + 0.5) / W - 1.0, ny = 1.0 - 2.0 * (j + 0.5) / H;
                    const Vec4 a = inv * Vec4(nx, ny, -1.0, 1.0), b = inv * Vec4(nx, ny, 1.0, 1.0);
                    const Vec3 o = Vec3(a) / a.w, d = Vec3(b) / b.w - o;
                    const Vec3 invd = 1.0 / d;
                    double best = std::numeric_limits<double>::infinity(), bestt = best;
                    int bestf = -1, besttf = -1;  // nearest opaque, nearest transparent
                    if (bvh.nodes.empty()) continue;
                    stack.assign(1, 0);
                    while (!stack.empty()) {
                        const Node& nd = bvh.nodes[stack.back()];
                        stack.pop_back();
                        if (!hits_box(nd.box, o, invd, 1.0)) continue;
                        if (nd.left >= 0) {
                            stack.push_back(nd.left);
                            stack.push_back(nd.right);
                            continue;
                        }
                        for (int k = nd.first; k < nd.first + nd.count; ++k) {
                            const int f = bvh.order[k];
                            if (normal[f] == Vec3(0)) continue;
                            ++n;
                            const double den = glm::dot(normal[f], d);
                            if (den == 0) continue;
                            const double tt = glm::dot(normal[f], scene.facets[f].rings[0][0] - o) / den;
                            const bool transparent = ctx.material(f).transparent();
                            // Equal depths keep the facet first in the scene, as the z-buffer does.
                            const double cur = transparent ? bestt : best;
                            const int curf = transparent ? besttf : bestf;
                            if (!(tt >= 0 && tt <= 1 && (tt < cur || (tt == cur && f < curf)))) continue;
                            if (!inside(scene.facets[f], axis[f], o + d * tt)) continue;
                            (transparent ? bestt : best) = tt;
                            (transparent ? besttf : bestf) = f;
                        }
                    }
                    const size_t k = size_t(j) * W + i;
                    if (besttf >= 0 && (bestf < 0 || bestt < best || (bestt == best && besttf < bestf))) nearest[k] = besttf;
                    else nearest[k] = bestf;
                    if (bestf < 0) continue;
                    winner[k] = bestf;
                    depth[k] = cam.raster(cam.clip(o + d * best)).z;
                }
            tests += n;
        });
    }
    // Deferred shading needs the projected facets; shading is not what this reference checks.
    ProjectedScene proj;
    {
        PhaseTimer t(stats, "shading");
        proj = project_scene(ctx);
        shade_visible(ctx, proj, winner, depth, img, threads, &stats);
    }
    // Ids and coverage are the ray caster's own decisions.
    for (size_t k = 0; k < nearest.size(); ++k) {
        img.id[k] = nearest[k] >= 0 ? scene.facets[nearest[k]].id : -1;
        img.cover[k] = nearest[k] >= 0 ? 1.f : 0.f;
    }
    stats["algorithm"] = "raycast";
    stats["bvh_nodes"] = bvh.nodes.size();
    stats["ray_facet_tests"] = tests.load();
    return img;
}

}  // namespace avis
