// The raw content of a mesh file, before it becomes facets: a vertex table and the faces in file
// order, with optional per-corner normals and (u, v). Internal to the mesh reader; one parser per
// format fills it and reports malformed input as an Error naming the file and line.
#pragma once

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/memory.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace avis {

// A list of faces, each a list of indices, stored as one index array and the offset where each
// face starts (no allocation per face). A face is built by add() and closed by end_face().
class FaceList {
public:
    size_t size() const { return start_.size() - 1; }
    bool empty() const { return size() == 0; }
    size_t corners() const { return idx_.size(); }
    std::span<const int> operator[](size_t f) const {
        return {idx_.data() + start_[f], size_t(start_[f + 1] - start_[f])};
    }
    void reserve(size_t faces, size_t corners) {
        reserve_huge(start_, faces + 1);
        reserve_huge(idx_, corners);
    }
    void add(int i) { idx_.push_back(i); }
    void end_face() { start_.push_back(idx_.size()); }
    void push_back(std::span<const int> face) {
        idx_.insert(idx_.end(), face.begin(), face.end());
        end_face();
    }
    size_t open_size() const { return idx_.size() - start_.back(); }  // indices of the face being built

    class iterator {
    public:
        iterator(const FaceList* l, size_t f) : l_(l), f_(f) {}
        std::span<const int> operator*() const { return (*l_)[f_]; }
        iterator& operator++() { return ++f_, *this; }
        bool operator==(const iterator& o) const { return f_ == o.f_; }
    private:
        const FaceList* l_;
        size_t f_;
    };
    iterator begin() const { return {this, 0}; }
    iterator end() const { return {this, size()}; }
    bool operator==(const FaceList& o) const { return start_ == o.start_ && idx_ == o.idx_; }

private:
    std::vector<int> idx_;
    std::vector<uint64_t> start_{0};
};

struct MeshSoup {
    std::vector<Vec3> points;
    FaceList faces;  // indices into points, all in range
    // Attribute tables and, per face, one index per corner into them; a face's list is empty when
    // the file gives the attribute for some corners only (or not at all).
    std::vector<Vec3> normals;
    std::vector<Vec2> uvs;
    FaceList face_normals, face_uvs;
    // OBJ materials: the files of its mtllib statements (as written), the names of its usemtl
    // statements and, per face, the index of the name in force (-1: none). Empty otherwise.
    std::vector<std::string> mtllibs, material_names;
    std::vector<int> face_material;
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
// `face_material`, when given, is the scene material of each face instead of `material`.
void add_soup(Scene& scene, const MeshSoup& m, int id_base, int material, int object, const Mat4& transform,
              const std::vector<int>* face_material = nullptr);

// The OBJ's materials (its mtllib files, read relative to the OBJ's folder: newmtl, Kd, Ns, d, Tr,
// map_Kd with its -clamp option) added to `scene` with their PNG textures; `face_material` gets
// the scene material of each face (the default one before any usemtl). A malformed MTL file, a
// missing or unreadable texture is an error naming it; a missing MTL file and a usemtl name no
// MTL file defines are warnings (the default material).
Status add_obj_materials(Scene& scene, const MeshSoup& m, const std::string& obj_path, std::vector<int>& face_material);

// The whole content of a file; the error names the file and says why it could not be read.
Result<std::string> read_file_bytes(const std::string& path);

// A file's content mapped read-only into memory (mmap, pages populated at once), unmapped when
// destroyed; the same checks and errors as read_file_bytes.
class MappedFile {
public:
    MappedFile() = default;
    MappedFile(MappedFile&& o) noexcept : data_(o.data_), size_(o.size_) { o.data_ = nullptr, o.size_ = 0; }
    MappedFile& operator=(MappedFile&& o) noexcept;
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;
    ~MappedFile();
    std::string_view view() const { return {static_cast<const char*>(data_), size_}; }

private:
    friend Result<MappedFile> map_file(const std::string& path);
    void* data_ = nullptr;
    size_t size_ = 0;
};
Result<MappedFile> map_file(const std::string& path);

}  // namespace avis
