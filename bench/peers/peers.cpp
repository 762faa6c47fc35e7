// What both peers share: the triangulated scene and the agreement measures.
#include "peers.hpp"

#include "core/triangulate.hpp"

#include <cmath>
#include <ctime>

namespace avis::peers {

std::string how_to_enable() {
    return "configure with -DAVIS_BENCH_PEERS=ON after installing libembree-dev and libosmesa6-dev "
           "(scripts/benchmarks.sh does both)";
}

double cpu_now() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

TriangleSoup triangulate_scene(const Scene& scene) {
    TriangleSoup soup;
    auto put = [&](const Vec3& p) {
        soup.xyz.push_back(float(p.x));
        soup.xyz.push_back(float(p.y));
        soup.xyz.push_back(float(p.z));
    };
    for (const Facet& f : scene.facets) {
        if (f.rings.empty()) continue;
        if (f.rings.size() == 1 && f.rings[0].size() == 3) {
            for (const Vec3& p : f.rings[0]) put(p);
            soup.facet_id.push_back(f.id);
            continue;
        }
        for (const auto& t : triangulate_face(f.rings)) {
            for (const VertexRef& v : t) put(f.rings[v.ring][v.index]);
            soup.facet_id.push_back(f.id);
        }
    }
    return soup;
}

double ids_agreement(const PeerImage& peer, const Image& ids) {
    if (peer.id.empty() || peer.id.size() != ids.data.size()) return std::nan("");
    size_t same = 0;
    for (size_t k = 0; k < peer.id.size(); ++k) same += peer.id[k] == int(ids.data[k]);
    return double(same) / double(peer.id.size());
}

double alpha_mean_abs_diff(const PeerImage& peer, const Image& alpha) {
    if (peer.alpha.empty() || peer.alpha.size() != alpha.data.size()) return std::nan("");
    double s = 0;
    for (size_t k = 0; k < peer.alpha.size(); ++k) s += std::abs(double(peer.alpha[k]) - alpha.data[k]);
    return s / double(peer.alpha.size());
}

double ids_agreement(const Image& a, const Image& b) {
    if (a.data.empty() || a.data.size() != b.data.size()) return std::nan("");
    size_t same = 0;
    for (size_t k = 0; k < a.data.size(); ++k) same += a.data[k] == b.data[k];
    return double(same) / double(a.data.size());
}

double alpha_mean_abs_diff(const Image& a, const Image& b) {
    if (a.data.empty() || a.data.size() != b.data.size()) return std::nan("");
    double s = 0;
    for (size_t k = 0; k < a.data.size(); ++k) s += std::abs(double(a.data[k]) - b.data[k]);
    return s / double(a.data.size());
}

}  // namespace avis::peers
