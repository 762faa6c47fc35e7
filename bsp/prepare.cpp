// The input list of the BSP build (course, "Arbre BSP": P = (P1, ..., Pn)): facets become convex
// planar pieces that keep their facet index. Planes are built from three input vertices of the
// facet, never from constructed points, oriented like the facet's outer ring.
#include "bsp/prepare.hpp"

#include "bsp/internal/flat_map.hpp"
#include "bsp/kernel.hpp"
#include "core/predicates.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <tbb/parallel_for.h>

#include <array>
#include <cstring>
#include <list>

namespace avis::bsp {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
    int nesting = -1;
};
struct VertexInfo {
    int32_t id = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

struct PointKey {
    uint64_t x, y, z;
    bool operator==(const PointKey&) const = default;
};
struct PointHash {
    size_t operator()(const PointKey& k) const {
        uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= (k.y + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2)) * 0xBF58476D1CE4E5B9ull;
        h ^= (k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2)) * 0x94D049BB133111EBull;
        return size_t(h ^ (h >> 31));
    }
};
uint64_t bits(double d) {
    d += 0.0;  // -0 -> +0
    uint64_t u;
    std::memcpy(&u, &d, 8);
    return u;
}

// The 2D projection dropping axis k; orientation in 2D = sign of the normal's k component.
Vec2 project(const Vec3& p, int k) { return k == 0 ? Vec2(p.y, p.z) : k == 1 ? Vec2(p.z, p.x) : Vec2(p.x, p.y); }
int orient(const Vec2& a, const Vec2& b, const Vec2& c) { return exact::orient2d(a, b, c); }
int sgn(double d) { return (d > 0) - (d < 0); }

class Preparer {
public:
    Preparer(BspTree& t, std::vector<Piece>& pieces) : t_(t), pieces_(pieces) {}

    Status facet(const Facet& f, int index) {
        // Point ids, consecutive duplicates dropped, rings with < 3 vertices dropped.
        std::vector<std::vector<int32_t>> rings;
        for (const Ring3& r : f.rings) {
            std::vector<int32_t> ids;
            for (const Vec3& p : r) {
                if (!finite(p)) return Error{"", 0, "facet " + std::to_string(f.id) + ": non-finite coordinate"};
                const int32_t id = point(p);
                if (ids.empty() || ids.back() != id) ids.push_back(id);
            }
            while (ids.size() > 1 && ids.back() == ids.front()) ids.pop_back();
            if (ids.size() >= 3) rings.push_back(std::move(ids));
        }
        if (t_.points.size() >= (size_t(1) << 31)) return Error{"", 0, "too many points for the BSP"};
        // Three non-collinear vertices, or the facet covers nothing.
        int32_t a = -1, b = -1, c = -1;
        for (const auto& r : rings)
            for (int32_t id : r) {
                if (a < 0) a = id;
                else if (b < 0) { if (id != a) b = id; }
                else if (c < 0 && !collinear_points(P(a), P(b), P(id))) c = id;
            }
        if (c < 0) {
            ++t_.stats.zero_area;
            return Ok{};
        }
        const size_t before = pieces_.size();
        if (rings.size() == 1 && rings[0].size() == 3) {  // a triangle: planar and convex
            const auto& r = rings[0];
            pieces_.push_back({index, plane(r[0], r[1], r[2]), r});
        } else if (!exact::coplanar(f.rings)) {
            ++t_.stats.non_planar;
            triangulate(rings, index, newell_normal(f.rings[0]), false);
        } else {
            const Vec3 n = glm::cross(P(b) - P(a), P(c) - P(a));
            int k = std::abs(n.x) >= std::abs(n.y) && std::abs(n.x) >= std::abs(n.z) ? 0 : std::abs(n.y) >= std::abs(n.z) ? 1 : 2;
            for (int j = 0; j < 3 && orient(project(P(a), k), project(P(b), k), project(P(c), k)) == 0; ++j) k = (k + 1) % 3;
            if (rings.size() == 1 && convex(rings[0], k)) whole(rings[0], index, k);
            else triangulate(rings, index, Vec3(k == 0, k == 1, k == 2), true);
        }
        if (pieces_.size() == before) ++t_.stats.zero_area;
        return Ok{};
    }

    void reserve(size_t points) { ids_.reserve(points); }

    // A triangle of three distinct points whose plane is certain (see prepare_pieces): one piece.
    void triangle(const std::array<int32_t, 3>& v, const PlaneFilter& f, int index) {
        t_.planes.push_back({v[0], v[1], v[2]});
        t_.filters.push_back(f);
        pieces_.push_back({index, int32_t(t_.planes.size() - 1), {v[0], v[1], v[2]}});
    }

    // The points of f in ring order (the ids facet() gives them), or its first non-finite
    // coordinate's error.
    Status points(const Facet& f, std::array<int32_t, 3>* triangle) {
        size_t k = 0;
        for (const Ring3& r : f.rings)
            for (const Vec3& p : r) {
                if (!finite(p)) return Error{"", 0, "facet " + std::to_string(f.id) + ": non-finite coordinate"};
                const int32_t id = point(p);
                if (triangle && k < 3) (*triangle)[k++] = id;
            }
        if (t_.points.size() >= (size_t(1) << 31)) return Error{"", 0, "too many points for the BSP"};
        return Ok{};
    }

private:
    const Vec3& P(int32_t id) const { return t_.points[id]; }

    int32_t point(const Vec3& p) {
        const auto [id, fresh] = ids_.try_emplace(PointKey{bits(p.x), bits(p.y), bits(p.z)}, int32_t(t_.points.size()));
        if (fresh) t_.points.push_back(p + Vec3(0.0));
        return id;
    }

    int32_t plane(int32_t a, int32_t b, int32_t c) {
        t_.planes.push_back({a, b, c});
        t_.filters.push_back(plane_filter(P(a), P(b), P(c)));
        return int32_t(t_.planes.size() - 1);
    }

    // Convex in the projection: every turn has the ring's sign (a straight vertex keeps its
    // direction) and the edge directions go round exactly once.
    bool convex(const std::vector<int32_t>& r, int k) const {
        const size_t n = r.size();
        int turn = 0, changes = 0;
        auto half = [](const Vec2& p, const Vec2& q) { return q.y > p.y || (q.y == p.y && q.x > p.x) ? 0 : 1; };
        for (size_t i = 0; i < n; ++i) {
            const Vec2 p = project(P(r[i]), k), q = project(P(r[(i + 1) % n]), k), s = project(P(r[(i + 2) % n]), k);
            const int o = orient(p, q, s);
            if (o != 0) {
                if (turn != 0 && o != turn) return false;
                turn = o;
            } else if (sgn(q.x - p.x) != sgn(s.x - q.x) || sgn(q.y - p.y) != sgn(s.y - q.y)) {
                return false;  // a spike
            }
            if (half(p, q) != half(q, s)) ++changes;
        }
        return turn != 0 && changes == 2;
    }

    void whole(const std::vector<int32_t>& r, int index, int k) {
        const size_t n = r.size();
        for (size_t i = 0; i < n; ++i) {
            const int32_t a = r[(i + n - 1) % n], b = r[i], c = r[(i + 1) % n];
            if (orient(project(P(a), k), project(P(b), k), project(P(c), k)) != 0) {
                pieces_.push_back({index, plane(a, b, c), r});
                return;
            }
        }
    }

    // The winding of ring r in the projection: the turn at its lowest-leftmost vertex.
    int winding(const std::vector<int32_t>& r, int k) const {
        const size_t n = r.size();
        size_t m = 0;
        for (size_t i = 1; i < n; ++i) {
            const Vec2 p = project(P(r[i]), k), q = project(P(r[m]), k);
            if (p.y < q.y || (p.y == q.y && p.x < q.x)) m = i;
        }
        const int o = orient(project(P(r[(m + n - 1) % n]), k), project(P(r[m]), k), project(P(r[(m + 1) % n]), k));
        if (o != 0) return o;
        Ring2 r2;
        for (int32_t id : r) r2.push_back(project(P(id), k));
        return signed_area(r2) < 0 ? -1 : 1;  // a spike at the extreme vertex: orientation label only
    }

    // Constrained Delaunay triangulation of the projection along the dominant axis of `normal`,
    // inside by nesting parity (even-odd). One plane for all triangles when `planar`.
    void triangulate(const std::vector<std::vector<int32_t>>& rings, int index, const Vec3& normal, bool planar) {
        const int k = std::abs(normal.x) >= std::abs(normal.y) && std::abs(normal.x) >= std::abs(normal.z) ? 0
                      : std::abs(normal.y) >= std::abs(normal.z)                                           ? 1
                                                                                                          : 2;
        const int w = winding(rings[0], k);
        std::vector<std::array<int32_t, 3>> tris;
        try {
            CDT cdt;
            for (const auto& r : rings) {
                std::vector<CDT::Vertex_handle> vh;
                for (int32_t id : r) {
                    const Vec2 q = project(P(id), k);
                    CDT::Vertex_handle v = cdt.insert(K::Point_2(q.x, q.y));
                    if (v->info().id < 0) v->info().id = id;
                    vh.push_back(v);
                }
                for (size_t i = 0; i < vh.size(); ++i)
                    if (vh[i] != vh[(i + 1) % vh.size()]) cdt.insert_constraint(vh[i], vh[(i + 1) % vh.size()]);
            }
            mark(cdt);
            for (auto fh : cdt.finite_face_handles())
                if (fh->info().nesting % 2 == 1) {
                    const int32_t a = fh->vertex(0)->info().id, b = fh->vertex(1)->info().id,
                                  c = fh->vertex(2)->info().id;
                    tris.push_back(w > 0 ? std::array<int32_t, 3>{a, b, c} : std::array<int32_t, 3>{a, c, b});
                }
        } catch (const std::exception&) {
            // Rings crossing each other: fan of the outer ring (counted in the stats).
            ++t_.stats.fallback;
            tris.clear();
            const auto& r = rings[0];
            for (size_t i = 1; i + 1 < r.size(); ++i)
                if (!collinear_points(P(r[0]), P(r[i]), P(r[i + 1]))) tris.push_back({r[0], r[i], r[i + 1]});
            planar = false;
        }
        int32_t pl = -1;
        for (const auto& tr : tris) {
            if (pl < 0 || !planar) pl = plane(tr[0], tr[1], tr[2]);
            pieces_.push_back({index, pl, {tr[0], tr[1], tr[2]}});
        }
    }

    static void mark(CDT& cdt) {
        for (auto fh : cdt.all_face_handles()) fh->info().nesting = -1;
        std::list<CDT::Edge> border;
        auto flood = [&](CDT::Face_handle start, int level) {
            std::list<CDT::Face_handle> queue{start};
            while (!queue.empty()) {
                CDT::Face_handle fh = queue.front();
                queue.pop_front();
                if (fh->info().nesting != -1) continue;
                fh->info().nesting = level;
                for (int i = 0; i < 3; ++i) {
                    CDT::Face_handle n = fh->neighbor(i);
                    if (n->info().nesting != -1) continue;
                    if (cdt.is_constrained(CDT::Edge(fh, i))) border.push_back(CDT::Edge(fh, i));
                    else queue.push_back(n);
                }
            }
        };
        flood(cdt.infinite_face(), 0);
        while (!border.empty()) {
            CDT::Edge e = border.front();
            border.pop_front();
            CDT::Face_handle n = e.first->neighbor(e.second);
            if (n->info().nesting == -1) flood(n, e.first->info().nesting + 1);
        }
    }

    BspTree& t_;
    std::vector<Piece>& pieces_;
    FlatMap<PointKey, int32_t, PointHash> ids_;
};

}  // namespace

Status prepare_pieces(const Scene& scene, BspTree& tree, std::vector<Piece>& pieces) {
    if (scene.facets.size() >= (size_t(1) << 31)) return Error{"", 0, "too many facets for the BSP"};
    Preparer prep(tree, pieces);
    tree.points.reserve(scene.facets.size() + 3);
    tree.planes.reserve(scene.facets.size()), tree.filters.reserve(scene.facets.size()), pieces.reserve(scene.facets.size());
    prep.reserve(scene.facets.size());
    // In three passes with the result of one facet after another: the points of every facet in
    // order (so they get the ids facet() would give them); in parallel, the plane of each
    // triangle of three distinct points when interval arithmetic shows it is not degenerate;
    // then the pieces in facet order (the other facets through facet()).
    const size_t n = scene.facets.size();
    struct Triangle {
        std::array<int32_t, 3> v{-1, -1, -1};
        bool proper = false;
        PlaneFilter f;
    };
    std::vector<Triangle> tri(n);
    for (size_t i = 0; i < n; ++i) {
        const Facet& f = scene.facets[i];
        const bool is_triangle = f.rings.size() == 1 && f.rings[0].size() == 3;
        if (Status s = prep.points(f, is_triangle ? &tri[i].v : nullptr); !s) return s;
    }
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            Triangle& t = tri[i];
            const auto& [a, b, c] = t.v;
            t.proper = a >= 0 && a != b && b != c && c != a &&
                       proper_plane_filter(tree.points[a], tree.points[b], tree.points[c], t.f);
        }
    });
    for (size_t i = 0; i < n; ++i) {
        if (tri[i].proper) {
            prep.triangle(tri[i].v, tri[i].f, int(i));
            continue;
        }
        if (Status s = prep.facet(scene.facets[i], int(i)); !s) return s;
    }
    tree.stats.input_facets = scene.facets.size();
    tree.stats.pieces = pieces.size();
    return Ok{};
}

}  // namespace avis::bsp
