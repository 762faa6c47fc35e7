// Mesh input: every format round-trips (same facets, ids, coordinates), every face of the file
// is a facet in file order (non-manifold, repeated, degenerate faces), and the avis parsers agree
// with OpenMesh's readers on files OpenMesh reads correctly.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "io_test_util.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <catch2/catch.hpp>

#include <cstdio>

using namespace avis;
using namespace avis::test;

namespace {

// A small mesh: a tetrahedron plus a quad, with coordinates that floats cannot hold.
const std::vector<Vec3> kPts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 2.0 / 3, 5}, {1.3, 2.0 / 3, 5}, {1.3, 7.7, 5}, {0.1, 7.7, 5}};
const std::vector<std::vector<int>> kFaces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {4, 5, 6, 7}};

// A point rounded to float, as the formats that store float hold it.
// (volatile: GCC 12 at -O3 was seen to drop the double -> float -> double round trip here.)
Vec3 as_float(const Vec3& p) {
    volatile float x = float(p.x), y = float(p.y), z = float(p.z);
    return {double(x), double(y), double(z)};
}

std::string g17(double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", x);
    return b;
}

std::string off_text() {
    std::string s = "OFF\n" + std::to_string(kPts.size()) + " " + std::to_string(kFaces.size()) + " 0\n";
    for (auto& p : kPts) s += g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
    for (auto& f : kFaces) {
        s += std::to_string(f.size());
        for (int v : f) s += " " + std::to_string(v);
        s += "\n";
    }
    return s;
}

void check_same(const Scene& s, bool exact_doubles) {
    REQUIRE(s.facets.size() == kFaces.size());
    for (size_t f = 0; f < kFaces.size(); ++f) {
        CHECK(s.facets[f].id == int(f));
        REQUIRE(s.facets[f].rings.size() == 1);
        REQUIRE(s.facets[f].rings[0].size() == kFaces[f].size());
        for (size_t k = 0; k < kFaces[f].size(); ++k) {
            const Vec3 want = kPts[size_t(kFaces[f][k])];
            const Vec3 got = s.facets[f].rings[0][k];
            if (exact_doubles) CHECK(got == want);
            else CHECK(got == as_float(want));  // formats that store float
        }
    }
    CHECK(s.report.input_faces == kFaces.size());
    CHECK(s.report.non_planar == 0);
    CHECK(s.max_id() == int(kFaces.size()) - 1);
}

}  // namespace

TEST_CASE("OFF round trip keeps ids and exact doubles", "[io][off]") {
    auto dir = temp_dir("mesh_io");
    auto r = load_mesh(write_file(dir, "m.off", off_text()));
    REQUIRE(r.ok());
    check_same(*r, true);
    // write_off -> load_mesh is the identity on facets.
    const std::string back = (dir / "back.off").string();
    REQUIRE(write_off(*r, back).ok());
    auto r2 = load_mesh(back);
    REQUIRE(r2.ok());
    check_same(*r2, true);
}

TEST_CASE("OBJ round trip with normals, uvs, negative indices and comments", "[io][obj]") {
    std::string s = "# test\nmtllib none.mtl\no thing\n";
    for (auto& p : kPts) s += "v " + g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
    s += "vn 0 0 1\nvt 0.25 0.75\n";
    for (size_t f = 0; f < kFaces.size(); ++f) {
        s += "f";
        for (int v : kFaces[f]) s += f == 0 ? " " + std::to_string(v + 1) + "/1/1" : " " + std::to_string(v - int(kPts.size()));
        s += "\r\n";  // Windows line ends too
    }
    auto r = load_mesh(write_file(temp_dir("mesh_io"), "m.obj", s));
    REQUIRE(r.ok());
    check_same(*r, true);
    REQUIRE(r->facets[0].normals.size() == 1);
    CHECK(r->facets[0].normals[0][2] == Vec3(0, 0, 1));
    REQUIRE(r->facets[0].uvs.size() == 1);
    CHECK(r->facets[0].uvs[0][1] == Vec2(0.25, 0.75));
    CHECK(r->facets[1].normals.empty());
}

TEST_CASE("PLY ascii and binary (both byte orders) round trips", "[io][ply]") {
    auto dir = temp_dir("mesh_io");
    const std::string head = "element vertex " + std::to_string(kPts.size()) +
                             "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                             std::to_string(kFaces.size()) + "\nproperty list uchar int vertex_indices\n"
                             "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    std::string a = "ply\nformat ascii 1.0\ncomment made by a test\n" + head;
    for (auto& p : kPts) a += g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
    for (auto& f : kFaces) {
        a += std::to_string(f.size());
        for (int v : f) a += " " + std::to_string(v);
        a += "\n";
    }
    a += "0 1\n";
    auto ra = load_mesh(write_file(dir, "a.ply", a));
    REQUIRE(ra.ok());
    check_same(*ra, true);

    for (bool big : {false, true}) {
        std::string b = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + head;
        auto put_be = [&](auto v) {
            std::string tmp;
            put(tmp, v);
            if (big) std::reverse(tmp.begin(), tmp.end());
            b += tmp;
        };
        for (auto& p : kPts) {
            put_be(p.x);
            put_be(p.y);
            put_be(p.z);
        }
        for (auto& f : kFaces) {
            put_be(uint8_t(f.size()));
            for (int v : f) put_be(int32_t(v));
        }
        put_be(int32_t(0));
        put_be(int32_t(1));
        auto rb = load_mesh(write_file(dir, big ? "be.ply" : "le.ply", b));
        REQUIRE(rb.ok());
        check_same(*rb, true);
    }
}

TEST_CASE("STL ascii and binary round trips, vertices shared by position", "[io][stl]") {
    auto dir = temp_dir("mesh_io");
    // STL holds triangles: use the tetrahedron only, with float-exact coordinates.
    std::string a = "solid t\n";
    std::string b(80, ' ');
    put(b, uint32_t(4));
    for (size_t f = 0; f < 4; ++f) {
        a += "  facet normal 0 0 0\n    outer loop\n";
        for (int k = 0; k < 3; ++k) put(b, 0.0f);
        for (int v : kFaces[f]) {
            const Vec3 p = kPts[size_t(v)];
            a += "      vertex " + g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
            put(b, float(p.x));
            put(b, float(p.y));
            put(b, float(p.z));
        }
        a += "    endloop\n  endfacet\n";
        b += std::string(2, '\0');
    }
    a += "endsolid t\n";
    b.replace(0, 5, "solid");  // a binary STL whose header starts with "solid"
    for (auto [name, bytes] : {std::pair{"a.stl", a}, std::pair{"b.stl", b}}) {
        auto r = load_mesh(write_file(dir, name, bytes));
        REQUIRE(r.ok());
        REQUIRE(r->facets.size() == 4);
        CHECK(r->report.input_vertices == 4);
        for (size_t f = 0; f < 4; ++f) {
            CHECK(r->facets[f].id == int(f));
            for (int k = 0; k < 3; ++k) CHECK(r->facets[f].rings[0][size_t(k)] == kPts[size_t(kFaces[f][size_t(k)])]);
        }
    }
}

TEST_CASE("OM files written by OpenMesh are read through OpenMesh's reader", "[io][om]") {
    OpenMesh::PolyMesh_ArrayKernelT<> mesh;
    std::vector<OpenMesh::VertexHandle> vh;
    for (auto& p : kPts) vh.push_back(mesh.add_vertex(OpenMesh::Vec3f(float(p.x), float(p.y), float(p.z))));
    for (auto& f : kFaces) {
        std::vector<OpenMesh::VertexHandle> fv;
        for (int v : f) fv.push_back(vh[size_t(v)]);
        mesh.add_face(fv);
    }
    const std::string path = (temp_dir("mesh_io") / "m.om").string();
    REQUIRE(OpenMesh::IO::write_mesh(mesh, path));
    auto r = load_mesh(path);
    REQUIRE(r.ok());
    REQUIRE(r->facets.size() == kFaces.size());
    for (size_t f = 0; f < kFaces.size(); ++f) {
        CHECK(r->facets[f].id == int(f));
        // OpenMesh may start a face's cycle at another vertex: compare up to rotation.
        const Ring3& got = r->facets[f].rings[0];
        REQUIRE(got.size() == kFaces[f].size());
        size_t start = 0;
        while (start < got.size() && got[start] != as_float(kPts[size_t(kFaces[f][0])])) ++start;
        REQUIRE(start < got.size());
        for (size_t k = 0; k < got.size(); ++k) {
            const Vec3 want = as_float(kPts[size_t(kFaces[f][k])]);
            const Vec3 have = got[(start + k) % got.size()];
            INFO("face " << f << " corner " << k << " got " << to_string(have) << " want " << to_string(want));
            CHECK(have == want);
        }
    }
}

TEST_CASE("the OFF parser agrees with OpenMesh's reader through the soup importer", "[io][openmesh]") {
    // Float-exact coordinates and no comments: a file OpenMesh's OFF reader reads correctly.
    const std::string path = write_file(temp_dir("mesh_io"), "clean.off",
                                        "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 0.5 0.5\n3 0 1 2\n3 0 1 3\n3 0 1 4\n4 0 0 1 2\n");
    auto ours = read_mesh_soup(path);
    auto theirs = read_with_openmesh(path);
    REQUIRE(ours.ok());
    REQUIRE(theirs.ok());
    CHECK(ours->points == theirs->points);
    CHECK(ours->faces == theirs->faces);
}

TEST_CASE("a non-manifold OFF keeps all its faces, in file order", "[io][off]") {
    // Three triangles on one edge (0-1), a bow-tie at vertex 5, a repeated face, a face with a
    // repeated vertex, a face with 2 distinct vertices, a collinear face, and one after them all.
    const std::string off =
        "OFF\n9 10 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n2 2 0\n3 2 0\n2 3 0\n1 1 0\n"
        "3 0 1 2\n3 1 0 3\n3 0 1 4\n3 5 6 7\n3 5 8 1\n3 0 1 2\n4 0 0 1 2\n3 0 1 0\n3 0 8 5\n3 2 3 4\n";
    auto r = load_mesh(write_file(temp_dir("mesh_io"), "nm.off", off));
    REQUIRE(r.ok());
    const auto& s = *r;
    CHECK(s.report.input_faces == 10);
    CHECK(s.report.degenerate_dropped == 1);  // "3 0 1 0"
    CHECK(s.report.zero_area == 1);           // 0, 8, 5 are collinear
    CHECK(s.report.duplicate == 2);           // face 5 repeats face 0, and so does face 6 once cleaned
    std::vector<int> ids;
    for (const Facet& f : s.facets) ids.push_back(f.id);
    CHECK(ids == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 8, 9});
    CHECK(s.facets[6].rings[0].size() == 3);  // consecutive repeat removed
    CHECK(s.max_id() == 9);
}

TEST_CASE("demo scene shows the pipeline off", "[io][demo]") {
    const Scene s = demo_scene();
    CHECK(s.facets.size() >= 20);
    CHECK(s.facets.size() <= 60);
    CHECK(s.objects.size() >= 3);
    CHECK(s.report.non_planar == 0);
    CHECK(s.report.degenerate_dropped == 0);
    bool hole = false, transparent = false, shiny = false;
    for (const Facet& f : s.facets) {
        hole = hole || f.rings.size() > 1;
        transparent = transparent || s.materials[size_t(f.material)].transparent();
        shiny = shiny || s.materials[size_t(f.material)].ks >= 0.5;
    }
    CHECK(hole);
    CHECK(transparent);
    CHECK(shiny);
    CHECK(!s.lights.empty());
    REQUIRE(s.camera.has_value());
    CHECK(s.camera->width == 800);
    CHECK(s.camera->height == 600);
    // Ids are 0..N-1, one facet each.
    for (size_t i = 0; i < s.facets.size(); ++i) CHECK(s.facets[i].id == int(i));
    // Object ranges tile the facet list.
    size_t next = 0;
    for (const Object& o : s.objects) {
        CHECK(o.first_facet == next);
        next += o.facet_count;
    }
    CHECK(next == s.facets.size());
}
