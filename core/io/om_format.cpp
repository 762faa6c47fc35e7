// Reading through OpenMesh's own readers (OpenMesh::IO::IOManager) into the polygon-soup importer,
// with OpenMesh's console output (omerr, omlog, omout, and the std::cerr it sometimes uses)
// silenced: the library never prints. Used for OpenMesh's binary .om format, whose only writer
// is OpenMesh, with the header counts checked against the file size first and the result
// checked after (indices in range, finite coordinates, counts as declared). A build without
// OpenMesh (AVIS_HAVE_OPENMESH undefined) checks the header and says how to get the reader.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"

#include <cstring>

#ifdef AVIS_HAVE_OPENMESH
#include "core/io/internal/mesh_importer.hpp"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <iostream>
#include <mutex>
#include <streambuf>

namespace avis {
namespace {

class NullBuf : public std::streambuf {
protected:
    int overflow(int c) override { return c == EOF ? 0 : c; }
    std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// Silences OpenMesh while alive. OpenMesh's reader registry is global, so reads are serialised.
class Quiet {
public:
    Quiet() : lock_(mutex()) {
        omerr().disable();
        omlog().disable();
        omout().disable();
        cerr_ = std::cerr.rdbuf(&null_);
        cout_ = std::cout.rdbuf(&null_);
    }
    ~Quiet() {
        std::cerr.rdbuf(cerr_);
        std::cout.rdbuf(cout_);
        omerr().enable();
        omlog().enable();
        omout().enable();
    }

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    NullBuf null_;
    std::streambuf* cerr_ = nullptr;
    std::streambuf* cout_ = nullptr;
};

}  // namespace

Result<MeshSoup> read_with_openmesh(const std::string& path) {
    SoupImporter imp;
    bool ok = false;
    {
        Quiet quiet;
        OpenMesh::IO::Options opt;
        opt += OpenMesh::IO::Options::VertexNormal;
        opt += OpenMesh::IO::Options::VertexTexCoord;
        try {
            ok = OpenMesh::IO::IOManager().read(path, imp, opt);
        } catch (const std::exception& e) {
            return Error{path, 0, std::string("OpenMesh reader failed: ") + e.what()};
        }
        imp.finish();
    }
    if (!ok) return Error{path, 0, "OpenMesh could not read the file (malformed or unsupported)"};
    if (imp.bad_topology) return Error{path, 0, "malformed face topology (a halfedge cycle does not close)"};
    MeshSoup m;
    const int64_t nv = int64_t(imp.points.size());
    for (size_t i = 0; i < imp.points.size(); ++i)
        if (!finite(imp.points[i])) return Error{path, 0, "vertex " + std::to_string(i) + ": coordinate is not finite"};
    for (size_t f = 0; f < imp.faces.size(); ++f)
        for (int v : imp.faces[f])
            if (v < 0 || v >= nv)
                return Error{path, 0, "face " + std::to_string(f) + ": vertex index " + std::to_string(v) +
                                          " out of range [0, " + std::to_string(nv) + ")"};
    bool all_n = nv > 0, all_t = nv > 0;
    for (int64_t i = 0; i < nv; ++i) {
        all_n = all_n && imp.has_normal[size_t(i)];
        all_t = all_t && imp.has_texcoord[size_t(i)];
    }
    m.points = std::move(imp.points);
    for (const std::vector<int>& f : imp.faces) m.faces.push_back(f);
    if (all_n) {
        m.normals = std::move(imp.normals);
        m.face_normals = m.faces;
    }
    if (all_t) {
        m.uvs = std::move(imp.texcoords);
        m.face_uvs = m.faces;
    }
    return m;
}

}  // namespace avis
#endif

namespace avis {

Result<MeshSoup> parse_om(const std::string& path, std::string_view data) {
    if (data.size() < 16 || data[0] != 'O' || data[1] != 'M')
        return Error{path, 0, data.size() < 16 ? "not an OM file: too short for the header" : "not an OM file: bad magic"};
    uint32_t n[3];
    std::memcpy(n, data.data() + 4, 12);
    if (n[0] > kMaxElements || n[1] > kMaxElements || n[2] > kMaxElements || uint64_t(n[0]) * 3 > data.size() ||
        uint64_t(n[1]) > data.size() || uint64_t(n[2]) > data.size())
        return Error{path, 0, "header declares " + std::to_string(n[0]) + " vertices, " + std::to_string(n[1]) +
                                  " faces, " + std::to_string(n[2]) + " edges: more than the " +
                                  std::to_string(data.size()) + " bytes of the file can hold"};
#ifndef AVIS_HAVE_OPENMESH
    return Error{path, 0, "this build of avis reads no .om files (install libopenmesh-dev and configure again)"};
#else
    auto m = read_with_openmesh(path);
    if (!m) return m;
    if (m->points.size() != n[0] || m->faces.size() != n[1])
        return Error{path, 0, "truncated: header declares " + std::to_string(n[0]) + " vertices and " +
                                  std::to_string(n[1]) + " faces, the file holds " + std::to_string(m->points.size()) +
                                  " and " + std::to_string(m->faces.size())};
    return m;
#endif
}

}  // namespace avis
