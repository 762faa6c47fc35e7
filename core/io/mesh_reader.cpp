// load_mesh / load_input: file checks, the format by extension, one parser per format
// (core/io/mesh_soup.hpp), then every face through add_face with id = its 0-based index in the file.
#include "core/io/io.hpp"
#include "core/io/mesh_soup.hpp"
#include "core/io/internal/scene_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace avis {
namespace {

std::string lower_extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

}  // namespace

// Reads a whole file; the error names the file and says why it could not be read.
Result<std::string> read_file_bytes(const std::string& path) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) return Error{path, 0, "cannot open: no such file"};
    if (std::filesystem::is_directory(st)) return Error{path, 0, "cannot open: is a directory"};
    std::ifstream in(path, std::ios::binary);
    if (!in) return Error{path, 0, std::string("cannot open: ") + std::strerror(errno)};
    std::string data;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) return Error{path, 0, "cannot read: not a regular file"};
    data.resize(size_t(size));
    in.seekg(0);
    in.read(data.data(), size);
    if (!in) return Error{path, 0, std::string("cannot read: ") + std::strerror(errno)};
    return data;
}

MappedFile& MappedFile::operator=(MappedFile&& o) noexcept {
    if (this != &o) {
        if (data_) munmap(data_, size_);
        data_ = o.data_, size_ = o.size_;
        o.data_ = nullptr, o.size_ = 0;
    }
    return *this;
}

MappedFile::~MappedFile() {
    if (data_) munmap(data_, size_);
}

Result<MappedFile> map_file(const std::string& path) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) return Error{path, 0, "cannot open: no such file"};
    if (std::filesystem::is_directory(st)) return Error{path, 0, "cannot open: is a directory"};
    // O_NONBLOCK: a FIFO is refused below instead of blocking the open until a writer comes.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return Error{path, 0, std::string("cannot open: ") + std::strerror(errno)};
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        ::close(fd);
        return Error{path, 0, "cannot read: not a regular file"};
    }
    MappedFile f;
    if (sb.st_size > 0) {
        // MAP_POPULATE maps every page now: one pass through the page cache instead of a fault
        // per page while parsing.
        void* p = mmap(nullptr, size_t(sb.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        const int err = errno;
        ::close(fd);
        if (p == MAP_FAILED) return Error{path, 0, std::string("cannot read: ") + std::strerror(err)};
        madvise(p, size_t(sb.st_size), MADV_SEQUENTIAL);
        f.data_ = p;
        f.size_ = size_t(sb.st_size);
    } else {
        ::close(fd);
    }
    return f;
}

Result<MeshSoup> read_mesh_soup(const std::string& path) {
    const std::string ext = lower_extension(path);
    Result<MeshSoup> (*parse)(const std::string&, std::string_view) = nullptr;
    if (ext == ".off") parse = parse_off;
    else if (ext == ".obj") parse = parse_obj;
    else if (ext == ".ply") parse = parse_ply;
    else if (ext == ".stl") parse = parse_stl;
    else if (ext == ".om") parse = parse_om;
    else
        return Error{path, 0, "unknown mesh format '" + ext + "' (expected .obj, .off, .ply, .stl, .om or a .json scene)"};
    auto data = map_file(path);
    if (!data) return data.error();
    return parse(path, data->view());
}

void add_soup(Scene& scene, const MeshSoup& m, int id_base, int material, int object, const Mat4& transform,
              const std::vector<int>* face_material) {
    const bool identity = transform == Mat4(1.0);
    const glm::dmat3 normal_m = glm::transpose(glm::inverse(glm::dmat3(transform)));
    auto point = [&](const Vec3& p) {
        if (identity) return p;
        const Vec4 q = transform * Vec4(p, 1.0);
        return q.w == 1.0 ? Vec3(q) : Vec3(q) / q.w;
    };
    auto normal = [&](const Vec3& n) {
        if (identity) return n;
        const Vec3 t = normal_m * n;
        const double l = glm::length(t);
        return l > 0 ? t / l : t;
    };
    scene.report.input_vertices += m.points.size();
    scene.report.warnings.insert(scene.report.warnings.end(), m.warnings.begin(), m.warnings.end());
    reserve_huge(scene.facets, scene.facets.size() + m.faces.size());
    for (size_t f = 0; f < m.faces.size(); ++f) {
        const std::span<const int> face = m.faces[f];
        std::vector<Ring3> rings(1);
        Ring3& ring = rings[0];
        ring.reserve(face.size());
        for (int v : face) ring.push_back(point(m.points[size_t(v)]));
        std::vector<std::vector<Vec3>> nr;
        std::vector<std::vector<Vec2>> uv;
        if (f < m.face_normals.size() && !face.empty() && m.face_normals[f].size() == face.size()) {
            nr.emplace_back();
            for (int i : m.face_normals[f]) nr[0].push_back(normal(m.normals[size_t(i)]));
        }
        if (f < m.face_uvs.size() && !face.empty() && m.face_uvs[f].size() == face.size()) {
            uv.emplace_back();
            for (int i : m.face_uvs[f]) uv[0].push_back(m.uvs[size_t(i)]);
        }
        add_face(scene, id_base + int(f), std::move(rings), face_material ? (*face_material)[f] : material, object,
                 std::move(nr), std::move(uv));
    }
}

Result<Scene> load_mesh(const std::string& path) {
    auto soup = read_mesh_soup(path);
    if (!soup) return soup.error();
    if (soup->faces.size() > size_t(std::numeric_limits<int>::max()))
        return Error{path, 0, "too many faces for 32-bit facet ids"};
    for (const Vec2& t : soup->uvs)
        if (!valid_texture_coordinate(t.x) || !valid_texture_coordinate(t.y))
            return Error{path, 0, "texture coordinate (" + std::to_string(t.x) + ", " + std::to_string(t.y) +
                                      ") is not finite or beyond 2^20 in magnitude"};
    Scene scene;
    std::vector<int> face_material;
    if (!soup->mtllibs.empty() || !soup->material_names.empty())
        if (auto st = add_obj_materials(scene, *soup, path, face_material); !st) return st.error();
    add_soup(scene, *soup, 0, 0, 0, Mat4(1.0), face_material.empty() ? nullptr : &face_material);
    scene.objects.push_back(Object{std::filesystem::path(path).stem().string(), Mat4(1.0), 0, scene.facets.size()});
    finish_report(scene);
    return scene;
}

Result<Scene> mesh_from_arrays(const std::string& name, const std::vector<Vec3>& points, const std::vector<int>& indices,
                               const std::vector<size_t>& face_start) {
    if (points.size() > kMaxElements) return Error{name, 0, "too many vertices (" + std::to_string(points.size()) + ")"};
    if (face_start.empty() || face_start.front() != 0 || face_start.back() != indices.size())
        return Error{name, 0, "face offsets must start at 0 and end at the number of indices"};
    const size_t nf = face_start.size() - 1;
    if (nf > kMaxElements || indices.size() > kMaxElements)
        return Error{name, 0, "too many faces (" + std::to_string(nf) + ") or face indices (" + std::to_string(indices.size()) + ")"};
    MeshSoup soup;
    for (size_t i = 0; i < points.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(points[i][c]))
                return Error{name, 0, "vertex " + std::to_string(i) + ": coordinate " + std::to_string(points[i][c]) + " is not finite"};
    soup.points = points;
    soup.faces.reserve(nf, indices.size());
    for (size_t f = 0; f < nf; ++f) {
        if (face_start[f + 1] < face_start[f]) return Error{name, 0, "face " + std::to_string(f) + ": offsets decrease"};
        if (face_start[f + 1] - face_start[f] < 3)
            return Error{name, 0, "face " + std::to_string(f) + ": " + std::to_string(face_start[f + 1] - face_start[f]) +
                                      " vertices (a face needs at least 3)"};
        for (size_t k = face_start[f]; k < face_start[f + 1]; ++k) {
            const int v = indices[k];
            if (v < 0 || size_t(v) >= points.size())
                return Error{name, 0, "face " + std::to_string(f) + ": vertex index " + std::to_string(v) + " out of range [0, " +
                                          std::to_string(points.size()) + ")"};
            soup.faces.add(v);
        }
        soup.faces.end_face();
    }
    Scene scene;
    add_soup(scene, soup, 0, 0, 0, Mat4(1.0));
    scene.objects.push_back(Object{name, Mat4(1.0), 0, scene.facets.size()});
    finish_report(scene);
    return scene;
}

Result<Scene> load_input(const std::string& path) {
    if (lower_extension(path) == ".json") return load_scene_file(path);
    return load_mesh(path);
}

}  // namespace avis
