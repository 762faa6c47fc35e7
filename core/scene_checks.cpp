#include "core/scene_checks.hpp"

#include <algorithm>
#include <map>

namespace avis {
namespace {

bool less3(const Vec3& a, const Vec3& b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

}  // namespace

void finish_report(Scene& scene) {
    SceneReport& rep = scene.report;
    // Vertex set of every face id, then sort the ids by vertex set: equal neighbours are duplicates.
    std::map<int, std::vector<Vec3>> sets;
    for (const Facet& f : scene.facets) {
        auto& s = sets[f.id];
        for (const Ring3& r : f.rings) s.insert(s.end(), r.begin(), r.end());
    }
    std::vector<std::pair<std::vector<Vec3>, int>> keys;
    keys.reserve(sets.size());
    for (auto& [id, s] : sets) {
        std::sort(s.begin(), s.end(), less3);
        s.erase(std::unique(s.begin(), s.end()), s.end());
        keys.emplace_back(std::move(s), id);
    }
    auto vless = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
        return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less3);
    };
    std::sort(keys.begin(), keys.end(), [&](const auto& a, const auto& b) {
        if (vless(a.first, b.first)) return true;
        if (vless(b.first, a.first)) return false;
        return a.second < b.second;
    });
    rep.duplicate = 0;
    for (size_t i = 1; i < keys.size(); ++i)
        if (keys[i].first == keys[i - 1].first) ++rep.duplicate;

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
