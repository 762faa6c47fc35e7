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

namespace {

// The fraction of equal entries of a and b (NaN when their sizes differ or they are empty).
template <class A, class B>
double equal_fraction(const A& a, const B& b) {
    if (a.empty() || a.size() != b.size()) return std::nan("");
    size_t same = 0;
    for (size_t k = 0; k < a.size(); ++k) same += double(a[k]) == double(b[k]);
    return double(same) / double(a.size());
}

// The mean of |a - b| (NaN when their sizes differ or they are empty).
template <class A, class B>
double mean_abs_diff(const A& a, const B& b) {
    if (a.empty() || a.size() != b.size()) return std::nan("");
    double s = 0;
    for (size_t k = 0; k < a.size(); ++k) s += std::abs(double(a[k]) - double(b[k]));
    return s / double(a.size());
}

}  // namespace

double ids_agreement(const PeerImage& peer, const Image& ids) { return equal_fraction(peer.id, ids.data); }
double alpha_mean_abs_diff(const PeerImage& peer, const Image& alpha) { return mean_abs_diff(peer.alpha, alpha.data); }
double ids_agreement(const Image& a, const Image& b) { return equal_fraction(a.data, b.data); }
double alpha_mean_abs_diff(const Image& a, const Image& b) { return mean_abs_diff(a.data, b.data); }

}  // namespace avis::peers
