// Scene input: meshes (OBJ, OFF, PLY, STL by avis's own parsers, core/io/*_format.cpp; OM through
// OpenMesh's reader) read as a polygon soup, so that every face of the file is a facet, in file
// order, manifold or not; and JSON scene files. A file that is not of the format its extension
// names is an error.
#pragma once

#include "core/error.hpp"
#include "core/scene.hpp"

#include <cmath>
#include <string>

namespace avis {

// Limits that keep a hostile header from exhausting memory.
constexpr size_t kMaxElements = size_t(1) << 28;
// Texture coordinates beyond this magnitude are refused: texel indices and the filters' cell
// counts stay far inside integer range.
constexpr double kMaxTextureCoordinate = 0x1p20;
inline bool valid_texture_coordinate(double t) { return std::isfinite(t) && std::abs(t) <= kMaxTextureCoordinate; }

// Reads a mesh file by extension (.obj .off .ply .stl .om). Faces become facets with id = the
// 0-based face index in the file. Non-planar faces are triangulated (ear clipping on their
// best-fit plane), each piece keeping the face's id; faces with fewer than 3 distinct vertices
// are counted in the report and skipped. Errors name the file (and line where known).
Result<Scene> load_mesh(const std::string& path);

// Reads a JSON scene file (see README: objects, transforms, materials, lights, camera).
Result<Scene> load_scene_file(const std::string& path);

// By extension: .json is a scene file, anything else a mesh.
Result<Scene> load_input(const std::string& path);

// Adds a face (rings with holes) to `scene` as one or more facets with id `id`, applying the
// planarity rule above and updating the report. Shared by the mesh reader, the scene reader and
// the generators.
void add_face(Scene& scene, int id, std::vector<Ring3> rings, int material = 0, int object = 0,
              std::vector<std::vector<Vec3>> normals = {}, std::vector<std::vector<Vec2>> uvs = {});

// A mesh given as arrays (the Python module's vertices and faces), with the checks of a mesh file:
// `points`, and the faces as one index array `indices` where face f is indices[face_start[f] ..
// face_start[f + 1]) (face_start has one entry more than there are faces, starts at 0 and does not
// decrease). Face f gets id f. Errors name `name` and the vertex or face: a coordinate that is
// not finite, an index out of range, a face of fewer than 3 indices, counts beyond kMaxElements.
Result<Scene> mesh_from_arrays(const std::string& name, const std::vector<Vec3>& points, const std::vector<int>& indices,
                               const std::vector<size_t>& face_start);

// Writes the scene's facets as an OFF (outer rings only; holes are bridged); for round trips.
Status write_off(const Scene& scene, const std::string& path);

// The built-in demo scene: a concave facet with a hole, facets that pierce each other,
// several objects, a transparent facet, Phong highlights.
Scene demo_scene();

}  // namespace avis
