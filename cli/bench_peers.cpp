// `avis bench --peers`: see bench_peers.hpp.
#include "cli/bench_peers.hpp"

#ifdef AVIS_HAVE_PEERS
#include "bench/peers/peers.hpp"
#endif

#include <algorithm>
#include <map>

namespace avis::cli {

#ifdef AVIS_HAVE_PEERS

namespace {
Image to_image(int w, int h, const std::vector<float>& v) {
    Image im(w, h, 1);
    im.data = v;
    return im;
}
Image to_image(int w, int h, const std::vector<int>& v) {
    Image im(w, h, 1);
    for (size_t k = 0; k < v.size(); ++k) im.data[k] = float(v[k]);
    return im;
}
}  // namespace

struct BenchPeers::Impl {
    peers::TriangleSoup soup;
    int threads = 0;
    Result<std::unique_ptr<peers::EmbreePeer>> embree = Error{};
};

bool BenchPeers::available() { return true; }
std::string BenchPeers::missing() { return ""; }

BenchPeers::BenchPeers(const Scene& scene, int threads) : impl_(std::make_unique<Impl>()) {
    impl_->soup = peers::triangulate_scene(scene);
    impl_->threads = threads;
    impl_->embree = peers::EmbreePeer::build(impl_->soup, threads);
}

BenchPeers::~BenchPeers() = default;

std::vector<PeerRun> BenchPeers::run(const Camera& cam, const std::vector<AntiAlias>& aas, std::vector<std::string>& notes) {
    std::vector<PeerRun> out;
    const int W = cam.width, H = cam.height;
    if (impl_->embree) {
        std::map<int, peers::EmbreePeer::Trace> traces;  // per n, traced once
        for (const AntiAlias& aa : aas) {
            const int n = aa.mode == AAMode::none ? 1 : aa.mode == AAMode::exact ? 4 : aa.n;
            if (!traces.count(n)) traces[n] = (*impl_->embree)->trace(cam, n);
            const peers::EmbreePeer::Trace& t = traces[n];
            out.push_back({"embree", "embree " + std::to_string(n) + "x" + std::to_string(n), aa.str(),
                           (*impl_->embree)->build_seconds(), t.seconds(), to_image(W, H, t.image.alpha),
                           to_image(W, H, t.image.id)});
        }
    } else {
        notes.push_back(impl_->embree.error().what());
    }
    auto gl = peers::GlPeer::create(W, H, impl_->threads);
    if (!gl) {
        notes.push_back(gl.error().what());
        return out;
    }
    peers::GlPeer& g = **gl;
    g.upload(impl_->soup);
    const int max_samples = g.max_samples();
    const peers::GlPeer::Frames one = g.render(cam, 1, 3);
    const Image ids = to_image(W, H, one.image.id);
    for (const AntiAlias& aa : aas) {
        const int s = aa.mode == AAMode::none ? 1 : aa.mode == AAMode::exact ? max_samples : aa.n * aa.n;
        if (s > max_samples) continue;  // not offered by this GL
        PeerRun r{"llvmpipe", "llvmpipe 1 spp", aa.str(), g.upload_seconds(), one.best_seconds,
                  to_image(W, H, one.image.alpha), ids};
        if (s > 1) {
            const peers::GlPeer::Frames f = g.render(cam, s, 3);
            r.what = "llvmpipe msaa " + std::to_string(f.samples);
            r.render_s = f.best_seconds;
            r.alpha = to_image(W, H, f.image.alpha);
        }
        out.push_back(std::move(r));
    }
    return out;
}

#else

struct BenchPeers::Impl {};
bool BenchPeers::available() { return false; }
std::string BenchPeers::missing() {
    return "the peers were not built: configure with -DAVIS_BENCH_PEERS=ON after installing libembree-dev and "
           "libosmesa6-dev (scripts/benchmarks.sh does both)";
}
BenchPeers::BenchPeers(const Scene&, int) {}
BenchPeers::~BenchPeers() = default;
std::vector<PeerRun> BenchPeers::run(const Camera&, const std::vector<AntiAlias>&, std::vector<std::string>&) { return {}; }

#endif

}  // namespace avis::cli
