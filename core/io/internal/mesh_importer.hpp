// A polygon-soup importer for OpenMesh's readers (OpenMesh::IO::BaseImporter): every face a
// reader hands over is recorded, in order, as a list of vertex indices, whatever a halfedge mesh
// would make of it (non-manifold, repeated, degenerate). Internal to the mesh reader.
#pragma once

#include "core/geometry.hpp"

#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/Mesh/BaseKernel.hh>

#include <vector>

namespace avis {

class SoupImporter final : public OpenMesh::IO::BaseImporter {
public:
    using VH = OpenMesh::VertexHandle;
    using HH = OpenMesh::HalfedgeHandle;
    using FH = OpenMesh::FaceHandle;

    std::vector<Vec3> points;
    std::vector<Vec3> normals;          // per vertex, valid where has_normal
    std::vector<char> has_normal;
    std::vector<Vec2> texcoords;        // per vertex, valid where has_texcoord
    std::vector<char> has_texcoord;
    std::vector<std::vector<int>> faces;  // vertex indices, as handed over (may be out of range)

    // Halfedge form (the OM reader builds faces from halfedges): resolved in finish().
    std::vector<int> he_to;    // target vertex of halfedge h
    std::vector<int> he_next;  // next halfedge, -1 until set
    std::vector<int> face_he;  // one halfedge of face f when the face came as a halfedge, else -1
    bool halfedge_faces = false;
    bool bad_topology = false;  // a halfedge cycle that does not close

    VH add_vertex(const OpenMesh::Vec3f& p) override { return push_vertex(Vec3(p[0], p[1], p[2])); }
    VH add_vertex(const OpenMesh::Vec3d& p) override { return push_vertex(Vec3(p[0], p[1], p[2])); }
    VH add_vertex() override { return push_vertex(Vec3(0)); }

    HH add_edge(VH v0, VH v1) override {
        he_to.push_back(v1.idx());
        he_to.push_back(v0.idx());
        he_next.push_back(-1);
        he_next.push_back(-1);
        return HH(int(he_to.size()) - 2);
    }

    FH add_face(const VHandles& vs) override {
        std::vector<int> f;
        f.reserve(vs.size());
        for (const VH& v : vs) f.push_back(v.idx());
        faces.push_back(std::move(f));
        face_he.push_back(-1);
        return FH(int(faces.size()) - 1);
    }

    FH add_face(HH h) override {
        faces.emplace_back();
        face_he.push_back(h.idx());
        halfedge_faces = true;
        return FH(int(faces.size()) - 1);
    }

    void set_next(HH h, HH next) override {
        if (h.idx() >= 0 && size_t(h.idx()) < he_next.size()) he_next[h.idx()] = next.idx();
    }

    void set_point(VH v, const OpenMesh::Vec3f& p) override {
        if (valid(v)) points[v.idx()] = Vec3(p[0], p[1], p[2]);
    }
    void set_normal(VH v, const OpenMesh::Vec3f& n) override { set_normal(v, OpenMesh::Vec3d(n)); }
    void set_normal(VH v, const OpenMesh::Vec3d& n) override {
        if (!valid(v)) return;
        normals[v.idx()] = Vec3(n[0], n[1], n[2]);
        has_normal[v.idx()] = 1;
    }
    void set_texcoord(VH v, const OpenMesh::Vec2f& t) override {
        if (!valid(v)) return;
        texcoords[v.idx()] = Vec2(t[0], t[1]);
        has_texcoord[v.idx()] = 1;
    }

    // Everything else a reader may hand over (colours, status, per-face data) is not needed.
    void add_face_texcoords(FH, VH, const std::vector<OpenMesh::Vec2f>&) override {}
    void add_face_texcoords(FH, VH, const std::vector<OpenMesh::Vec3f>&) override {}
    void set_face_texindex(FH, int) override {}
    void set_halfedge(VH, HH) override {}
    void set_color(VH, const OpenMesh::Vec3uc&) override {}
    void set_color(VH, const OpenMesh::Vec4uc&) override {}
    void set_color(VH, const OpenMesh::Vec3f&) override {}
    void set_color(VH, const OpenMesh::Vec4f&) override {}
    void set_status(VH, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_face(HH, FH) override {}
    void request_face_texcoords2D() override {}
    void set_texcoord(HH, const OpenMesh::Vec2f&) override {}
    void set_texcoord(VH, const OpenMesh::Vec3f&) override {}
    void set_texcoord(HH, const OpenMesh::Vec3f&) override {}
    void set_status(HH, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
    void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
    void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
    void set_normal(FH, const OpenMesh::Vec3f&) override {}
    void set_normal(FH, const OpenMesh::Vec3d&) override {}
    void set_color(FH, const OpenMesh::Vec3uc&) override {}
    void set_color(FH, const OpenMesh::Vec4uc&) override {}
    void set_color(FH, const OpenMesh::Vec3f&) override {}
    void set_color(FH, const OpenMesh::Vec4f&) override {}
    void set_status(FH, const OpenMesh::Attributes::StatusInfo&) override {}
    void add_texture_information(int, std::string) override {}

    // The OM reader insists on a kernel (for custom properties, which it then skips: this one
    // has none).
    OpenMesh::BaseKernel* kernel() override { return &kernel_; }

    // No reservation: header counts are not trusted (the validator has checked them already).
    void reserve(unsigned int, unsigned int, unsigned int) override {}

    size_t n_vertices() const override { return points.size(); }
    size_t n_faces() const override { return faces.size(); }
    size_t n_edges() const override { return he_to.size() / 2; }

    // Resolves faces given as halfedges into vertex lists (the from-vertex of each halfedge).
    void finish() override;

private:
    OpenMesh::BaseKernel kernel_;
    VH push_vertex(const Vec3& p) {
        points.push_back(p);
        normals.emplace_back(0.0);
        has_normal.push_back(0);
        texcoords.emplace_back(0.0);
        has_texcoord.push_back(0);
        return VH(int(points.size()) - 1);
    }
    bool valid(VH v) const { return v.idx() >= 0 && size_t(v.idx()) < points.size(); }
};

}  // namespace avis
