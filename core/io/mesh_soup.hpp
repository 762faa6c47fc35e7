// The raw content of a mesh file, before it becomes facets: a vertex table and the faces in file
// order, with optional per-corner normals and (u, v). Internal to the mesh reader; one parser per
// format fills it and reports malformed input as an Error naming the file and line.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace avis {

struct MeshSoup {
    std::vector<Vec3> points;
    std::vector<std::vector<int>> faces;  // indices into points, all in range
    // Attribute tables and, per face, one index per corner into them; a face's list is empty when
    // the file gives the attribute for some corners only (or not at all).
    std::vector<Vec3> normals;
    std::vector<Vec2> uvs;
    std::vector<std::vector<int>> face_normals, face_uvs;
    std::vector<std::string> warnings;  // tolerated oddities, e.g. content after the declared faces
};

// Each parser takes the file's whole content; `path` only names the file in errors.
// Every count is checked against kMaxElements and against the size of the file before anything
// is reserved, every index against its table, every coordinate for NaN and infinity.
Result<MeshSoup> parse_off(const std::string& path, std::string_view text);
Result<MeshSoup> parse_obj(const std::string& path, std::string_view text);
Result<MeshSoup> parse_ply(const std::string& path, std::string_view data);
Result<MeshSoup> parse_stl(const std::string& path, std::string_view data);
// OpenMesh's own binary format, read by OpenMesh's reader into the polygon-soup importer.
Result<MeshSoup> parse_om(const std::string& path, std::string_view data);
// Any format OpenMesh knows, read by OpenMesh's reader (IOManager) into the polygon-soup importer,
// with its console output silenced. Used for .om and, in tests, to cross-check the parsers.
Result<MeshSoup> read_with_openmesh(const std::string& path);

// Reads a mesh file into a soup (format by extension, file checks, the parser above).
Result<MeshSoup> read_mesh_soup(const std::string& path);

// Adds every face of `m` to `scene` through add_face, face f with id `id_base + f`, its vertices
// mapped by `transform` first (normals by its inverse transpose), so that planarity is decided
// on the coordinates the scene keeps.
struct Scene;
void add_soup(Scene& scene, const MeshSoup& m, int id_base, int material, int object, const Mat4& transform);

// The whole content of a file; the error names the file and says why it could not be read.
Result<std::string> read_file_bytes(const std::string& path);

}  // namespace avis
