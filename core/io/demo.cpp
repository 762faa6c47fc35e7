// demo_scene: the built-in scene `avis render` draws with no input. It shows the pipeline off:
// a floor of 16 tiles textured with one mip-mapped checkerboard (16 x 16 squares over the floor), a cube turned about y, an L-shaped concave plate with a square hole, two
// triangles that pierce each other, a half-transparent glass pane (Kt = 0.5) in front of the
// cube, shiny materials for Phong highlights (one on the floor), two point lights and a directional light.
// Every facet is exactly planar (rotations about y keep vertical faces exact rectangles).
#include "core/io/io.hpp"
#include "core/io/internal/scene_checks.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace avis {
namespace {

int add_material(Scene& s, const std::string& name, Vec3 color, double ka, double kd, double ks, double n, double kt) {
    Material m;
    m.name = name;
    m.color = color;
    m.ka = ka;
    m.kd = kd;
    m.ks = ks;
    m.n = n;
    m.kt = kt;
    s.materials.push_back(m);
    return int(s.materials.size()) - 1;
}

// Starts an object; returns its index. end_object() closes its facet range.
int begin_object(Scene& s, const std::string& name, const Mat4& t = Mat4(1.0)) {
    s.objects.push_back(Object{name, t, s.facets.size(), 0});
    return int(s.objects.size()) - 1;
}
void end_object(Scene& s) { s.objects.back().facet_count = s.facets.size() - s.objects.back().first_facet; }

}  // namespace

Scene demo_scene() {
    Scene s;
    const int floor = add_material(s, "floor", {0.85, 0.85, 0.8}, 0.2, 0.7, 0.6, 40, 1);
    {  // 256 x 256 texels, squares of 16: light (1) and dark (0.3), linear
        std::vector<Vec3> t(256 * 256);
        for (int j = 0; j < 256; ++j)
            for (int i = 0; i < 256; ++i) t[size_t(j) * 256 + i] = Vec3((i / 16 + j / 16) % 2 ? 0.3 : 1.0);
        s.textures.push_back(std::make_shared<Texture>("checkerboard", 256, 256, std::move(t)));
        s.materials[size_t(floor)].texture = 0;
    }
    const int red = add_material(s, "red-plastic", {0.85, 0.15, 0.1}, 0.15, 0.7, 0.6, 64, 1);
    const int gold = add_material(s, "gold", {0.95, 0.7, 0.2}, 0.15, 0.6, 0.8, 48, 1);
    const int green = add_material(s, "green", {0.2, 0.75, 0.3}, 0.15, 0.75, 0.4, 32, 1);
    const int teal = add_material(s, "teal", {0.1, 0.55, 0.75}, 0.15, 0.75, 0.4, 32, 1);
    const int glass = add_material(s, "glass", {0.6, 0.8, 1.0}, 0.1, 0.3, 0.9, 96, 0.5);
    int id = 0;

    // Floor: 4 x 4 tiles of side 2 on y = 0, facing up (counter-clockwise seen from +y), uv =
    // ((x + 4) / 8, (z + 4) / 8): the texture once over the floor.
    int o = begin_object(s, "floor");
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) {
            const double x0 = -4 + 2 * i, z0 = -4 + 2 * k;
            Ring3 r{{x0, 0, z0}, {x0, 0, z0 + 2}, {x0 + 2, 0, z0 + 2}, {x0 + 2, 0, z0}};
            std::vector<Vec2> uv;
            for (const Vec3& p : r) uv.push_back(Vec2(p.x + 4, p.z + 4) / 8.0);
            add_face(s, id++, {r}, floor, o, {}, {uv});
        }
    end_object(s);

    // Cube of side 1.4 resting on the floor, turned 30 degrees about y, faces outward.
    const Mat4 cube_t = glm::rotate(glm::translate(Mat4(1.0), Vec3(-1.6, 0.7, 0.4)), glm::radians(30.0), Vec3(0, 1, 0));
    o = begin_object(s, "cube", cube_t);
    auto cube_pt = [&](int i) {
        const Vec3 c((i & 1) ? 0.7 : -0.7, (i & 2) ? 0.7 : -0.7, (i & 4) ? 0.7 : -0.7);
        return Vec3(cube_t * Vec4(c, 1.0));
    };
    const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads) {
        // Flat normals at the corners, so that smooth shading keeps the cube's edges sharp.
        Ring3 r{cube_pt(q[0]), cube_pt(q[1]), cube_pt(q[2]), cube_pt(q[3])};
        const Vec3 n = glm::normalize(newell_normal(r));
        add_face(s, id++, {r}, red, o, {{n, n, n, n}});
    }
    end_object(s);

    // An L-shaped (concave) plate with a square hole, standing on the floor at z = -2.2.
    o = begin_object(s, "plate");
    {
        const double z = -2.2, x = -0.6;
        Ring3 outer{{x, 0, z}, {x + 3.2, 0, z}, {x + 3.2, 1.3, z}, {x + 1.5, 1.3, z}, {x + 1.5, 3.2, z}, {x, 3.2, z}};
        Ring3 hole{{x + 0.4, 0.35, z}, {x + 0.4, 1.0, z}, {x + 1.05, 1.0, z}, {x + 1.05, 0.35, z}};
        add_face(s, id++, {outer, hole}, gold, o);
    }
    end_object(s);

    // Two triangles that pierce each other along a line.
    o = begin_object(s, "piercing");
    add_face(s, id++, {{{1.9, 0.1, -0.6}, {1.9, 0.1, 1.6}, {1.9, 1.9, 0.5}}}, green, o);
    add_face(s, id++, {{{0.7, 0.3, 0.0}, {3.1, 0.3, 0.0}, {1.9, 1.7, 1.1}}}, teal, o);
    end_object(s);

    // A glass pane (Kt = 0.5) in front of the cube.
    o = begin_object(s, "glass");
    add_face(s, id++, {{{-3.0, 0.05, 2.0}, {-0.4, 0.05, 2.0}, {-0.4, 1.9, 2.0}, {-3.0, 1.9, 2.0}}}, glass, o);
    end_object(s);

    s.lights.push_back(Light{Light::Kind::point, {4.0, 6.5, 5.0}, Vec3(0.85)});
    s.lights.push_back(Light{Light::Kind::directional, {-1.0, 2.0, 1.0}, Vec3(0.3)});
    // Behind and to the left: its mirror image in the floor is seen at about (2, 0, 3.4), a highlight.
    s.lights.push_back(Light{Light::Kind::point, {-3.0, 6.0, -3.0}, Vec3(0.5)});
    s.ambient = Vec3(1.0);
    s.background = {0.05, 0.07, 0.11};
    CameraSpec cam;
    cam.eye = {5.5, 4.2, 7.8};
    cam.target = {0.0, 0.8, 0.0};
    cam.up = {0, 1, 0};
    cam.fov_deg = 40;
    cam.width = 800;
    cam.height = 600;
    s.camera = cam;
    finish_report(s);
    return s;
}

}  // namespace avis
