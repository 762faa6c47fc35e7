#include "core/io/internal/scene_checks.hpp"

#include <algorithm>
#include <bit>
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
    // A face is a duplicate when an earlier face has the same vertex set: every face's set goes
    // through a hash table (open addressing, at most half full) of the first facet of each
    // distinct set so far, sets with equal hashes compared exactly.
    size_t faces = 0;
    for (size_t i = 0; i < scene.facets.size(); ++i) faces += i == 0 || scene.facets[i].id != scene.facets[i - 1].id;
    struct Slot {
        uint64_t hash = 0;
        size_t first = SIZE_MAX;  // first facet of the face, SIZE_MAX: empty
    };
    std::vector<Slot> table(std::bit_ceil(std::max<size_t>(16, 2 * faces)));
    const size_t mask = table.size() - 1;
    std::vector<Vec3> key, other;
    rep.duplicate = 0;
    for (size_t i = 0; i < scene.facets.size();) {
        const size_t next = face_key(scene, i, key);
        const uint64_t h = hash_key(key);
        for (size_t s = h & mask;; s = (s + 1) & mask) {
            Slot& slot = table[s];
            if (slot.first == SIZE_MAX) {
                slot = {h, i};
                break;
            }
            if (slot.hash != h) continue;
            face_key(scene, slot.first, other);
            if (other == key) {
                ++rep.duplicate;
                break;
            }
        }
        i = next;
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
