// The Embree 3 peer: one triangle geometry, coverage by occlusion rays at avis's ssaa:n sample
// positions, the id by a closest-hit ray at each pixel centre.
#include "peers.hpp"

#include <embree3/rtcore.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace avis::peers {

namespace {
// An intersection context for the coherent rays of one block of rows.
RTCIntersectContext coherent_context() {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    return ctx;
}

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

bool embree_built() { return true; }

std::string EmbreePeer::version() { return RTC_VERSION_STRING; }

struct EmbreePeer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<int> facet_id;
    int threads = 0;
    double build_seconds = 0;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

EmbreePeer::EmbreePeer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EmbreePeer::~EmbreePeer() = default;
double EmbreePeer::build_seconds() const { return impl_->build_seconds; }

Result<std::unique_ptr<EmbreePeer>> EmbreePeer::build(const TriangleSoup& soup, int threads) {
    auto impl = std::make_unique<Impl>();
    impl->threads = threads;
    impl->facet_id = soup.facet_id;
    const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
    const auto t0 = std::chrono::steady_clock::now();
    impl->device = rtcNewDevice(config.c_str());
    if (!impl->device) return Error{"", 0, "embree: rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")"};
    impl->scene = rtcNewScene(impl->device);
    RTCGeometry geom = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    const size_t nt = soup.triangles();
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * nt));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    if (!v || !idx) {
        rtcReleaseGeometry(geom);
        return Error{"", 0, "embree: cannot allocate the geometry buffers"};
    }
    std::copy(soup.xyz.begin(), soup.xyz.end(), v);
    for (size_t k = 0; k < 3 * nt; ++k) idx[k] = unsigned(k);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl->scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(impl->scene);
    impl->build_seconds = since(t0);
    if (rtcGetDeviceError(impl->device) != RTC_ERROR_NONE) return Error{"", 0, "embree: building the scene failed"};
    return std::unique_ptr<EmbreePeer>(new EmbreePeer(std::move(impl)));
}

EmbreePeer::Trace EmbreePeer::trace(const Camera& cam, int n) const {
    const int W = cam.width, H = cam.height;
    Trace out;
    out.image.width = W;
    out.image.height = H;
    out.image.alpha.assign(size_t(W) * H, 0.f);
    out.image.id.assign(size_t(W) * H, -1);
    const Mat4 inv = glm::inverse(cam.viewproj);
    // The segment of the view volume through raster point (x, y): from the near plane to the far plane.
    auto segment = [&](double x, double y, RTCRay& r) {
        const double nx = 2 * x / W - 1, ny = 1 - 2 * y / H;
        const Vec4 a = inv * Vec4(nx, ny, -1, 1), b = inv * Vec4(nx, ny, 1, 1);
        const Vec3 p = Vec3(a) / a.w, q = Vec3(b) / b.w;
        r.org_x = float(p.x), r.org_y = float(p.y), r.org_z = float(p.z);
        r.dir_x = float(q.x - p.x), r.dir_y = float(q.y - p.y), r.dir_z = float(q.z - p.z);
        r.tnear = 0.f;
        r.tfar = 1.f;
        r.time = 0.f;
        r.mask = unsigned(-1);
        r.id = 0;
        r.flags = 0;
    };
    RTCScene scene = impl_->scene;
    const std::vector<int>& facet_id = impl_->facet_id;
    auto run = [&](auto&& rows) {
        if (impl_->threads > 0) {
            tbb::task_arena arena(impl_->threads);
            arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), rows); });
        } else {
            tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), rows);
        }
    };
    const double inv_n2 = 1.0 / (double(n) * n);
    auto t0 = std::chrono::steady_clock::now();
    run([&](const tbb::blocked_range<int>& range) {
        RTCIntersectContext ctx = coherent_context();
        for (int y = range.begin(); y < range.end(); ++y)
            for (int x = 0; x < W; ++x) {
                int hits = 0;
                for (int sy = 0; sy < n; ++sy)
                    for (int sx = 0; sx < n; ++sx) {
                        RTCRay r;
                        segment(x + (sx + 0.5) / n, y + (sy + 0.5) / n, r);
                        rtcOccluded1(scene, &ctx, &r);
                        hits += r.tfar < 0.f;  // set to -inf on a hit
                    }
                out.image.alpha[size_t(y) * W + x] = float(hits * inv_n2);
            }
    });
    out.coverage_seconds = since(t0);
    t0 = std::chrono::steady_clock::now();
    run([&](const tbb::blocked_range<int>& range) {
        RTCIntersectContext ctx = coherent_context();
        for (int y = range.begin(); y < range.end(); ++y)
            for (int x = 0; x < W; ++x) {
                RTCRayHit rh;
                segment(x + 0.5, y + 0.5, rh.ray);
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(scene, &ctx, &rh);
                if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) out.image.id[size_t(y) * W + x] = facet_id[rh.hit.primID];
            }
    });
    out.ids_seconds = since(t0);
    return out;
}

}  // namespace avis::peers
