// `avis bench --peers`: the benchmark peers (bench/peers: Embree 3 and Mesa llvmpipe) run on the
// bench's scenes and cameras. Compiled in every build; the peers themselves only when the build has
// them (AVIS_HAVE_PEERS), else `available()` is false and `missing()` says how to enable them.
#pragma once

#include "core/camera.hpp"
#include "core/io/image.hpp"
#include "core/render.hpp"
#include "core/scene.hpp"

#include <memory>
#include <string>
#include <vector>

namespace avis::cli {

// One peer run standing beside the avis runs of one antialiasing mode: Embree with n x n coverage
// rays for ssaa:n and bartlett:n (1 for none, 4 x 4 for exact), llvmpipe at 1 spp for none and with
// MSAA for the others (n x n samples, or for exact the most it offers, when offered).
struct PeerRun {
    std::string peer;  // "embree" or "llvmpipe"
    std::string what;  // what it did: "embree 4x4", "llvmpipe 1 spp", "llvmpipe msaa 4"
    std::string aa;    // the avis mode it stands beside (AntiAlias::str())
    double build_s = 0, render_s = 0;
    Image alpha, ids;  // ids: the facet id at each pixel centre (llvmpipe: from its 1-spp frame)
};

class BenchPeers {
public:
    static bool available();
    static std::string missing();  // "the peers were not built: configure with ..."
    // The view-independent work once per scene: triangulation, Embree's BVH. threads as avis's.
    BenchPeers(const Scene& scene, int threads);
    ~BenchPeers();
    // Runs both peers at `cam` for every mode of `aas`; a peer that cannot run adds a line to notes.
    std::vector<PeerRun> run(const Camera& cam, const std::vector<AntiAlias>& aas, std::vector<std::string>& notes);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace avis::cli
