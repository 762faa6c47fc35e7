// The frame: what every visibility algorithm produces per sample, and how samples become
// pixels (box or Bartlett filter over n x n samples per pixel), with the pinned --alpha and
// --ids layers.
#pragma once

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/io/image.hpp"
#include "core/memory.hpp"
#include "core/scene.hpp"
#include "core/shading.hpp"
#include "core/stats.hpp"

#include <functional>
#include <string>
#include <vector>

namespace avis {

enum class AAMode { none, ssaa, bartlett, exact };
struct AntiAlias {
    AAMode mode = AAMode::none;
    int n = 1;  // samples per pixel side
    static Result<AntiAlias> parse(const std::string& s);  // none | ssaa:N | bartlett:N | exact
    std::string str() const;
};

// Builds the shadows of the scene for a render context's camera (shadowvol's make_shadows, bound to its
// options by the caller, who also keeps any error it meets); empty, or returning null: no shadows.
using ShadowFactory = std::function<ShadowsPtr(const RenderContext& ctx, Stats& stats)>;

struct RenderOptions {
    ShadingMode shading = ShadingMode::phong;
    TextureFilter texture_filter = TextureFilter::mipmap;  // for textured facets (core/texture.hpp)
    AntiAlias aa;
    int threads = 0;  // 0: all cores; the output is the same for any value
    ShadowFactory shadows;
};

// One value per sample of the sample grid (the camera's raster).
struct SampleImage {
    int width = 0, height = 0;
    std::vector<Vec3> color;   // shaded, transparency composited, background where uncovered
    std::vector<float> cover;  // 1 where a facet covers the sample, else 0
    std::vector<int> id;       // facet id of the nearest facet (transparent or not), or -1
    std::vector<float> shadow; // 1 where the opaque visible point is in the shadow of light 0
                               // (empty when the renderer had no shadows)
    int row0 = 0;              // the first row of the sample grid held (a band: RenderContext::set_rows)

    SampleImage() = default;
    SampleImage(int w, int h, const Vec3& background) : width(w), height(h) {
        const size_t n = size_t(w) * h;
        reserve_huge(color, n);
        reserve_huge(cover, n);
        reserve_huge(id, n);
        color.assign(n, background);
        cover.assign(n, 0.f);
        id.assign(n, -1);
    }
};

// The final pixels.
struct Frame {
    Image color;  // linear RGB
    Image alpha;  // covered fraction
    Image ids;    // facet id at the pixel centre, or -1
    Image shadow; // --shadow-mask: fraction of the pixel covered by a facet in the shadow of light 0
                  // (empty without shadows)
    Stats stats;
};

// A visibility algorithm: renders the scene at the camera's raster resolution.
using SampleRenderer = std::function<SampleImage(const RenderContext& ctx, Stats& stats)>;

// Renders through `algo` at n x n samples per pixel and filters: box for ssaa, tent weights
// w(i) = min(i + 1, n - i) per axis for bartlett (the course's filter: the largest weight at
// the centre). The ids are those of the sample at the pixel centre (an extra 1-spp pass when n
// is even). With opt.shadows, the shadows are built for the sample grid's camera and handed to
// the algorithm through its RenderContext; the shadow mask is filtered like the alpha.
// Supersampling without shadows renders and filters bands of rows in turn (RenderContext::set_rows)
// when the algorithm renders bands, so that the n^2-times sample grid is never held whole: the
// same pixels, in memory bounded by about half the 1-spp grid per band.
Frame render_samples(const Scene& scene, const Camera& cam, const RenderOptions& opt, const SampleRenderer& algo);

// Runs `body(row_begin, row_end)` over [0, height) in fixed blocks of rows, in parallel. Blocks
// do not depend on the thread count, so neither does the output.
void parallel_rows(int height, int threads, const std::function<void(int, int)>& body);
constexpr int kRowBlock = 16;
// Runs `body(k)` for every k in [0, count), in parallel on `threads` threads (0: every core, 1:
// in order on the caller's thread). The caller makes each body's output independent of the others.
void parallel_for_each(size_t count, int threads, const std::function<void(size_t)>& body);

}  // namespace avis
