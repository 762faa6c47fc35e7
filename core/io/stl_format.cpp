// STL reader, ASCII ("solid ... facet normal ... outer loop vertex x y z ... endloop endfacet ...
// endsolid") and binary (80-byte header, uint32 triangle count, 50 bytes per triangle). A file is
// binary when its size is exactly 84 + 50 * count, whatever its first bytes say. OpenMesh's STL
// reader merges vertices and drops triangles whose corners coincide (so later face ids shift),
// so avis parses STL itself; vertices are shared by exact position.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/text_scan.hpp"

#include <bit>
#include <cstring>
#include <algorithm>

namespace avis {
namespace {

// Shares vertices by exact position: an open-addressing hash table of point indices (linear
// probing, at most half full), keyed by the coordinates' bits (-0 is made 0 first).
class Welder {
public:
    explicit Welder(MeshSoup& m, size_t expected = 0) : m_(m) { rehash(std::bit_ceil(std::max<size_t>(64, 2 * expected))); }
    int index(const Vec3& p) {
        const Vec3 key(p.x == 0 ? 0.0 : p.x, p.y == 0 ? 0.0 : p.y, p.z == 0 ? 0.0 : p.z);  // -0 == 0
        for (size_t s = hash(key) & mask_;; s = (s + 1) & mask_) {
            const int i = slots_[s];
            if (i < 0) {
                const int fresh = int(m_.points.size());
                m_.points.push_back(key);
                slots_[s] = fresh;
                if (2 * m_.points.size() > slots_.size()) rehash(2 * slots_.size());
                return fresh;
            }
            if (m_.points[size_t(i)] == key) return i;
        }
    }

private:
    static uint64_t bits(double d) {
        uint64_t u;
        std::memcpy(&u, &d, 8);
        return u;
    }
    static size_t hash(const Vec3& v) {
        uint64_t h = bits(v.x) * 0x9E3779B97F4A7C15ull;
        h = (h ^ (h >> 29) ^ bits(v.y)) * 0xBF58476D1CE4E5B9ull;
        h = (h ^ (h >> 31) ^ bits(v.z)) * 0x94D049BB133111EBull;
        return size_t(h ^ (h >> 32));
    }
    void rehash(size_t n) {
        slots_.assign(n, -1);
        mask_ = n - 1;
        for (size_t i = 0; i < m_.points.size(); ++i) {
            size_t s = hash(m_.points[i]) & mask_;
            while (slots_[s] >= 0) s = (s + 1) & mask_;
            slots_[s] = int(i);
        }
    }
    MeshSoup& m_;
    std::vector<int> slots_;
    size_t mask_ = 0;
};

float le_float(const char* p) {
    uint32_t u;
    std::memcpy(&u, p, 4);
    if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

Result<MeshSoup> parse_binary(const std::string& path, std::string_view d, uint64_t n) {
    MeshSoup m;
    reserve_huge(m.points, size_t(n) / 2 + 3);  // a closed triangle mesh has about n / 2 vertices
    Welder w(m, size_t(n) / 2 + 3);
    m.faces.reserve(size_t(n), 3 * size_t(n));
    for (uint64_t i = 0; i < n; ++i) {
        const char* t = d.data() + 84 + 50 * i;
        for (int k = 0; k < 3; ++k) {
            const Vec3 p(le_float(t + 12 + 12 * k), le_float(t + 16 + 12 * k), le_float(t + 20 + 12 * k));
            if (!finite(p))
                return Error{path, 0, "triangle " + std::to_string(i) + ": coordinate is not finite (byte " +
                                          std::to_string(84 + 50 * i + 12 + 12 * k) + ")"};
            m.faces.add(w.index(p));
        }
        m.faces.end_face();
    }
    return m;
}

Result<MeshSoup> parse_ascii(const std::string& path, std::string_view text) {
    auto fail = [&](int line, std::string msg) { return Error{path, line, std::move(msg)}; };
    TextScanner sc(text, false);
    MeshSoup m;
    Welder w(m);
    std::string_view tok;
    auto expect = [&](std::string_view word) -> bool { return sc.next(tok) && tok == word; };
    auto unexpected = [&](std::string_view wanted) {
        return sc.at_end() ? fail(sc.cur_line(), "truncated: file ends where '" + std::string(wanted) + "' was expected")
                           : fail(sc.line(), "expected '" + std::string(wanted) + "', found " + quoted(tok));
    };
    if (!expect("solid")) return unexpected("solid");
    sc.skip_line();  // the solid's name
    while (sc.next(tok)) {
        if (tok == "endsolid") {
            sc.skip_line();
            if (sc.at_end()) return m;
            if (!expect("solid")) return unexpected("solid");  // several solids in one file
            sc.skip_line();
            continue;
        }
        if (tok != "facet") return unexpected("facet");
        const int fline = sc.line();
        sc.skip_line();  // "normal nx ny nz": avis computes its own normals
        if (!expect("outer")) return unexpected("outer");
        if (!expect("loop")) return unexpected("loop");
        while (sc.next(tok) && tok == "vertex") {
            double c[3];
            for (int k = 0; k < 3; ++k) {
                const int got = sc.number(c[k], tok, false);
                if (got == 0) return fail(sc.cur_line(), "vertex: expected 3 coordinates");
                if (got < 0) return fail(sc.line(), "vertex: bad coordinate " + quoted(tok));
                if (!std::isfinite(c[k])) return fail(sc.line(), "vertex: coordinate " + quoted(tok) + " is not finite");
            }
            if (m.faces.open_size() >= kMaxElements) return fail(sc.line(), "facet with too many vertices");
            m.faces.add(w.index(Vec3(c[0], c[1], c[2])));
        }
        if (tok != "endloop") return unexpected("endloop");
        if (m.faces.open_size() < 3)
            return fail(fline, "facet with " + std::to_string(m.faces.open_size()) + " vertices (at least 3 expected)");
        if (!expect("endfacet")) return unexpected("endfacet");
        if (m.faces.size() >= kMaxElements) return fail(fline, "more than " + std::to_string(kMaxElements) + " facets");
        m.faces.end_face();
    }
    return fail(sc.cur_line(), "truncated: no 'endsolid'");
}

}  // namespace

Result<MeshSoup> parse_stl(const std::string& path, std::string_view data) {
    if (data.size() >= 84) {
        uint32_t n;
        std::memcpy(&n, data.data() + 80, 4);
        if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
        if (84 + 50 * uint64_t(n) == data.size()) {
            if (n > kMaxElements) return Error{path, 0, "binary STL with more than " + std::to_string(kMaxElements) + " triangles"};
            return parse_binary(path, data, n);
        }
    }
    size_t i = 0;
    while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
    if (data.substr(i, 5) == "solid") {
        // Binary files may start with "solid" too: text with NUL bytes is a binary file whose size
        // does not match its count.
        if (data.find('\0') == std::string_view::npos) return parse_ascii(path, data);
    }
    if (data.size() < 84) return Error{path, 0, "not an STL file: too short for a binary STL and no 'solid' header"};
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    return Error{path, 0, "binary STL: header declares " + std::to_string(n) + " triangles (" +
                              std::to_string(84 + 50 * uint64_t(n)) + " bytes) but the file has " +
                              std::to_string(data.size()) + " bytes"};
}

}  // namespace avis
