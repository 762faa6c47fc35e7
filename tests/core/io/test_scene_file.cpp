// JSON scene files: transforms applied in order, materials by name, lights, both camera forms,
// facet ids over all objects in file order, meshes relative to the scene file.
#include "core/io/io.hpp"
#include "io_test_util.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

using namespace avis;
using namespace avis::test;

namespace {

bool near(const Vec3& a, const Vec3& b) { return glm::length(a - b) <= 1e-12 * (1 + glm::length(b)); }

}  // namespace

TEST_CASE("a full scene file: objects, transforms, materials, lights, look-at camera", "[io][scene]") {
    const auto dir = temp_dir("scene_file");
    std::filesystem::create_directories(dir / "meshes");
    write_file(dir / "meshes", "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 3 2\n");
    const std::string scene = write_file(dir, "s.json", R"({
      "materials": {
        "gold": {"color": [1, 0.8, 0.2], "ka": 0.1, "kd": 0.6, "ks": 0.8, "n": 50},
        "glass": {"color": 0.9, "kt": 0.5}
      },
      "ambient": 0.5,
      "background": [0.1, 0.2, 0.3],
      "lights": [
        {"type": "point", "position": [1, 2, 3], "intensity": [1, 0.5, 0.25]},
        {"type": "directional", "direction": [0, 1, 0], "intensity": 0.7}
      ],
      "camera": {"eye": [0, 0, 10], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 30, "size": [640, 480], "ortho": true},
      "objects": [
        {"name": "plate", "material": "gold",
         "transform": [{"scale": 2}, {"translate": [1, 0, 0]}],
         "polygons": [
           {"rings": [[[0,0,0],[4,0,0],[4,4,0],[0,4,0]], [[1,1,0],[1,3,0],[3,3,0],[3,1,0]]]},
           {"rings": [[[0,0,1],[1,0,1],[0,1,1]]], "material": "glass"}
         ]},
        {"name": "tris", "mesh": "meshes/tri.obj",
         "transform": [{"rotate_z": 90}, {"scale": [1, 2, 3]}, {"translate": [0, 0, 5]}]}
      ]
    })");
    auto r = load_scene_file(scene);
    INFO((r.ok() ? "" : r.error().what()));
    REQUIRE(r.ok());
    const Scene& s = *r;
    REQUIRE(s.materials.size() == 3);
    CHECK(s.materials[0].name == "default");
    REQUIRE(s.facets.size() == 4);
    // Ids over all objects in file order.
    for (int i = 0; i < 4; ++i) CHECK(s.facets[size_t(i)].id == i);
    CHECK(s.materials[size_t(s.facets[0].material)].name == "gold");
    CHECK(s.materials[size_t(s.facets[1].material)].name == "glass");
    CHECK(s.materials[size_t(s.facets[1].material)].transparent());
    CHECK(s.facets[2].material == 0);
    CHECK(s.facets[2].object == 1);
    // Scale then translate: (4, 4, 0) -> (9, 8, 0); the hole is kept.
    REQUIRE(s.facets[0].rings.size() == 2);
    CHECK(s.facets[0].rings[0][2] == Vec3(9, 8, 0));
    CHECK(s.facets[0].rings[1][0] == Vec3(3, 2, 0));
    // rotate_z 90: (1,0,0) -> (0,1,0); scale (1,2,3) -> (0,2,0); translate -> (0,2,5).
    CHECK(near(s.facets[2].rings[0][1], Vec3(0, 2, 5)));
    CHECK(near(s.facets[2].rings[0][2], Vec3(-1, 0, 5)));
    // The normal (0,0,1) goes through the inverse transpose: still (0,0,1).
    REQUIRE(s.facets[2].normals.size() == 1);
    CHECK(near(s.facets[2].normals[0][0], Vec3(0, 0, 1)));
    CHECK(s.objects.size() == 2);
    CHECK(s.objects[1].first_facet == 2);
    CHECK(s.objects[1].facet_count == 2);
    CHECK(near(Vec3(s.objects[1].transform * Vec4(1, 0, 0, 1)), Vec3(0, 2, 5)));
    CHECK(s.ambient == Vec3(0.5));
    CHECK(s.background == Vec3(0.1, 0.2, 0.3));
    REQUIRE(s.lights.size() == 2);
    CHECK(s.lights[0].kind == Light::Kind::point);
    CHECK(s.lights[0].intensity == Vec3(1, 0.5, 0.25));
    CHECK(s.lights[1].kind == Light::Kind::directional);
    CHECK(s.lights[1].position == Vec3(0, 1, 0));
    CHECK(s.lights[1].intensity == Vec3(0.7));
    REQUIRE(s.camera.has_value());
    CHECK(s.camera->eye == Vec3(0, 0, 10));
    CHECK(s.camera->fov_deg == 30);
    CHECK(s.camera->width == 640);
    CHECK(s.camera->height == 480);
    CHECK(s.camera->ortho);
    CHECK_FALSE(s.camera->classic.has_value());
}

TEST_CASE("scene file: classic viewing parameters", "[io][scene]") {
    const std::string scene = write_file(temp_dir("scene_file"), "classic.json", R"({
      "camera": {"classic": {"vrp": [0, 0, 0], "cop": [0, 0, 8], "vpn": [0, 0, 1], "vup": [0, 1, 0],
                             "window": [-2, 2, -1.5, 1.5], "f": 1, "b": -20, "resolution": [400, 300],
                             "parallel": false}},
      "objects": [{"polygons": [{"rings": [[[0,0,0],[1,0,0],[0,1,0]]]}]}]
    })");
    auto r = load_scene_file(scene);
    INFO((r.ok() ? "" : r.error().what()));
    REQUIRE(r.ok());
    REQUIRE(r->camera.has_value());
    REQUIRE(r->camera->classic.has_value());
    const ViewingParams& p = *r->camera->classic;
    CHECK(p.cop == Vec3(0, 0, 8));
    CHECK(p.vpn == Vec3(0, 0, 1));
    CHECK(p.umin == -2);
    CHECK(p.umax == 2);
    CHECK(p.vmin == -1.5);
    CHECK(p.vmax == 1.5);
    CHECK(p.f == 1);
    CHECK(p.b == -20);
    CHECK_FALSE(p.parallel);
    CHECK(r->camera->width == 400);
    CHECK(r->camera->height == 300);
}

TEST_CASE("scene file: every transform step, composed in order", "[io][scene]") {
    const std::string scene = write_file(temp_dir("scene_file"), "steps.json", R"({
      "objects": [{"transform": [
          {"translate": [1, 2, 3]}, {"rotate_x": 90}, {"rotate_y": 90},
          {"rotate": {"axis": [1, 1, 1], "degrees": 120}}, {"scale": [2, 3, 4]},
          {"matrix": [[1, 0, 0, 10], [0, 1, 0, 20], [0, 0, 1, 30], [0, 0, 0, 1]]}],
        "polygons": [{"rings": [[[0,0,0],[1,0,0],[0,1,0]]]}]}]
    })");
    auto r = load_scene_file(scene);
    INFO((r.ok() ? "" : r.error().what()));
    REQUIRE(r.ok());
    // The same composition with GLM, step by step (first step applied first).
    const Mat4 I(1.0);
    Mat4 m = glm::translate(I, Vec3(1, 2, 3));
    m = glm::rotate(I, glm::radians(90.0), Vec3(1, 0, 0)) * m;
    m = glm::rotate(I, glm::radians(90.0), Vec3(0, 1, 0)) * m;
    m = glm::rotate(I, glm::radians(120.0), glm::normalize(Vec3(1, 1, 1))) * m;
    m = glm::scale(I, Vec3(2, 3, 4)) * m;
    m = glm::translate(I, Vec3(10, 20, 30)) * m;
    CHECK(r->objects[0].transform == m);
    for (int k = 0; k < 3; ++k) {
        const Vec3 p = k == 0 ? Vec3(0) : k == 1 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        CHECK(r->facets[0].rings[0][size_t(k)] == Vec3(m * Vec4(p, 1)));
    }
    // By hand for the origin: (1,2,3) -rx90-> (1,-3,2) -ry90-> (2,-3,-1) -rot(111,120)-> (-1,2,-3)
    // -scale-> (-2,6,-12) -translate-> (8,26,18).
    CHECK(near(r->facets[0].rings[0][0], Vec3(8, 26, 18)));
}

TEST_CASE("scene file: mesh ids continue after earlier objects, round trip through write_off", "[io][scene]") {
    const auto dir = temp_dir("scene_file");
    write_file(dir, "quad.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 0 1\n");
    const std::string scene = write_file(dir, "ids.json", R"({"objects": [
        {"polygons": [{"rings": [[[0,0,0],[1,0,0],[0,1,0]]]}, {"rings": [[[0,0,0],[1,0,0],[1,1,1],[0,1,0]]]}]},
        {"mesh": "quad.off"},
        {"polygons": [{"rings": [[[5,5,5],[6,5,5],[5,6,5]]]}]}]})");
    auto r = load_scene_file(scene);
    REQUIRE(r.ok());
    std::vector<int> ids;
    for (const Facet& f : r->facets) ids.push_back(f.id);
    // Polygon 1 is non-planar: two triangles with id 1. The mesh's faces are 2 and 3 (3 has only
    // two distinct vertices: skipped, id unused); the last polygon is 4.
    CHECK(ids == std::vector<int>{0, 1, 1, 2, 4});
    CHECK(r->report.non_planar == 1);
    CHECK(r->report.triangulated_pieces == 2);
    CHECK(r->report.degenerate_dropped == 1);
    CHECK(r->max_id() == 4);
    // write_off writes facets (here 5) as faces 0..4, same coordinates.
    const std::string off = (dir / "ids_back.off").string();
    REQUIRE(write_off(*r, off).ok());
    auto back = load_mesh(off);
    REQUIRE(back.ok());
    REQUIRE(back->facets.size() == r->facets.size());
    for (size_t i = 0; i < r->facets.size(); ++i) CHECK(back->facets[i].rings == r->facets[i].rings);
}

TEST_CASE("write_off bridges holes into one ring covering the same area", "[io][off]") {
    Scene s;
    add_face(s, 0, {{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}}, {{1, 1, 0}, {1, 2, 0}, {2, 2, 0}, {2, 1, 0}}});
    const std::string off = (temp_dir("scene_file") / "hole.off").string();
    REQUIRE(write_off(s, off).ok());
    auto r = load_mesh(off);
    REQUIRE(r.ok());
    REQUIRE(r->facets.size() == 1);
    const Ring3& ring = r->facets[0].rings[0];
    CHECK(ring.size() == 10);  // 4 + 4 + the two bridge endpoints visited twice
    Ring2 r2;
    for (const Vec3& p : ring) r2.emplace_back(p.x, p.y);
    CHECK(signed_area(r2) == 15.0);  // 16 - 1, counter-clockwise like the input
}
