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
#include <unordered_map>

namespace avis {
namespace {

struct VecHash {
    size_t operator()(const Vec3& v) const {
        const std::hash<double> h;
        return h(v.x) * 73856093u ^ h(v.y) * 19349663u ^ h(v.z) * 83492791u;
    }
};

class Welder {
public:
    explicit Welder(MeshSoup& m) : m_(m) {}
    int index(const Vec3& p) {
        const Vec3 key(p.x == 0 ? 0.0 : p.x, p.y == 0 ? 0.0 : p.y, p.z == 0 ? 0.0 : p.z);  // -0 == 0
        auto [it, fresh] = map_.try_emplace(key, int(m_.points.size()));
        if (fresh) m_.points.push_back(key);
        return it->second;
    }

private:
    MeshSoup& m_;
    std::unordered_map<Vec3, int, VecHash> map_;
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
    Welder w(m);
    m.faces.reserve(size_t(n));
    for (uint64_t i = 0; i < n; ++i) {
        const char* t = d.data() + 84 + 50 * i;
        std::vector<int> face;
        for (int k = 0; k < 3; ++k) {
            const Vec3 p(le_float(t + 12 + 12 * k), le_float(t + 16 + 12 * k), le_float(t + 20 + 12 * k));
            if (!finite(p))
                return Error{path, 0, "triangle " + std::to_string(i) + ": coordinate is not finite (byte " +
                                          std::to_string(84 + 50 * i + 12 + 12 * k) + ")"};
            face.push_back(w.index(p));
        }
        m.faces.push_back(std::move(face));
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
        std::vector<int> face;
        while (sc.next(tok) && tok == "vertex") {
            double c[3];
            for (int k = 0; k < 3; ++k) {
                if (!sc.next_on_line(tok)) return fail(sc.cur_line(), "vertex: expected 3 coordinates");
                if (!parse_double(tok, c[k])) return fail(sc.line(), "vertex: bad coordinate " + quoted(tok));
                if (!std::isfinite(c[k])) return fail(sc.line(), "vertex: coordinate " + quoted(tok) + " is not finite");
            }
            if (face.size() >= kMaxElements) return fail(sc.line(), "facet with too many vertices");
            face.push_back(w.index(Vec3(c[0], c[1], c[2])));
        }
        if (tok != "endloop") return unexpected("endloop");
        if (face.size() < 3)
            return fail(fline, "facet with " + std::to_string(face.size()) + " vertices (at least 3 expected)");
        if (!expect("endfacet")) return unexpected("endfacet");
        if (m.faces.size() >= kMaxElements) return fail(fline, "more than " + std::to_string(kMaxElements) + " facets");
        m.faces.push_back(std::move(face));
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
