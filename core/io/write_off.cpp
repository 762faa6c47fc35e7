// write_off: the facets as an ASCII OFF, for round trips. Coordinates are written with 17
// significant digits, so reading the file back gives the same doubles. A facet with holes is
// written as one ring: each hole joined to the outer boundary by a bridge (as in the ear
// clipper), which covers the same region.
#include "core/io/io.hpp"
#include "core/triangulate.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

namespace avis {
namespace {

// The outer ring with every hole bridged in, as positions, in the facet's winding.
Ring3 single_ring(const Facet& f) {
    const auto refs = bridge_holes(project_face(f.rings));
    Ring3 r;
    r.reserve(refs.size());
    for (const VertexRef& v : refs) r.push_back(f.rings[size_t(v.ring)][size_t(v.index)]);
    return r;
}

}  // namespace

Status write_off(const Scene& scene, const std::string& path) {
    std::vector<Ring3> rings;
    rings.reserve(scene.facets.size());
    for (const Facet& f : scene.facets) rings.push_back(f.rings.size() <= 1 ? (f.rings.empty() ? Ring3{} : f.rings[0]) : single_ring(f));
    std::string out = "OFF\n";
    size_t nv = 0;
    for (const Ring3& r : rings) nv += r.size();
    out += std::to_string(nv) + " " + std::to_string(rings.size()) + " 0\n";
    char buf[96];
    for (const Ring3& r : rings)
        for (const Vec3& p : r) {
            std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
            out += buf;
        }
    size_t base = 0;
    for (const Ring3& r : rings) {
        out += std::to_string(r.size());
        for (size_t i = 0; i < r.size(); ++i) out += " " + std::to_string(base + i);
        out += "\n";
        base += r.size();
    }
    // Atomic: write a temporary file beside the target, then rename.
    const std::string tmp = path + ".tmp";
    FILE* fp = std::fopen(tmp.c_str(), "wb");
    if (!fp) return Error{path, 0, "cannot write: " + std::string(std::strerror(errno))};
    const bool ok = std::fwrite(out.data(), 1, out.size(), fp) == out.size();
    if (std::fclose(fp) != 0 || !ok) {
        std::remove(tmp.c_str());
        return Error{path, 0, "cannot write: " + std::string(std::strerror(errno))};
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        return Error{path, 0, "cannot write: " + ec.message()};
    }
    return Ok{};
}

}  // namespace avis
