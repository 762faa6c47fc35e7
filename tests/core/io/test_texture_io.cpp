// Textured inputs: OBJ with mtllib / usemtl / map_Kd, PLY (u, v) in its three spellings, scene
// files (a material's texture, a polygon's uv); bad inputs give one error naming the file.
#include "core/io/image.hpp"
#include "core/io/io.hpp"
#include "io_test_util.hpp"

#include <catch2/catch.hpp>

using namespace avis;
using namespace avis::test;

namespace {

std::string checker_png(const std::filesystem::path& dir, const std::string& name) {
    Image img(4, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = float((x + y) % 2);
    auto png = encode_png(img);
    REQUIRE(png.ok());
    return write_file(dir, name, *png);
}

}  // namespace

TEST_CASE("OBJ: mtllib, usemtl and map_Kd give textured materials; ids and uv kept", "[io][texture]") {
    const auto dir = temp_dir("tex_obj");
    std::filesystem::create_directories(dir / "tex");
    checker_png(dir / "tex", "c.png");
    write_file(dir, "m.mtl", "newmtl plain\nKd 1 0 0\nnewmtl wood\nKd 1 1 1\nNs 10\nmap_Kd -clamp on tex/c.png\n");
    const std::string obj = write_file(dir, "q.obj",
                                       "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                       "f 1 2 3\nusemtl wood\nf 1/1 2/2 3/3 4/4\nusemtl plain\nf 1 3 4\nusemtl nowhere\nf 1 2 4\n");
    auto r = load_mesh(obj);
    INFO((r.ok() ? "" : r.error().what()));
    REQUIRE(r.ok());
    const Scene& s = *r;
    REQUIRE(s.facets.size() == 4);
    for (int i = 0; i < 4; ++i) CHECK(s.facets[size_t(i)].id == i);
    REQUIRE(s.textures.size() == 1);
    CHECK(s.textures[0]->wrap() == TextureWrap::clamp);
    CHECK(s.textures[0]->width() == 4);
    CHECK(s.facets[0].material == 0);
    const Material& wood = s.materials[size_t(s.facets[1].material)];
    CHECK(wood.name == "wood");
    CHECK(wood.texture == 0);
    CHECK(wood.n == 10);
    REQUIRE(s.facets[1].uvs.size() == 1);
    CHECK(s.facets[1].uvs[0][2] == Vec2(1, 1));
    CHECK(s.materials[size_t(s.facets[2].material)].color == Vec3(1, 0, 0));
    CHECK(s.facets[3].material == 0);  // an unknown usemtl: the default material, with a warning
    CHECK(!s.report.warnings.empty());
}

TEST_CASE("OBJ: a missing texture or a malformed MTL is an error naming it; a missing MTL a warning", "[io][texture]") {
    const auto dir = temp_dir("tex_obj_bad");
    const std::string a = write_file(dir, "a.obj", "mtllib gone.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    auto ra = load_mesh(a);
    REQUIRE(ra.ok());
    REQUIRE(!ra->report.warnings.empty());
    CHECK_THAT(ra->report.warnings[0], Catch::Contains("gone.mtl"));
    CHECK(ra->facets[0].material == 0);
    write_file(dir, "b.mtl", "newmtl t\nmap_Kd missing.png\n");
    const std::string b = write_file(dir, "b.obj", "mtllib b.mtl\nusemtl t\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    auto rb = load_mesh(b);
    REQUIRE(!rb.ok());
    CHECK_THAT(rb.error().what(), Catch::Contains("missing.png"));
    write_file(dir, "c.mtl", "newmtl t\nKd 1 x 0\n");
    const std::string c = write_file(dir, "c.obj", "mtllib c.mtl\nusemtl t\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    auto rc = load_mesh(c);
    REQUIRE(!rc.ok());
    CHECK_THAT(rc.error().what(), Catch::Contains("c.mtl"));
    const std::string d = write_file(dir, "d.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt nan 0\nf 1/1 2/1 3/1\n");
    auto rd = load_mesh(d);
    REQUIRE(!rd.ok());
    CHECK_THAT(rd.error().what(), Catch::Contains("d.obj"));
    // Finite but beyond 2^20: texel indices and the filters' cell counts would overflow.
    const std::string e = write_file(dir, "e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 1e17 0\nf 1/1 2/1 3/1\n");
    auto re = load_mesh(e);
    REQUIRE(!re.ok());
    CHECK_THAT(re.error().what(), Catch::Contains("e.obj") && Catch::Contains("2^20"));
    const std::string f = write_file(dir, "f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 1048576 -1048576\nf 1/1 2/1 3/1\n");
    CHECK(load_mesh(f).ok());  // the bound itself is accepted
}

TEST_CASE("PLY: u v, s t and texture_u texture_v", "[io][texture]") {
    const auto dir = temp_dir("tex_ply");
    for (const char* names : {"u v", "s t", "texture_u texture_v"}) {
        const std::string n(names);
        const std::string a = n.substr(0, n.find(' ')), b = n.substr(n.find(' ') + 1);
        const std::string ply = write_file(dir, "p.ply",
                                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                           "property float z\nproperty float " + a + "\nproperty float " + b +
                                               "\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                               "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 0.5\n3 0 1 2\n");
        auto r = load_mesh(ply);
        INFO(names);
        REQUIRE(r.ok());
        REQUIRE(r->facets.size() == 1);
        REQUIRE(r->facets[0].uvs.size() == 1);
        CHECK(r->facets[0].uvs[0][2] == Vec2(0, 0.5));
    }
}

TEST_CASE("scene files: a material's texture, a polygon's uv; bad ones named", "[io][texture]") {
    const auto dir = temp_dir("tex_scene");
    checker_png(dir, "c.png");
    const std::string poly = R"({"rings": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0]]], "uv": [[[0,0],[2,0],[2,2],[0,2]]]})";
    const std::string ok = write_file(dir, "s.json", R"({"materials": {"floor": {"texture": "c.png", "texture_wrap": "clamp",
        "texture_linear": true}}, "objects": [{"material": "floor", "polygons": [)" + poly + "]}]}");
    auto r = load_scene_file(ok);
    INFO((r.ok() ? "" : r.error().what()));
    REQUIRE(r.ok());
    REQUIRE(r->textures.size() == 1);
    CHECK(r->textures[0]->wrap() == TextureWrap::clamp);
    CHECK(r->materials[size_t(r->facets[0].material)].texture == 0);
    CHECK(r->facets[0].uvs[0][1] == Vec2(2, 0));

    const std::string missing = write_file(dir, "m.json", R"({"materials": {"f": {"texture": "nope.png"}}, "objects": []})");
    auto rm = load_scene_file(missing);
    REQUIRE(!rm.ok());
    CHECK_THAT(rm.error().what(), Catch::Contains("nope.png"));
    const std::string shape = write_file(dir, "u.json", R"({"objects": [{"polygons": [{"rings": [[[0,0,0],[1,0,0],[0,1,0]]],
        "uv": [[[0,0],[1,0]]]}]}]})");
    auto ru = load_scene_file(shape);
    REQUIRE(!ru.ok());
    CHECK_THAT(ru.error().what(), Catch::Contains("u.json"));
    CHECK_THAT(ru.error().what(), Catch::Contains("uv"));
    const std::string nan = write_file(dir, "n.json", R"({"objects": [{"polygons": [{"rings": [[[0,0,0],[1,0,0],[0,1,0]]],
        "uv": [[[0,0],[1,0],[0,"x"]]]}]}]})");
    CHECK(!load_scene_file(nan).ok());
    const std::string wrap = write_file(dir, "w.json", R"({"materials": {"f": {"texture": "c.png", "texture_wrap": "mirror"}}, "objects": []})");
    auto rw = load_scene_file(wrap);
    REQUIRE(!rw.ok());
    CHECK_THAT(rw.error().what(), Catch::Contains("texture_wrap"));
}
