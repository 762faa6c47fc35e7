// add_face: the one place where an input face becomes facets. Consecutive repeated vertices are
// removed; a face with fewer than 3 distinct vertices is counted and skipped; a face whose
// vertices are all collinear is kept (it covers nothing) and counted; an exactly planar face
// (exact::coplanar) stays whole with its holes; any other face is triangulated by ear clipping
// on its dominant plane (core/triangulate.hpp), every triangle keeping the face's id.
#include "core/predicates.hpp"
#include "core/io/io.hpp"
#include "core/triangulate.hpp"

namespace avis {
namespace {

// Removes consecutive repeated vertices (and the closing repeat of the first one) from a ring,
// with its attributes.
void clean_ring(Ring3& r, std::vector<Vec3>* nr, std::vector<Vec2>* uv) {
    size_t w = 0;
    for (size_t i = 0; i < r.size(); ++i) {
        if (w > 0 && r[i] == r[w - 1]) continue;
        r[w] = r[i];
        if (nr) (*nr)[w] = (*nr)[i];
        if (uv) (*uv)[w] = (*uv)[i];
        ++w;
    }
    while (w > 1 && r[w - 1] == r[0]) --w;
    r.resize(w);
    if (nr) nr->resize(w);
    if (uv) uv->resize(w);
}

size_t distinct_count(const Ring3& r) {
    if (r.size() == 3) return 1 + (r[1] != r[0]) + (r[2] != r[0] && r[2] != r[1]);
    std::vector<Vec3> v = r;
    auto less = [](const Vec3& a, const Vec3& b) {
        return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
    };
    std::sort(v.begin(), v.end(), less);
    return size_t(std::unique(v.begin(), v.end()) - v.begin());
}

}  // namespace

void add_face(Scene& scene, int id, std::vector<Ring3> rings, int material, int object,
              std::vector<std::vector<Vec3>> normals, std::vector<std::vector<Vec2>> uvs) {
    SceneReport& rep = scene.report;
    ++rep.input_faces;
    rep.rings += rings.size();
    bool has_n = normals.size() == rings.size() && !rings.empty();
    bool has_t = uvs.size() == rings.size() && !rings.empty();
    for (size_t i = 0; i < rings.size(); ++i) {
        has_n = has_n && normals[i].size() == rings[i].size();
        has_t = has_t && uvs[i].size() == rings[i].size();
    }
    if (!has_n) normals.clear();
    if (!has_t) uvs.clear();
    bool bad = false;
    for (const Ring3& r : rings)
        for (const Vec3& p : r) bad = bad || !finite(p);
    // Clean every ring; holes left with fewer than 3 vertices cover nothing and are dropped.
    for (size_t i = 0; i < rings.size(); ++i)
        clean_ring(rings[i], has_n ? &normals[i] : nullptr, has_t ? &uvs[i] : nullptr);
    if (bad || rings.empty() || distinct_count(rings[0]) < 3) {
        ++rep.degenerate_dropped;
        return;
    }
    for (size_t i = rings.size(); i-- > 1;)
        if (distinct_count(rings[i]) < 3) {
            rings.erase(rings.begin() + long(i));
            if (has_n) normals.erase(normals.begin() + long(i));
            if (has_t) uvs.erase(uvs.begin() + long(i));
        }

    if (exact::collinear(rings)) ++rep.zero_area;
    // Three points always lie on one plane.
    if ((rings.size() == 1 && rings[0].size() == 3) || exact::coplanar(rings)) {
        scene.facets.push_back(Facet{id, material, object, std::move(rings), std::move(normals), std::move(uvs)});
        return;
    }
    ++rep.non_planar;
    size_t pieces = 0;
    for (const auto& t : triangulate_face(rings)) {
        const Vec3& a = rings[size_t(t[0].ring)][size_t(t[0].index)];
        const Vec3& b = rings[size_t(t[1].ring)][size_t(t[1].index)];
        const Vec3& c = rings[size_t(t[2].ring)][size_t(t[2].index)];
        if (exact::collinear(a, b, c)) continue;  // flat in 3D too: covers nothing
        ++pieces;
        Facet f{id, material, object, {{}}, {}, {}};
        if (has_n) f.normals.emplace_back();
        if (has_t) f.uvs.emplace_back();
        for (const VertexRef& v : t) {
            f.rings[0].push_back(rings[size_t(v.ring)][size_t(v.index)]);
            if (has_n) f.normals[0].push_back(normals[size_t(v.ring)][size_t(v.index)]);
            if (has_t) f.uvs[0].push_back(uvs[size_t(v.ring)][size_t(v.index)]);
        }
        scene.facets.push_back(std::move(f));
    }
    rep.triangulated_pieces += pieces;
}

}  // namespace avis
