#include "core/depth.hpp"

#include "core/fill.hpp"
#include "core/render.hpp"
#include "core/samples.hpp"

#include <glm/gtc/matrix_inverse.hpp>

#include <limits>
#include <vector>

namespace avis {

Image depth_image(const RenderContext& ctx, int threads) {
    const Camera& cam = ctx.camera();
    const int W = cam.width, H = cam.height;
    const ProjectedScene& proj = ctx.projected();
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<double> ndc(size_t(W) * H, inf);
    // The nearest ndc depth per pixel centre, in core fill's fixed row blocks (thread-independent).
    parallel_rows(H, threads, [&](int y0, int y1) {
        for (const std::vector<int>* list : {&proj.opaque, &proj.transparent})
            for (int f : *list) {
                if (!proj.in_rows(f, y0, y1)) continue;
                fill_depth(ctx, proj, f, &proj.tri[size_t(f) * 3], W, y0, y1, [&](int i, int j, double z, const Attr&) {
                    double& d = ndc[size_t(j) * W + i];
                    if (z < d) d = z;
                });
            }
    });
    // ndc (x, y, z) back to view space: the inverse projection (perspective, parallel or off-axis).
    const Mat4 inv = glm::inverse(cam.proj);
    Image out(W, H, 1, std::numeric_limits<float>::infinity());
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            const double z = ndc[size_t(j) * W + i];
            if (z == inf) continue;
            const Vec4 v = inv * Vec4(2.0 * (i + 0.5) / W - 1.0, 1.0 - 2.0 * (j + 0.5) / H, z, 1.0);
            out.at(i, j)[0] = float(-v.z / v.w);
        }
    return out;
}

}  // namespace avis
