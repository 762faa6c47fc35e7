// The scene model: world-space planar facets (rings with holes), materials, lights, camera.
#pragma once

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "core/texture.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace avis {

// Phong material of the classic course. Kt follows the course: I = Kt Ir + (1 - Kt) I_behind,
// so Kt = 1 is opaque and a facet is transparent when Kt < 1.
struct Material {
    std::string name = "default";
    Vec3 color{0.8, 0.8, 0.8};
    double ka = 0.15, kd = 0.75, ks = 0.25, n = 32, kt = 1;
    int texture = -1;  // index into Scene::textures: multiplies `color` on facets with uv; -1: none
    bool transparent() const { return kt < 1; }
};

// A planar polygon in world space. rings[0] is the outer boundary, the others are holes
// (even-odd rule). `normals` and `uvs` are empty or have exactly the shape of `rings`.
// Several facets may share an id: a non-planar face is triangulated into pieces that all keep
// the id of the face they came from.
struct Facet {
    int id = 0;        // 0-based index of the face in its input, in file order (pinned)
    int material = 0;  // index into Scene::materials
    int object = 0;    // index into Scene::objects
    std::vector<Ring3> rings;
    std::vector<std::vector<Vec3>> normals;
    std::vector<std::vector<Vec2>> uvs;

    size_t vertex_count() const;
};

struct Light {
    enum class Kind { point, directional };
    Kind kind = Kind::point;
    Vec3 position{0};   // point light: position; directional: direction *towards* the light
    Vec3 intensity{1};  // per channel
};

// One object of a scene file (or the whole mesh): its facets are already in world space.
struct Object {
    std::string name;
    Mat4 transform{1.0};
    size_t first_facet = 0, facet_count = 0;
};

// What loading found and how it handled it; printed by `avis info`, written in --stats.
struct SceneReport {
    size_t input_faces = 0;       // faces read from the input(s)
    size_t input_vertices = 0;
    size_t rings = 0;             // rings over all faces (outer + holes)
    size_t non_planar = 0;        // faces not exactly planar: triangulated, id kept
    size_t triangulated_pieces = 0;
    size_t zero_area = 0;         // faces with all vertices collinear: kept, cover nothing
    size_t duplicate = 0;         // faces with the same vertex set as an earlier face
    size_t degenerate_dropped = 0;  // faces with fewer than 3 distinct vertices: counted, skipped
    std::vector<std::string> warnings;
};

struct Scene {
    std::vector<Facet> facets;
    std::vector<Material> materials{Material{}};
    std::vector<TexturePtr> textures;  // the materials' textures (core/texture.hpp)
    std::vector<Light> lights;       // empty: the renderer puts a headlight at the eye
    Vec3 ambient{1.0};               // Ia
    Vec3 background{0.0};
    std::vector<Object> objects;
    std::optional<CameraSpec> camera;  // from a scene file
    SceneReport report;

    Bounds bounds() const;
    int max_id() const;  // largest facet id, -1 if none
};

// A 64-bit content hash of the scene's geometry: the facet count and, per facet in order, its
// rings (sizes and the bits of every coordinate). What a BSP tree is a function of, so a saved
// tree can be checked against the scene it is loaded with (bsp/bsp.hpp, load_bsp).
uint64_t geometry_hash(const Scene& scene);

}  // namespace avis
