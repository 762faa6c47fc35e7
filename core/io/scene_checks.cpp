#include "core/io/internal/scene_checks.hpp"
#include "core/memory.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace avis {
namespace {

bool less3(const Vec3& a, const Vec3& b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

// The vertex set of the face whose pieces start at facet `first` (the pieces of a face are
// consecutive in the facet list), sorted and without repeats, into `key`; returns the facet
// after the face's last piece.
size_t face_key(const Scene& scene, size_t first, std::vector<Vec3>& key) {
    key.clear();
    size_t j = first;
    for (; j < scene.facets.size() && scene.facets[j].id == scene.facets[first].id; ++j)
        for (const Ring3& r : scene.facets[j].rings) key.insert(key.end(), r.begin(), r.end());
    std::sort(key.begin(), key.end(), less3);
    key.erase(std::unique(key.begin(), key.end()), key.end());
    return j;
}

uint64_t hash_key(const std::vector<Vec3>& key) {
    uint64_t h = 0x9E3779B97F4A7C15ull ^ key.size();
    auto mix = [&](double d) {
        d = d == 0 ? 0.0 : d;  // -0 == 0
        uint64_t u;
        std::memcpy(&u, &d, 8);
        h = (h ^ u) * 0xBF58476D1CE4E5B9ull;
        h ^= h >> 31;
    };
    for (const Vec3& p : key) mix(p.x), mix(p.y), mix(p.z);
    return h;
}

}  // namespace

void finish_report(Scene& scene) {
    SceneReport& rep = scene.report;
    // A face is a duplicate when an earlier face has the same vertex set. Every face's set is
    // hashed, the (hash, first facet) pairs sorted (sequential memory traffic, unlike a hash
    // table), and the sets of each run of equal hashes compared exactly: a run of k faces holding
    // d distinct sets has k - d duplicates.
    std::vector<std::pair<uint64_t, size_t>> hashes;
    reserve_huge(hashes, scene.facets.size());
    std::vector<Vec3> key;
    for (size_t i = 0; i < scene.facets.size();) {
        const size_t next = face_key(scene, i, key);
        hashes.emplace_back(hash_key(key), i);
        i = next;
    }
    std::sort(hashes.begin(), hashes.end());
    rep.duplicate = 0;
    std::vector<std::vector<Vec3>> distinct;
    for (size_t a = 0; a < hashes.size();) {
        size_t b = a + 1;
        while (b < hashes.size() && hashes[b].first == hashes[a].first) ++b;
        if (b - a > 1) {
            distinct.clear();
            for (size_t k = a; k < b; ++k) {
                face_key(scene, hashes[k].second, key);
                if (std::find(distinct.begin(), distinct.end(), key) == distinct.end()) distinct.push_back(key);
            }
            rep.duplicate += (b - a) - distinct.size();
        }
        a = b;
    }

    auto warn = [&](size_t n, const std::string& what) {
        if (n) rep.warnings.push_back(std::to_string(n) + " " + what);
    };
    warn(rep.non_planar, "non-planar faces triangulated into " + std::to_string(rep.triangulated_pieces) +
                             " triangles (each keeps its face id)");
    warn(rep.zero_area, "zero-area faces (all vertices collinear): kept, they cover nothing");
    warn(rep.duplicate, "duplicate faces (same vertex set as an earlier face): kept");
    warn(rep.degenerate_dropped, "faces with fewer than 3 distinct vertices: skipped (their ids stay unused)");
    if (scene.facets.empty()) rep.warnings.push_back("the input has no facets");
}

}  // namespace avis
