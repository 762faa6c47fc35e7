#include "core/io/internal/scene_checks.hpp"

#include <algorithm>

namespace avis {
namespace {

bool less3(const Vec3& a, const Vec3& b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

}  // namespace

void finish_report(Scene& scene) {
    SceneReport& rep = scene.report;
    // Vertex set of every face id (the pieces of a face are consecutive in the facet list), then
    // sort the faces by vertex set: equal neighbours are duplicates.
    std::vector<std::vector<Vec3>> keys;
    for (size_t i = 0; i < scene.facets.size();) {
        size_t j = i;
        std::vector<Vec3> k;
        for (; j < scene.facets.size() && scene.facets[j].id == scene.facets[i].id; ++j)
            for (const Ring3& r : scene.facets[j].rings) k.insert(k.end(), r.begin(), r.end());
        std::sort(k.begin(), k.end(), less3);
        k.erase(std::unique(k.begin(), k.end()), k.end());
        keys.push_back(std::move(k));
        i = j;
    }
    auto vless = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
        return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less3);
    };
    std::vector<const std::vector<Vec3>*> order;
    order.reserve(keys.size());
    for (const auto& k : keys) order.push_back(&k);
    std::sort(order.begin(), order.end(), [&](const auto* a, const auto* b) { return vless(*a, *b); });
    rep.duplicate = 0;
    for (size_t i = 1; i < order.size(); ++i)
        if (*order[i] == *order[i - 1]) ++rep.duplicate;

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
