// Malformed input: each case is an Error naming the file (and the line where there is one),
// never a crash, a hang or a silently partial scene; a file that is not of the format its
// extension names (random bytes, a binary file renamed) says so, through the library and through
// the `avis` binary (one line on stderr, non-zero exit, no output file). Ends with a deterministic
// fuzz pass over truncated and byte-flipped versions of valid files of every format.
#include "cli_testing.hpp"
#include "core/io/io.hpp"
#include "io_test_util.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <catch2/catch.hpp>

#include <random>

#include <sys/stat.h>

using namespace avis;
using namespace avis::test;

namespace {

// Loads `bytes` written as `name`; requires failure naming the file, and line `line` if > 0.
Error expect_error(const std::string& name, const std::string& bytes, int line = 0, const std::string& words = "") {
    const std::string path = write_file(temp_dir("bad_input"), name, bytes);
    auto r = load_input(path);
    INFO(name << ": " << (r.ok() ? std::string("loaded OK") : r.error().what()));
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().what().find(path) != std::string::npos);
    CHECK(r.error().what().find(name) != std::string::npos);
    if (line > 0) CHECK(r.error().line == line);
    if (!words.empty()) CHECK(r.error().message.find(words) != std::string::npos);
    CHECK(r.error().what().find('\n') == std::string::npos);  // one line
    return r.error();
}

const std::string kOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";

// `n` bytes of a fixed pseudo-random sequence (every byte value, NULs included).
std::string random_bytes(size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::string s(n, '\0');
    for (char& c : s) c = char(rng() & 0xff);
    return s;
}

// The first bytes of a PNG file (signature, then the IHDR chunk's length, type and 13 data bytes:
// 29 bytes), as a binary file renamed.
const char kPngBytes[] = "\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x08\x06\0\0\0";
const std::string kPngStart(kPngBytes, sizeof(kPngBytes) - 1);

}  // namespace

TEST_CASE("missing, unreadable and unknown files", "[io][bad]") {
    auto r = load_input("/nonexistent/dir/mesh.off");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().what().find("/nonexistent/dir/mesh.off") != std::string::npos);
    CHECK(r.error().message.find("no such file") != std::string::npos);
    auto d = load_input(temp_dir("bad_input").string() + "/");
    CHECK_FALSE(d.ok());
    const std::string dir_off = (temp_dir("bad_input") / "adir.off").string();
    std::filesystem::create_directories(dir_off);
    auto rd = load_input(dir_off);
    REQUIRE_FALSE(rd.ok());
    CHECK(rd.error().message.find("directory") != std::string::npos);
    // A FIFO is refused at once (the open does not wait for a writer).
    const std::string fifo = (temp_dir("bad_input") / "pipe.off").string();
    std::filesystem::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    auto rf = load_input(fifo);
    REQUIRE_FALSE(rf.ok());
    CHECK(rf.error().what().find("pipe.off: cannot read: not a regular file") != std::string::npos);
    expect_error("mesh.xyz", "whatever", 0, "unknown mesh format");
    expect_error("noextension", "OFF\n0 0 0\n", 0, "unknown mesh format");
    const std::string unreadable = write_file(temp_dir("bad_input"), "locked.off", kOff);
    std::filesystem::permissions(unreadable, std::filesystem::perms::none);
    if (::geteuid() != 0) {  // root reads anything
        auto ru = load_input(unreadable);
        REQUIRE_FALSE(ru.ok());
        CHECK(ru.error().what().find("locked.off") != std::string::npos);
    }
}

TEST_CASE("malformed OFF", "[io][bad][off]") {
    expect_error("empty.off", "", 0, "empty");
    expect_error("header.off", "OF\n1 0 0\n", 1, "OFF");
    expect_error("binary.off", "OFF BINARY\n", 1, "binary");
    expect_error("nocounts.off", "OFF\n", 0, "truncated");
    expect_error("badcount.off", "OFF\nfour 2 0\n", 2, "bad count");
    expect_error("negcount.off", "OFF\n-4 2 0\n", 2, "bad count");
    expect_error("truncv.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", 0, "truncated");
    expect_error("shortv.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", 4, "3 coordinates");
    expect_error("truncf.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n", 0, "expected 2 faces");
    expect_error("shortf.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2\n3 0 1 3\n", 7, "declares 4");
    expect_error("range.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 4\n", 8, "out of range");
    expect_error("neg.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 -1 2\n3 0 1 3\n", 7, "out of range");
    expect_error("nan.off", "OFF\n4 2 0\n0 0 0\n1 nan 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n", 4, "not finite");
    expect_error("inf.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 -inf\n0 0 1\n3 0 1 2\n3 0 1 3\n", 5, "not finite");
    expect_error("overflow.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 1e999\n0 0 1\n3 0 1 2\n3 0 1 3\n", 5);
    expect_error("garbage.off", "OFF\n4 2 0\n0 0 0\n1 x 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n", 4, "bad coordinate");
    expect_error("hugev.off", "OFF\n4000000000 2 0\n0 0 0\n", 2, "limit");
    expect_error("bigv.off", "OFF\n200000000 2 0\n0 0 0\n", 2, "bytes of the file");
    expect_error("hugeface.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n", 6, "exceeds");
    expect_error("facejunk.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 x\n", 6, "unexpected");
}

TEST_CASE("malformed OBJ", "[io][bad][obj]") {
    const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    expect_error("range.obj", v + "f 1 2 4\n", 4, "out of range");
    expect_error("zero.obj", v + "f 0 1 2\n", 4, "bad vertex reference");
    expect_error("negbeyond.obj", v + "f -1 -2 -4\n", 4, "before the first");
    expect_error("badref.obj", v + "f 1 2 x\n", 4, "bad vertex reference");
    expect_error("slashes.obj", v + "f 1/1/1/1 2 3\n", 4, "bad vertex reference");
    expect_error("vt.obj", v + "vt 0 0\nf 1/2 2/1 3/1\n", 5, "texture coordinate index");
    expect_error("vn.obj", v + "vn 0 0 1\nf 1//2 2//1 3//1\n", 5, "normal index");
    expect_error("short.obj", "v 0 0 0\nv 1 0\n", 2, "3 numbers");
    expect_error("nan.obj", "v 0 0 0\nv 1 NaN 0\n", 2, "not finite");
    expect_error("inf.obj", "v 0 0 0\nvn 1 inf 0\n", 2, "not finite");
    expect_error("bad.obj", "v 0 0 0\nv 1 0,5 0\n", 2, "bad number");
}

TEST_CASE("a file that is not of its extension's format says so", "[io][bad]") {
    // OBJ has no header: the first statement must be one of the format's, and there must be one.
    expect_error("random.obj", random_bytes(600, 1), 0, "not an OBJ file");
    expect_error("png.obj", kPngStart + random_bytes(200, 2), 1, "not an OBJ file");
    expect_error("text.obj", "Hello, world.\nv 0 0 0\n", 1, "not an OBJ file");
    expect_error("empty.obj", "", 0, "no OBJ statement");
    expect_error("comments.obj", "# nothing but a comment\n\n   \n", 0, "no OBJ statement");
    // An OBJ whose first statement is known and a later one unknown is read (unknown ignored).
    const std::string later = write_file(temp_dir("bad_input"), "later.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nxyz 1\nf 1 2 3\n");
    auto r = load_input(later);
    REQUIRE(r.ok());
    CHECK(r->facets.size() == 1);
    // The other formats have a header or a magic number.
    expect_error("random.off", random_bytes(600, 3), 0, "not an OFF file");
    expect_error("png.off", kPngStart, 1, "not an OFF file");
    expect_error("random.ply", random_bytes(600, 4), 0, "magic");
    expect_error("png.ply", kPngStart, 1, "magic");
    expect_error("random.stl", random_bytes(600, 5), 0, "binary STL");
    expect_error("png.stl", kPngStart, 0, "not an STL file");
    expect_error("random.om", random_bytes(600, 6), 0, "magic");
    expect_error("random.json", random_bytes(600, 7), 0, "syntax error");
    expect_error("png.json", kPngStart, 0, "syntax error");
}

TEST_CASE("avis render on a file that is not of its extension's format", "[cli][bad]") {
    const fs::path out = tmpdir() / "notformat.png";
    for (const char* ext : {"obj", "off", "ply", "stl", "om", "json"})
        for (int k = 0; k < 2; ++k) {
            const std::string name = std::string(k ? "png_renamed." : "random_bytes.") + ext;
            const fs::path in = tmpdir() / name;
            std::ofstream(in, std::ios::binary) << (k ? kPngStart : random_bytes(700, 10 + k));
            fs::remove(out);
            const Run run = run_avis("render " + in.string() + " -o " + out.string());
            INFO(name << ": exit " << run.code << ", stderr: " << run.err);
            CHECK(run.code != 0);
            CHECK(run.err.find(in.string()) != std::string::npos);
            CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
            CHECK_FALSE(fs::exists(out));
        }
}

TEST_CASE("malformed PLY", "[io][bad][ply]") {
    const std::string h = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    expect_error("magic.ply", "plx\n", 1, "magic");
    expect_error("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", 0, "end_header");
    expect_error("format.ply", "ply\nformat foo 1.0\nend_header\n", 2, "format");
    expect_error("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n", 4, "type");
    expect_error("nox.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nend_header\n0\n", 3, "x, y and z");
    expect_error("huge.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nend_header\n", 3, "limit");
    expect_error("big.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\n"
                            "property float y\nproperty float z\nend_header\n", 3, "bytes of the file");
    expect_error("trunc.ply", h + "0 0 0\n1 0 0\n", 0, "truncated");
    expect_error("range.ply", h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 13, "out of range");
    expect_error("neg.ply", h + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", 13, "out of range");
    expect_error("nan.ply", h + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", 11, "not finite");
    expect_error("bad.ply", h + "0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n", 11, "bad number");
    std::string b = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    std::string body;
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(body, f);
    std::string bt = b + body;
    bt.resize(bt.size() - 3);
    expect_error("btrunc.ply", bt, 0, "truncated");
    std::string bl = b + body;
    put(bl, uint8_t(255));
    expect_error("blist.ply", bl, 0, "exceeds");
    std::string bn = b + body;
    bn.replace(b.size() + 4, 4, std::string("\x00\x00\xc0\x7f", 4));  // a NaN
    put(bn, uint8_t(3));
    for (int32_t i : {0, 1, 2}) put(bn, i);
    expect_error("bnan.ply", bn, 0, "not finite");
}

TEST_CASE("malformed STL", "[io][bad][stl]") {
    std::string b(80, ' ');
    put(b, uint32_t(1000));
    b += std::string(50, '\0');
    expect_error("count.stl", b, 0, "declares 1000 triangles");
    expect_error("short.stl", "abc", 0, "not an STL");
    const std::string f = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
    expect_error("noend.stl", f, 0, "endsolid");
    expect_error("truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0", 5, "3 coordinates");
    expect_error("nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n", 5, "not finite");
    expect_error("word.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvortex 0 1 0\nendloop\n", 6, "endloop");
    expect_error("two.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n", 2, "2 vertices");
    std::string bn(80, ' ');
    put(bn, uint32_t(1));
    for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f}) put(bn, v);
    put(bn, std::numeric_limits<float>::infinity());
    put(bn, 0.f);
    put(bn, 0.f);
    bn += std::string(2, '\0');
    expect_error("inf.stl", bn, 0, "not finite");
}

TEST_CASE("malformed OM", "[io][bad][om]") {
    expect_error("short.om", "OM", 0, "too short");
    expect_error("magic.om", std::string(32, 'x'), 0, "magic");
    std::string h = "OMP\x02";
    put(h, uint32_t(4000000));
    put(h, uint32_t(1));
    put(h, uint32_t(1));
    expect_error("huge.om", h + std::string(64, '\0'), 0, "bytes of the file");
    // A real OM file, truncated.
    OpenMesh::PolyMesh_ArrayKernelT<> mesh;
    std::vector<OpenMesh::VertexHandle> vh;
    for (int i = 0; i < 4; ++i) vh.push_back(mesh.add_vertex(OpenMesh::Vec3f(float(i & 1), float(i >> 1), 0.f)));
    mesh.add_face(vh[0], vh[1], vh[3]);
    mesh.add_face(vh[0], vh[3], vh[2]);
    const std::string good = (temp_dir("bad_input") / "good.om").string();
    REQUIRE(OpenMesh::IO::write_mesh(mesh, good));
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(load_input(good).ok());
    expect_error("trunc.om", bytes.substr(0, bytes.size() / 2));
}

TEST_CASE("malformed scene files", "[io][bad][json]") {
    expect_error("syntax.json", "{\n  \"objects\": [\n    {\"mesh\": \"a.off\",}\n  ]\n}\n", 3, "syntax error");
    expect_error("empty.json", "", 0, "JSON");
    expect_error("unknown.json", "{\"objects\": [], \"colour\": 1}", 0, "unknown key 'colour'");
    expect_error("type.json", "{\"objects\": [{\"polygons\": [{\"rings\": [[[0,0,0],[1,0],[0,1,0]]]}]}]}", 0,
                 "objects[0].polygons[0].rings[0][1]");
    expect_error("nomesh.json", "{\"objects\": [{\"mesh\": \"missing.off\"}]}", 0, "no such file");
    expect_error("both.json", "{\"objects\": [{\"mesh\": \"a.off\", \"polygons\": []}]}", 0, "exactly one");
    expect_error("mat.json", "{\"objects\": [{\"polygons\": [], \"material\": \"gold\"}]}", 0, "unknown material 'gold'");
    expect_error("big.json", "{\"ambient\": 1e999, \"objects\": []}", 0);
    expect_error("nan.json", "{\"ambient\": NaN, \"objects\": []}", 1, "syntax error");
    expect_error("kt.json", "{\"materials\": {\"m\": {\"kt\": 2}}, \"objects\": []}", 0, "kt");
    expect_error("singular.json", "{\"objects\": [{\"polygons\": [], \"transform\": [{\"scale\": 0}]}]}", 0, "singular");
    expect_error("step.json", "{\"objects\": [{\"polygons\": [], \"transform\": [{\"shear\": 1}]}]}", 0, "unknown transform");
    expect_error("light.json", "{\"lights\": [{\"type\": \"spot\", \"position\": [0,0,0]}], \"objects\": []}", 0, "point");
    expect_error("cam.json", "{\"camera\": {\"classic\": {\"vrp\": [0,0,0]}, \"eye\": [0,0,1]}, \"objects\": []}", 0, "classic");
    expect_error("noobjects.json", "{}", 0, "objects");
    // An error inside a mesh of the scene names the mesh file and the line.
    const auto dir = temp_dir("bad_input");
    write_file(dir, "sub_bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n");
    const std::string scene = write_file(dir, "withmesh.json", "{\"objects\": [{\"mesh\": \"sub_bad.off\"}]}");
    auto r = load_input(scene);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().line == 6);
    CHECK(r.error().what().find("sub_bad.off") != std::string::npos);
    CHECK(r.error().what().find("withmesh.json") != std::string::npos);
}

TEST_CASE("fuzz: truncated and corrupted files never crash or hang", "[io][bad][fuzz]") {
    // Valid files of every format, then every prefix length (sampled) and random byte changes.
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(ply, f);
    put(ply, uint8_t(3));
    for (int32_t i : {0, 1, 2}) put(ply, i);
    std::string stl(80, ' ');
    put(stl, uint32_t(1));
    for (float f : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(stl, f);
    stl += std::string(2, '\0');
    const std::vector<std::pair<std::string, std::string>> seeds = {
        {"f.off", kOff},
        {"f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf -1 -2 -3\n"},
        {"f.ply", ply},
        {"f.stl", stl},
        {"g.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n"},
        {"f.json", "{\"objects\": [{\"polygons\": [{\"rings\": [[[0,0,0],[1,0,0],[0,1,0]]]}]}], \"camera\": {\"eye\": [0,0,5]}}"},
    };
    std::mt19937 rng(12345);
    const auto dir = temp_dir("fuzz");
    int loaded = 0, failed = 0;
    for (const auto& [name, good] : seeds) {
        REQUIRE(load_input(write_file(dir, name, good)).ok());
        for (size_t len = 0; len < good.size(); len += 1 + good.size() / 40) {
            auto r = load_input(write_file(dir, name, good.substr(0, len)));
            (r.ok() ? loaded : failed)++;
            if (!r.ok()) CHECK(r.error().file.find(name) != std::string::npos);
        }
        for (int trial = 0; trial < 60; ++trial) {
            std::string bad = good;
            const int edits = 1 + int(rng() % 4);
            for (int e = 0; e < edits; ++e) {
                const size_t at = rng() % bad.size();
                const char choices[] = {'\0', '\xff', '9', '-', ' ', '\n', '#', '/', 'e', '.'};
                bad[at] = (rng() % 2) ? char(rng() % 256) : choices[rng() % sizeof choices];
            }
            auto r = load_input(write_file(dir, name, bad));
            (r.ok() ? loaded : failed)++;
            if (r.ok())
                for (const Facet& f : r->facets)
                    for (const Ring3& ring : f.rings)
                        for (const Vec3& p : ring) CHECK(finite(p));
        }
    }
    CHECK(failed > 0);
    CHECK(loaded + failed > 300);
}
