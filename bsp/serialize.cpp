// The serialized BSP tree (docs/BSP_FORMAT.md): writing, reading and validating it.
#include "bsp/bsp.hpp"

#include "bsp/kernel.hpp"
#include "core/io/image.hpp"
#include "core/io/mesh_soup.hpp"

#include <tbb/parallel_for.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string_view>

namespace avis {

namespace {

static_assert(std::endian::native == std::endian::little, "the BSP file format is little-endian");

constexpr char kMagic[8] = {'A', 'V', 'I', 'S', 'B', 'S', 'P', '\n'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeader = 48;  // magic, version, reserved, scene hash, facets, payload size, checksum

// Element sizes in the file.
constexpr size_t kPoint = 24, kPlane = 12, kVertex = 16, kRounded = 24, kRing = 4, kFragment = 20, kNode = 28;

// The payload checksum: 64-bit words (the tail zero-padded) through a multiply-xorshift mix.
uint64_t checksum(std::string_view s) {
    uint64_t h = 0x6273702d66696c65ull ^ s.size();
    size_t i = 0;
    auto mix = [&](uint64_t w) {
        h ^= w + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        h *= 0xbf58476d1ce4e5b9ull;
        h ^= h >> 31;
    };
    for (; i + 8 <= s.size(); i += 8) {
        uint64_t w;
        std::memcpy(&w, s.data() + i, 8);
        mix(w);
    }
    if (i < s.size()) {
        uint64_t w = 0;
        std::memcpy(&w, s.data() + i, s.size() - i);
        mix(w);
    }
    return h;
}

struct Writer {
    std::string out;
    template <class T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    void put_vec3(const Vec3& v) { put(v.x), put(v.y), put(v.z); }
};

struct Reader {
    std::string_view in;
    size_t at = 0;
    template <class T>
    T get() {
        T v;
        std::memcpy(&v, in.data() + at, sizeof v);
        at += sizeof v;
        return v;
    }
    Vec3 get_vec3() {
        const double x = get<double>(), y = get<double>(), z = get<double>();
        return {x, y, z};
    }
};

}  // namespace

std::string serialize_bsp(const BspTree& t, const Scene& scene) {
    Writer w;
    const BspOptions& o = t.options;
    w.put(uint32_t(o.heuristic)), w.put(int32_t(o.k)), w.put(o.weight), w.put(uint64_t(o.seed)), w.put(uint64_t(o.sample));
    w.put(o.sample_fraction), w.put(uint64_t(o.axis_above));
    const BspBuildStats& s = t.stats;
    for (size_t v : {s.input_facets, s.pieces, s.zero_area, s.non_planar, s.fallback, s.splits, s.axis_planes, s.vertices,
                     s.rounded_exactly})
        w.put(uint64_t(v));
    w.put(int64_t(s.depth_max));
    for (double d : {s.depth_mean, s.time_prepare, s.time_build, s.time_round}) w.put(d);
    for (size_t n : {t.points.size(), t.planes.size(), t.vertices.size(), t.ring.size(), t.fragments.size(), t.nodes.size()})
        w.put(uint64_t(n));
    w.out.reserve(w.out.size() + t.points.size() * kPoint + t.planes.size() * kPlane + t.vertices.size() * (kVertex + kRounded) +
                  t.ring.size() * kRing + t.fragments.size() * kFragment + t.nodes.size() * kNode);
    for (const Vec3& p : t.points) w.put_vec3(p);
    for (const bsp::Plane& p : t.planes) w.put(p.a), w.put(p.b), w.put(p.c);
    for (const bsp::Vertex& v : t.vertices) w.put(int32_t(v.kind)), w.put(v.a), w.put(v.b), w.put(v.c);
    for (const Vec3& p : t.rounded) w.put_vec3(p);
    for (uint32_t r : t.ring) w.put(r);
    for (const BspFragment& f : t.fragments) w.put(int32_t(f.facet)), w.put(f.plane), w.put(f.first), w.put(f.count), w.put(int32_t(f.node));
    for (const BspNode& n : t.nodes)
        w.put(n.plane), w.put(int32_t(n.front)), w.put(int32_t(n.back)), w.put(n.first), w.put(n.same), w.put(n.opposite),
            w.put(int32_t(n.depth));

    Writer h;
    h.out.append(kMagic, 8);
    h.put(kVersion), h.put(uint32_t(0));
    h.put(geometry_hash(scene)), h.put(uint64_t(scene.facets.size()));
    h.put(uint64_t(w.out.size())), h.put(checksum(w.out));
    return h.out + w.out;
}

Result<BspTree> deserialize_bsp(const std::string& bytes, const Scene& scene, const std::string& name) {
    auto bad = [&](const std::string& what) { return Error{name, 0, what}; };
    if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, 8) != 0) return bad("not an avis BSP file (no AVISBSP header)");
    Reader h{bytes, 8};
    const uint32_t version = h.get<uint32_t>();
    (void)h.get<uint32_t>();
    if (version != kVersion)
        return bad("BSP file version " + std::to_string(version) + ", this avis reads version " + std::to_string(kVersion));
    const uint64_t hash = h.get<uint64_t>(), facets = h.get<uint64_t>(), size = h.get<uint64_t>(), sum = h.get<uint64_t>();
    if (size != bytes.size() - kHeader)
        return bad("truncated or padded: the header says " + std::to_string(size) + " bytes of tree, the file has " +
                   std::to_string(bytes.size() - kHeader));
    const std::string_view payload(bytes.data() + kHeader, size);
    if (checksum(payload) != sum) return bad("corrupt: the checksum of the tree does not match");
    if (facets != scene.facets.size() || hash != geometry_hash(scene))
        return bad("the tree was built from another scene (" + std::to_string(facets) + " facets, geometry hash " +
                   std::to_string(hash) + "; this scene: " + std::to_string(scene.facets.size()) + " facets, hash " +
                   std::to_string(geometry_hash(scene)) + ")");

    Reader r{payload, 0};
    constexpr size_t kFixed = 4 + 4 + 8 + 8 + 8 + 8 + 8 + 9 * 8 + 8 + 4 * 8 + 6 * 8;
    if (payload.size() < kFixed) return bad("truncated: no room for the tree's counts");
    BspTree t;
    BspOptions& o = t.options;
    const uint32_t heur = r.get<uint32_t>();
    if (heur > uint32_t(BspOptions::Heuristic::balanced)) return bad("unknown partition heuristic " + std::to_string(heur));
    o.heuristic = BspOptions::Heuristic(heur);
    o.k = r.get<int32_t>(), o.weight = r.get<double>(), o.seed = r.get<uint64_t>(), o.sample = r.get<uint64_t>();
    o.sample_fraction = r.get<double>(), o.axis_above = r.get<uint64_t>();
    BspBuildStats& s = t.stats;
    for (size_t* v : {&s.input_facets, &s.pieces, &s.zero_area, &s.non_planar, &s.fallback, &s.splits, &s.axis_planes,
                      &s.vertices, &s.rounded_exactly})
        *v = r.get<uint64_t>();
    s.depth_max = int(r.get<int64_t>());
    for (double* d : {&s.depth_mean, &s.time_prepare, &s.time_build, &s.time_round}) *d = r.get<double>();
    uint64_t n[6];
    for (uint64_t& c : n) c = r.get<uint64_t>();
    const uint64_t np = n[0], npl = n[1], nv = n[2], nr = n[3], nf = n[4], nn = n[5];
    // The counts must fit the payload exactly (no absurd allocation from a bad count).
    const uint64_t limit = uint64_t(1) << 31;
    for (uint64_t c : n)
        if (c >= limit) return bad("corrupt: a count of " + std::to_string(c) + " elements");
    const uint64_t need = np * kPoint + npl * kPlane + nv * (kVertex + kRounded) + nr * kRing + nf * kFragment + nn * kNode;
    if (need != payload.size() - r.at) return bad("corrupt: the counts do not match the size of the file");

    t.points.resize(np);
    for (Vec3& p : t.points) {
        p = r.get_vec3();
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return bad("corrupt: a point is not finite");
    }
    t.planes.resize(npl);
    for (bsp::Plane& p : t.planes) {
        p.a = r.get<int32_t>(), p.b = r.get<int32_t>(), p.c = r.get<int32_t>();
        const bool c_ok = p.c >= 0 ? uint64_t(p.c) < np : uint64_t(-1 - int64_t(p.c)) < np;
        if (p.a < 0 || uint64_t(p.a) >= np || p.b < 0 || uint64_t(p.b) >= np || !c_ok)
            return bad("corrupt: a plane refers to a point out of range");
    }
    t.vertices.resize(nv);
    for (bsp::Vertex& v : t.vertices) {
        const int32_t kind = r.get<int32_t>();
        v.a = r.get<int32_t>(), v.b = r.get<int32_t>(), v.c = r.get<int32_t>();
        auto pt = [&](int32_t i) { return i >= 0 && uint64_t(i) < np; };
        auto pl = [&](int32_t i) { return i >= 0 && uint64_t(i) < npl; };
        bool ok = false;
        if (kind == bsp::Vertex::input) ok = pt(v.a);
        else if (kind == bsp::Vertex::edge) ok = pt(v.a) && pt(v.b) && pl(v.c);
        else if (kind == bsp::Vertex::triple) ok = pl(v.a) && pl(v.b) && pl(v.c);
        if (!ok) return bad("corrupt: a vertex has an unknown kind or refers to a point or plane out of range");
        v.kind = bsp::Vertex::Kind(kind);
    }
    t.rounded.resize(nv);
    for (Vec3& p : t.rounded) {
        p = r.get_vec3();
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return bad("corrupt: a vertex is not finite");
    }
    t.ring.resize(nr);
    for (uint32_t& v : t.ring) {
        v = r.get<uint32_t>();
        if (v >= nv) return bad("corrupt: a fragment refers to a vertex out of range");
    }
    t.fragments.resize(nf);
    for (BspFragment& f : t.fragments) {
        f.facet = r.get<int32_t>(), f.plane = r.get<int32_t>(), f.first = r.get<uint32_t>(), f.count = r.get<uint32_t>();
        f.node = r.get<int32_t>();
        if (f.facet < 0 || size_t(f.facet) >= scene.facets.size() || f.plane < 0 || uint64_t(f.plane) >= npl || f.count < 3 ||
            uint64_t(f.first) + f.count > nr || f.node < 0 || uint64_t(f.node) >= nn)
            return bad("corrupt: a fragment refers to a facet, plane, vertex or node out of range");
    }
    t.nodes.resize(nn);
    // Children come after their parent (the build appends them) and every node but the root is the
    // child of exactly one node, so the nodes form one tree rooted at node 0.
    std::vector<char> is_child(nn, 0);
    for (size_t i = 0; i < nn; ++i) {
        BspNode& d = t.nodes[i];
        d.plane = r.get<int32_t>(), d.front = r.get<int32_t>(), d.back = r.get<int32_t>(), d.first = r.get<uint32_t>();
        d.same = r.get<uint32_t>(), d.opposite = r.get<uint32_t>(), d.depth = r.get<int32_t>();
        auto child = [&](int c) {
            if (c == -1) return true;
            if (c <= int64_t(i) || uint64_t(c) >= nn || is_child[size_t(c)]) return false;
            is_child[size_t(c)] = 1;
            return true;
        };
        const bool children = child(d.front) && child(d.back);
        if (d.plane < 0 || uint64_t(d.plane) >= npl || !children || uint64_t(d.first) + d.same + d.opposite > nf)
            return bad("corrupt: a node refers to a plane, child or fragment out of range, or to a child of another node");
        for (uint32_t k = d.first; k < d.first + d.same + d.opposite; ++k)
            if (t.fragments[k].node != int(i)) return bad("corrupt: a node's fragments are not stored at that node");
    }

    // The filters, recomputed as the build computes them (bsp/prepare.cpp, bsp/build.cpp, the cutter).
    t.filters.resize(npl);
    for (size_t i = 0; i < npl; ++i) {
        const bsp::Plane& p = t.planes[i];
        t.filters[i] = p.c >= 0 ? bsp::plane_filter(t.points[p.a], t.points[p.b], t.points[p.c])
                                : bsp::plane_filter_direction(t.points[p.a], t.points[p.b], t.points[-1 - p.c]);
    }
    t.vfilters.resize(nv);
    const bsp::Kernel k(t);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 4096), [&](const tbb::blocked_range<size_t>& rg) {
        for (size_t v = rg.begin(); v < rg.end(); ++v) t.vfilters[v] = k.box(t.vertices[v]);
    });
    return t;
}

uint64_t bsp_payload_checksum(const char* data, size_t size) { return checksum(std::string_view(data, size)); }

Status save_bsp(const std::string& path, const BspTree& tree, const Scene& scene) {
    return write_file_atomic(path, serialize_bsp(tree, scene));
}

Result<BspTree> load_bsp(const std::string& path, const Scene& scene) {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    return deserialize_bsp(*bytes, scene, path);
}

}  // namespace avis
