// Peers of the benchmarks: the same scene and camera through Embree 3 (ray tracing) and Mesa's
// llvmpipe through OSMesa (OpenGL 3.3 core), so that avis's times and images can be compared with
// renderers as they are used. Built only when configured with -DAVIS_BENCH_PEERS=ON and the Debian
// packages libembree-dev / libosmesa6-dev are found (each peer on its own); a peer that was not
// built reports so through Result.
//
// Both peers see avis's pinned view: the camera's viewproj matrix (core/camera.hpp), raster space
// x = (ndc.x + 1) / 2 * W, y = (1 - ndc.y) / 2 * H, pixel centres at i + 0.5. Facets are triangulated
// (core/triangulate.hpp) and every triangle keeps its facet's id.
#pragma once

#include "core/camera.hpp"
#include "core/error.hpp"
#include "core/io/image.hpp"
#include "core/scene.hpp"

#include <memory>
#include <string>
#include <vector>

namespace avis::peers {

// Which peers this build has.
bool embree_built();
bool gl_built();
// What to tell a user of a build without peers: one sentence saying how to enable them.
std::string how_to_enable();

// Every facet as triangles in world space (float, as both peers store them), three vertices per
// triangle, with the facet id of each triangle.
struct TriangleSoup {
    std::vector<float> xyz;     // 9 floats per triangle
    std::vector<int> facet_id;  // one per triangle
    size_t triangles() const { return facet_id.size(); }
};
TriangleSoup triangulate_scene(const Scene& scene);

// A peer's picture: covered fraction and the facet id at each pixel centre (-1: background), rows
// top to bottom as avis's images.
struct PeerImage {
    int width = 0, height = 0;
    std::vector<float> alpha;
    std::vector<int> id;
};

// CPU seconds of the whole process (every thread).
double cpu_now();

// Fraction of the pixels whose facet id at the centre equals `ids` (an avis Frame's ids layer),
// background included; and the mean |alpha difference| against an avis alpha layer.
double ids_agreement(const PeerImage& peer, const Image& ids);
double alpha_mean_abs_diff(const PeerImage& peer, const Image& alpha);
// The same between two avis layers (for the avis rows of the same comparisons).
double ids_agreement(const Image& a, const Image& b);
double alpha_mean_abs_diff(const Image& a, const Image& b);

// Embree 3: one triangle geometry, built once (rtcCommitScene), traced per view. Coverage: n x n
// occlusion rays per pixel (rtcOccluded1) at the sample positions of avis's ssaa:n, (i + (s + 0.5) / n)
// per axis, from the near plane to the far plane of the camera; the id: one closest-hit ray
// (rtcIntersect1) at the pixel centre, its primID mapped to the facet id.
class EmbreePeer {
public:
    // threads: 0 = all cores (Embree's default), else the build and the traces use that many.
    static Result<std::unique_ptr<EmbreePeer>> build(const TriangleSoup& soup, int threads);
    ~EmbreePeer();
    double build_seconds() const;
    struct Trace {
        PeerImage image;
        double coverage_seconds = 0, ids_seconds = 0;  // the n x n coverage rays, the centre rays
        double seconds() const { return coverage_seconds + ids_seconds; }
    };
    Trace trace(const Camera& cam, int n) const;
    static std::string version();

private:
    struct Impl;
    explicit EmbreePeer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// Mesa llvmpipe through OSMesa: an OpenGL 3.3 core context, the triangles in one VBO (world space,
// projected by the vertex shader with the camera's viewproj), a flat-shaded colour and the facet id
// (an R32I colour attachment) at one sample per pixel, and the coverage with MSAA into a
// multisampled renderbuffer resolved by glBlitFramebuffer. A frame is clear + draw (+ resolve)
// + glFinish, timed over warm frames after one untimed frame; the read-back is timed apart.
class GlPeer {
public:
    // threads > 0 sets LP_NUM_THREADS (llvmpipe's rasterizer threads) when it is not set already;
    // it must be called before the first context of the process.
    static Result<std::unique_ptr<GlPeer>> create(int width, int height, int threads);
    ~GlPeer();
    void upload(const TriangleSoup& soup);  // the VBO; its time in upload_seconds()
    double upload_seconds() const;
    int max_samples() const;  // GL_MAX_SAMPLES
    std::string renderer() const;  // GL_RENDERER, GL_VERSION
    struct Frames {
        PeerImage image;  // 1 spp: ids and alpha (id >= 0); MSAA: alpha (the resolved coverage), no ids
        int samples = 1;
        double best_seconds = 0, median_seconds = 0;  // per frame, over the warm frames
        double cpu_seconds = 0;  // process CPU time per warm frame (every thread: llvmpipe's rasterizer threads too)
        double readback_seconds = 0;
    };
    // samples <= 1: the 1-spp colour + id frame; else the MSAA coverage frame at `samples`.
    Frames render(const Camera& cam, int samples, int frames);

private:
    struct Impl;
    explicit GlPeer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace avis::peers
