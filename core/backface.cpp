// Exact back-face culling of closed objects seen from outside (see backface.hpp).
#include "core/backface.hpp"

#include "core/predicates.hpp"
#include "core/signed_volume.hpp"

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace avis {

namespace {

// Bit-exact vertex numbering by open addressing (the same double triple -> the same number).
class VertexIndex {
public:
    explicit VertexIndex(size_t expected) {
        size_t cap = 16;
        while (cap < 2 * expected) cap <<= 1;
        slot_.assign(cap, UINT32_MAX);
        pts_.reserve(expected);
    }
    uint32_t operator()(const Vec3& p) {
        uint64_t b[3];
        std::memcpy(b, &p, sizeof b);
        uint64_t h = b[0] * 0x9E3779B97F4A7C15ull ^ std::rotl(b[1] * 0xC2B2AE3D27D4EB4Full, 21) ^
                     std::rotl(b[2] * 0x165667B19E3779F9ull, 42);
        h ^= h >> 29;
        const size_t mask = slot_.size() - 1;
        for (size_t k = size_t(h) & mask;; k = (k + 1) & mask) {
            const uint32_t s = slot_[k];
            if (s == UINT32_MAX) {
                if (2 * (pts_.size() + 1) > slot_.size()) {
                    grow();
                    return (*this)(p);
                }
                slot_[k] = uint32_t(pts_.size());
                pts_.push_back(p);
                return slot_[k];
            }
            if (std::memcmp(&pts_[s], &p, sizeof p) == 0) return s;
        }
    }

private:
    void grow() {
        std::vector<Vec3> pts = std::move(pts_);
        slot_.assign(slot_.size() * 2, UINT32_MAX);
        pts_.clear();
        pts_.reserve(pts.size() * 2);
        for (const Vec3& q : pts) (*this)(q);
    }
    std::vector<uint32_t> slot_;
    std::vector<Vec3> pts_;
};

// True when every directed edge of the facets' rings appears once and its reverse once.
bool closed_and_consistent(const Scene& scene, size_t first, size_t count) {
    size_t nv = 0;
    for (size_t f = first; f < first + count; ++f)
        for (const Ring3& r : scene.facets[f].rings) nv += r.size();
    VertexIndex index(nv / 2 + 16);
    std::vector<uint64_t> edges;
    edges.reserve(nv);
    std::vector<uint32_t> ids;
    for (size_t f = first; f < first + count; ++f)
        for (const Ring3& r : scene.facets[f].rings) {
            if (r.size() < 3) return false;
            ids.clear();
            for (const Vec3& p : r) ids.push_back(index(p));
            for (size_t k = 0; k < ids.size(); ++k) {
                const uint32_t a = ids[k], b = ids[(k + 1) % ids.size()];
                if (a == b) return false;  // a repeated vertex: leave such rings alone
                edges.push_back(uint64_t(a) << 32 | b);
            }
        }
    std::sort(edges.begin(), edges.end());
    for (size_t k = 0; k + 1 < edges.size(); ++k)
        if (edges[k] == edges[k + 1]) return false;  // a directed edge twice
    for (uint64_t e : edges) {
        const uint64_t rev = (e << 32) | (e >> 32);
        if (!std::binary_search(edges.begin(), edges.end(), rev)) return false;
    }
    return true;
}

// Sign of the signed volume of the object's facets (fans of each ring from its first vertex,
// relative to `ref`), certified by interval arithmetic; 0 when undecided.
int object_volume_sign(const Scene& scene, size_t first, size_t count, const Vec3& ref) {
    std::vector<std::span<const Vec3>> polygons;
    for (size_t f = first; f < first + count; ++f)
        for (const Ring3& r : scene.facets[f].rings) polygons.emplace_back(r);
    return volume_sign(polygons, ref);
}

bool lexless(const Vec3& a, const Vec3& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

// A convex corner of a planar ring: the lexicographically smallest vertex (an extreme point) and
// its neighbours, in ring order.
void convex_corner(const Ring3& r, Vec3& a, Vec3& b, Vec3& c) {
    size_t m = 0;
    for (size_t k = 1; k < r.size(); ++k)
        if (lexless(r[k], r[m])) m = k;
    a = r[(m + r.size() - 1) % r.size()], b = r[m], c = r[(m + 1) % r.size()];
}

// Sign of det(b - a, c - a, d), certified by interval arithmetic; 0 when undecided.
int det_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    using IA = CGAL::Interval_nt<false>;
    CGAL::Protect_FPU_rounding<true> guard;
    const IA ux = IA(b.x) - a.x, uy = IA(b.y) - a.y, uz = IA(b.z) - a.z;
    const IA vx = IA(c.x) - a.x, vy = IA(c.y) - a.y, vz = IA(c.z) - a.z;
    const IA det = (uy * vz - uz * vy) * d.x + (uz * vx - ux * vz) * d.y + (ux * vy - uy * vx) * d.z;
    if (det.inf() > 0) return 1;
    if (det.sup() < 0) return -1;
    return 0;
}

}  // namespace

ClosedObjects find_closed_objects(const Scene& scene) {
    ClosedObjects out;
    std::vector<std::pair<size_t, size_t>> ranges;
    for (const Object& o : scene.objects) ranges.push_back({o.first_facet, o.facet_count});
    if (ranges.empty()) ranges.push_back({0, scene.facets.size()});
    for (auto [first, count] : ranges) {
        if (first > scene.facets.size()) continue;
        count = std::min(count, scene.facets.size() - first);
        if (count == 0) continue;
        ++out.objects;
        bool opaque = true;
        for (size_t f = first; f < first + count && opaque; ++f) {
            const int m = scene.facets[f].material;
            opaque = m >= 0 && size_t(m) < scene.materials.size() ? !scene.materials[m].transparent() : true;
        }
        if (!opaque) {
            ++out.transparent;
            continue;
        }
        if (!closed_and_consistent(scene, first, count)) {
            ++out.open;
            continue;
        }
        ClosedObjects::Item it{first, count, Vec3(INFINITY), Vec3(-INFINITY)};
        for (size_t f = first; f < first + count; ++f)
            for (const Ring3& r : scene.facets[f].rings)
                for (const Vec3& p : r) it.lo = glm::min(it.lo, p), it.hi = glm::max(it.hi, p);
        if (object_volume_sign(scene, first, count, 0.5 * (it.lo + it.hi)) <= 0) {
            ++out.inward;
            continue;
        }
        out.items.push_back(it);
    }
    return out;
}

std::vector<uint8_t> back_face_mask(const ClosedObjects& closed, const Scene& scene, const Camera& cam,
                                    size_t* culled, size_t* objects_seen_outside) {
    std::vector<uint8_t> mask(scene.facets.size(), 0);
    size_t n = 0, seen = 0;
    const bool parallel = cam.ortho();
    const Vec3 to_eye = cam.to_eye(Vec3(0));
    for (const ClosedObjects::Item& it : closed.items) {
        // The eye strictly outside the box (exact), and every corner strictly beyond the near plane.
        if (!parallel) {
            const Vec3& e = cam.eye;
            const bool inside = e.x >= it.lo.x && e.x <= it.hi.x && e.y >= it.lo.y && e.y <= it.hi.y &&
                                e.z >= it.lo.z && e.z <= it.hi.z;
            if (inside) continue;
        }
        bool clear = true;
        for (int c = 0; c < 8 && clear; ++c) {
            const Vec3 p{c & 1 ? it.hi.x : it.lo.x, c & 2 ? it.hi.y : it.lo.y, c & 4 ? it.hi.z : it.lo.z};
            const Vec4 q = cam.clip(p);
            clear = q.w > 0 && q.w + q.z > 1e-9 * (std::fabs(q.w) + std::fabs(q.z));
        }
        if (!clear) continue;
        ++seen;
        for (size_t f = it.first; f < it.first + it.count; ++f) {
            Vec3 a, b, c;
            convex_corner(scene.facets[f].rings[0], a, b, c);
            const int s = parallel ? det_sign(a, b, c, to_eye) : exact::orient3d(a, b, c, cam.eye);
            // Both signs are that of ((b - a) x (c - a)) . (eye - a): negative, the eye is behind.
            if (s < 0) mask[f] = 1, ++n;
        }
    }
    if (culled) *culled = n;
    if (objects_seen_outside) *objects_seen_outside = seen;
    return mask;
}

}  // namespace avis
