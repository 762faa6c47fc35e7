#include "core/exact/convex_pieces.hpp"

#include "core/predicates.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <deque>

namespace avis {

void clean_ring(Ring2& r) {
    // Repeated vertices go first, cyclically (a ring may repeat its first vertex at the end): the
    // collinearity test needs neighbours distinct from the vertex. With next == r[k] it is always
    // 0, and a closing duplicate used to remove both copies of the vertex, hence a whole
    // triangle (a BSP fragment whose split vertex rounds onto an input vertex).
    auto drop_repeats = [&r] {
        Ring2 out;
        out.reserve(r.size());
        for (const Vec2& p : r)
            if (out.empty() || out.back() != p) out.push_back(p);
        while (out.size() > 1 && out.front() == out.back()) out.pop_back();
        r.swap(out);
    };
    drop_repeats();
    bool changed = true;
    while (changed && r.size() >= 3) {
        changed = false;
        Ring2 out;
        out.reserve(r.size());
        const size_t n = r.size();
        for (size_t k = 0; k < n; ++k) {
            const Vec2& prev = out.empty() ? r[(k + n - 1) % n] : out.back();
            const Vec2& next = r[(k + 1) % n];
            if (exact::orient2d(prev, r[k], next) == 0) {
                changed = true;
                continue;
            }
            out.push_back(r[k]);
        }
        r.swap(out);
        drop_repeats();
    }
}

bool is_convex(const Ring2& r) {
    const size_t n = r.size();
    if (n < 3) return false;
    const int s0 = exact::orient2d(r[n - 1], r[0], r[1]);
    if (s0 == 0) return false;
    for (size_t k = 1; k < n; ++k)
        if (exact::orient2d(r[k - 1], r[k], r[(k + 1) % n]) != s0) return false;
    // All turns have one sign; the boundary winds once when the direction of y changes at most
    // twice around the ring (a pentagram turns one way everywhere but winds twice).
    int changes = 0, last = 0;
    for (size_t k = 0; k < 2 * n; ++k) {
        const double dy = r[(k + 1) % n].y - r[k % n].y;
        const int s = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
        if (s == 0) continue;
        if (last != 0 && s != last && k >= n) ++changes;
        last = s;
    }
    return changes <= 2;
}

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
    int nesting = -1;
};
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

void mark_domains(CDT& cdt) {
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
    // Breadth first over faces; crossing a constrained edge increments the nesting depth.
    std::deque<std::pair<CDT::Face_handle, int>> queue{{cdt.infinite_face(), 0}};
    while (!queue.empty()) {
        auto [start, level] = queue.front();
        queue.pop_front();
        if (start->info().nesting != -1) continue;
        std::deque<CDT::Face_handle> same{start};
        start->info().nesting = level;
        while (!same.empty()) {
            CDT::Face_handle f = same.front();
            same.pop_front();
            for (int i = 0; i < 3; ++i) {
                CDT::Face_handle g = f->neighbor(i);
                if (g->info().nesting != -1) continue;
                if (cdt.is_constrained(CDT::Edge(f, i))) {
                    queue.push_back({g, level + 1});
                } else {
                    g->info().nesting = level;
                    same.push_back(g);
                }
            }
        }
    }
}
}  // namespace

void convex_pieces(const std::vector<Ring2>& rings, std::vector<Ring2>& out) {
    std::vector<Ring2> clean;
    for (const Ring2& r : rings) {
        Ring2 c = r;
        clean_ring(c);
        if (c.size() >= 3) clean.push_back(std::move(c));
    }
    if (clean.empty()) return;
    if (clean.size() == 1 && is_convex(clean[0])) {
        Ring2 c = clean[0];
        if (exact::orient2d(c[0], c[1], c[2]) < 0) std::reverse(c.begin(), c.end());
        out.push_back(std::move(c));
        return;
    }
    CDT cdt;
    for (const Ring2& r : clean)
        for (size_t k = 0; k < r.size(); ++k) {
            const Vec2& a = r[k];
            const Vec2& b = r[(k + 1) % r.size()];
            cdt.insert_constraint(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y));
        }
    mark_domains(cdt);
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (f->info().nesting % 2 != 1) continue;
        Ring2 t;
        for (int i = 0; i < 3; ++i) t.push_back({f->vertex(i)->point().x(), f->vertex(i)->point().y()});
        const int s = exact::orient2d(t[0], t[1], t[2]);
        if (s == 0) continue;
        if (s < 0) std::swap(t[1], t[2]);
        out.push_back(std::move(t));
    }
}

}  // namespace avis
